#include "reflection_classifier/planar_line_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace rc = reflection_classifier;

namespace {

// Points along lines through the cloud, many of them at the inlier distance itself, where a
// count that rounds otherwise than PCL's would differ.
pcl::PointCloud<pcl::PointXYZ>::Ptr cloudNearLines(std::mt19937& rng, double threshold) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::uniform_real_distribution<double> coordinate(-20.0, 20.0), angle(-M_PI, M_PI),
      along(-8.0, 8.0), off(-3.0 * threshold, 3.0 * threshold);
  for (int line = 0; line < 6; ++line) {
    const double ox = coordinate(rng), oy = coordinate(rng), a = angle(rng);
    for (int i = 0; i < 2000; ++i) {
      const double t = along(rng);
      const double d = i % 4 == 0 ? (i % 8 == 0 ? threshold : -threshold) : off(rng);
      cloud->push_back(pcl::PointXYZ(static_cast<float>(ox + t * std::cos(a) - d * std::sin(a)),
                                     static_cast<float>(oy + t * std::sin(a) + d * std::cos(a)),
                                     0.0f));
    }
  }
  return cloud;
}

}  // namespace

TEST(PlanarLineModel, CountsTheInliersPclsLineModelCounts) {
  std::mt19937 rng(11);
  size_t compared = 0, some_but_not_all = 0;
  for (const double threshold : {0.04, 0.02, 0.1, 0.0333}) {
    const auto cloud = cloudNearLines(rng, threshold);
    std::vector<int> indices(cloud->size());
    std::iota(indices.begin(), indices.end(), 0);
    // Every third point only as well: the count runs over the model's indices.
    std::vector<int> thirds;
    for (size_t i = 0; i < indices.size(); i += 3) thirds.push_back(static_cast<int>(i));
    for (const std::vector<int>* subset : {&indices, &thirds}) {
      const pcl::SampleConsensusModelLine<pcl::PointXYZ> pcl_model(cloud, *subset);
      const rc::PlanarLineModel planar(cloud, *subset);
      std::uniform_int_distribution<size_t> pick(0, subset->size() - 1);
      for (int sample = 0; sample < 300; ++sample) {
        const std::vector<int> pair = {(*subset)[pick(rng)], (*subset)[pick(rng)]};
        Eigen::VectorXf coefficients;
        if (!pcl_model.computeModelCoefficients(pair, coefficients)) continue;
        const size_t expected = pcl_model.countWithinDistance(coefficients, threshold);
        ASSERT_EQ(planar.countWithinDistance(coefficients, threshold), expected)
            << "threshold " << threshold << ", sample " << sample;
        ++compared;
        some_but_not_all += expected > 0 && expected < subset->size();
      }
    }
  }
  EXPECT_GT(compared, 2000u);
  EXPECT_GT(some_but_not_all, compared / 2);
}

TEST(PlanarLineModel, AModelOfTheWrongSizeCountsNothing) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 10; ++i) cloud->push_back(pcl::PointXYZ(0.1f * i, 0.0f, 0.0f));
  std::vector<int> indices(cloud->size());
  std::iota(indices.begin(), indices.end(), 0);
  const rc::PlanarLineModel planar(cloud, indices);
  Eigen::VectorXf line(6);
  line << 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f;
  EXPECT_EQ(planar.countWithinDistance(line, 0.01), 10u);
  EXPECT_EQ(planar.countWithinDistance(Eigen::VectorXf::Zero(4), 0.01), 0u);
}

// Offsets a few float steps either side of the inlier distance, from lines in many directions:
// where PCL's float square and a double one round to different sides of the threshold.
TEST(PlanarLineModel, AtTheInlierDistanceItRoundsAsPclDoes) {
  const double threshold = 0.04;
  size_t differing_from_double = 0;
  for (int direction = 0; direction < 64; ++direction) {
    const double a = 0.1 + direction * 0.049;
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (int step = -400; step <= 400; ++step) {
      const double d = threshold * (1.0 + step * 1e-7);
      const double t = 0.37 * (step % 17);
      cloud->push_back(pcl::PointXYZ(static_cast<float>(t * std::cos(a) - d * std::sin(a)),
                                     static_cast<float>(t * std::sin(a) + d * std::cos(a)), 0.0f));
    }
    std::vector<int> indices(cloud->size());
    std::iota(indices.begin(), indices.end(), 0);
    Eigen::VectorXf line(6);
    line << 0.0f, 0.0f, 0.0f, static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
        0.0f;
    const pcl::SampleConsensusModelLine<pcl::PointXYZ> pcl_model(cloud, indices);
    const rc::PlanarLineModel planar(cloud, indices);
    const size_t expected = pcl_model.countWithinDistance(line, threshold);
    ASSERT_EQ(planar.countWithinDistance(line, threshold), expected) << "direction " << a;
    // The same count in double precision, which this test would not tell apart otherwise.
    size_t in_double = 0;
    for (const pcl::PointXYZ& p : *cloud) {
      const double cross = double(p.x) * line[4] - double(p.y) * line[3];
      in_double += cross * cross < threshold * threshold;
    }
    differing_from_double += in_double != expected;
  }
  EXPECT_GT(differing_from_double, 0u);
}
