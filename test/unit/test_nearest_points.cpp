// Nearest points in cells: the same answers as a brute-force search, at the distance bound,
// outside the grid, for far-spread and non-finite points.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "reflection_classifier/nearest_points.h"

namespace rc = reflection_classifier;

namespace {

rc::NearestPoints::Hit bruteForce(const std::vector<Eigen::Vector2f>& points,
                                  const Eigen::Vector2f& p, float max_distance) {
  rc::NearestPoints::Hit hit;
  float best = max_distance * max_distance;
  for (size_t i = 0; i < points.size(); ++i) {
    const float d = (points[i] - p).squaredNorm();
    if (d < best || (d == best && hit.index < 0)) {
      best = d;
      hit.index = static_cast<int>(i);
      hit.squared_distance = d;
    }
  }
  return hit;
}

}  // namespace

TEST(NearestPoints, AgreesWithBruteForceOnARoomOfReturns) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> along(0.0f, 12.0f), noise(-0.02f, 0.02f);
  std::vector<Eigen::Vector2f> points;
  for (int i = 0; i < 2000; ++i) {
    points.emplace_back(along(random), noise(random));         // a wall along x
    points.emplace_back(noise(random) + 6.0f, along(random));  // one along y
  }
  const rc::NearestPoints cells(points, 0.1f);
  std::uniform_real_distribution<float> query(-1.0f, 13.0f);
  int found = 0;
  for (int q = 0; q < 3000; ++q) {
    const Eigen::Vector2f p(query(random), query(random) * 0.1f);
    for (float reach : {0.01f, 0.1f, 0.3f, 2.0f}) {
      const rc::NearestPoints::Hit expected = bruteForce(points, p, reach);
      const rc::NearestPoints::Hit got = cells.nearest(p, reach);
      ASSERT_EQ(got.index, expected.index) << p.transpose() << " within " << reach;
      if (got.index >= 0) {
        EXPECT_EQ(got.squared_distance, expected.squared_distance);
      }
      found += got.index >= 0;
    }
  }
  EXPECT_GT(found, 3000);  // the queries mostly hit: the comparison is not of empty answers
}

TEST(NearestPoints, BoundIsInclusiveAndQueriesOutsideTheGridWork) {
  const rc::NearestPoints cells({{0.0f, 0.0f}, {1.0f, 0.0f}}, 0.1f);
  EXPECT_EQ(cells.nearest({0.0f, 0.5f}, 0.5f).index, 0);
  EXPECT_EQ(cells.nearest({0.0f, 0.5f}, 0.49f).index, -1);
  EXPECT_EQ(cells.nearest({1.6f, 0.0f}, 0.7f).index, 1);  // beyond the last column
  EXPECT_EQ(cells.nearest({-5.0f, -5.0f}, 1.0f).index, -1);
  EXPECT_EQ(cells.nearest({0.5f, 0.0f}, 1.0f).index, 0);  // a tie goes to the lower index
}

TEST(NearestPoints, FarSpreadAndNonFinitePointsStayExact) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // 2 km apart at 10 cm cells would be 4e8 cells: the grid takes larger ones.
  const rc::NearestPoints cells({{0.0f, 0.0f}, {nan, 1.0f}, {inf, 0.0f}, {2000.0f, 2000.0f}}, 0.1f);
  EXPECT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells.nearest({1999.9f, 2000.0f}, 0.2f).index, 3);
  EXPECT_EQ(cells.nearest({0.05f, 0.0f}, 0.1f).index, 0);
  EXPECT_EQ(cells.nearest({nan, 0.0f}, 1.0f).index, -1);
  EXPECT_EQ(rc::NearestPoints({}, 0.1f).nearest({0.0f, 0.0f}, 1.0f).index, -1);
  // Long and thin (the fuzzer's 5 GB grid): a small area, but 1e10 columns at 10 cm.
  const rc::NearestPoints line({{0.0f, 0.0f}, {1e9f, 0.001f}}, 0.1f);
  EXPECT_EQ(line.nearest({1e9f, 0.0f}, 1000.0f).index, 1);
  EXPECT_EQ(line.nearest({1.0f, 0.0f}, 2.0f).index, 0);
}
