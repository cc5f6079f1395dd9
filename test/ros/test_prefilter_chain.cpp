// The chain emulator -> driver -> pre-filter against the emulator's truth, and typed labels
// from a hand-made postfilter/surfaces message.
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include "rostest_main.h"

#include <atomic>
#include <map>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;

namespace {

class ChainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    truth_sub_ = nh_.subscribe("ground_truth/classified", 200, &ChainTest::onTruth, this);
    classified_sub_ = nh_.subscribe("prefilter/classified", 200, &ChainTest::onClassified, this);
    scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
        "prefilter/scan", 10,
        [this](const sensor_msgs::LaserScan::ConstPtr&) { ++mapping_scans_; });
    cloud_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>(
        "prefilter/cloud", 10, [this](const sensor_msgs::PointCloud2::ConstPtr&) { ++clouds_; });
  }

  // Subscriptions end before the members their callbacks use are destroyed: shutdown() waits
  // for a callback in progress.
  void TearDown() override {
    truth_sub_.shutdown();
    classified_sub_.shutdown();
    scan_sub_.shutdown();
    cloud_sub_.shutdown();
  }

  void onTruth(const rc::ClassifiedScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_[msg->header.stamp.toNSec() / 5000000] = msg;  // 5 ms buckets
  }
  void onClassified(const rc::ClassifiedScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    classified_.push_back(msg);
  }

  // The truth scan served within 5 ms of the classified scan's stamp.
  rc::ClassifiedScan::ConstPtr truthOf(const rc::ClassifiedScan& scan) {
    const uint64_t bucket = scan.header.stamp.toNSec() / 5000000;
    for (uint64_t b : {bucket, bucket - 1, bucket + 1}) {
      const auto it = truth_.find(b);
      if (it != truth_.end() && it->second->labels.size() == scan.labels.size()) return it->second;
    }
    return nullptr;
  }

  void collect(double seconds) { ros::WallDuration(seconds).sleep(); }

  ros::NodeHandle nh_;
  ros::Subscriber truth_sub_, classified_sub_, scan_sub_, cloud_sub_;
  std::mutex mutex_;
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth_;
  std::vector<rc::ClassifiedScan::ConstPtr> classified_;
  std::atomic<int> mapping_scans_{0}, clouds_{0};
};

TEST_F(ChainTest, LabelsMatchTheTruth) {
  collect(8.0);
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_GT(classified_.size(), 200u);
  size_t matched = 0, tp = 0, fp = 0, fn = 0;
  // Poses flow one way: the pre-filter needs none and gives none (the post-filter takes tf's).
  size_t posed = 0;
  for (const auto& scan : classified_) {
    posed += !scan->fixed_frame.empty();
    const auto truth = truthOf(*scan);
    if (!truth) continue;
    ++matched;
    // Surfaces seen by the echo principle: returns on a surface with a later echo behind.
    size_t on_surface = 0;
    size_t k0 = 0;
    for (const auto& beam : scan->scan.ranges) {
      if (beam.echoes.size() >= 2 && rc::isSurfaceLabel(truth->labels[k0])) ++on_surface;
      k0 += beam.echoes.size();
    }
    for (size_t k = 0; k < scan->labels.size(); ++k) {
      const bool t = rc::isSurfaceLabel(truth->labels[k]) || rc::isAffectedLabel(truth->labels[k]);
      const bool p = scan->labels[k] == rc::kReflective || scan->labels[k] == rc::kAffected;
      tp += t && p;
      fp += !t && p;
      if (on_surface >= 40) fn += t && !p;
    }
  }
  EXPECT_EQ(posed, 0u) << "the pre-filter put poses on its scans";
  const double precision = static_cast<double>(tp) / std::max<size_t>(1, tp + fp);
  const double recall = static_cast<double>(tp) / std::max<size_t>(1, tp + fn);
  std::printf("matched %zu of %zu scans; precision %.4f recall %.4f; %d mapping scans, %d clouds\n",
              matched, classified_.size(), precision, recall, mapping_scans_.load(),
              clouds_.load());
  EXPECT_GT(matched, classified_.size() * 9 / 10);
  EXPECT_GE(precision, 0.95);
  // Recall here counts every surface of a scan in which one surface was seen with 40 points;
  // the per-surface recall criterion (90 %) needs the emulator's surface ids and is
  // asserted in test/unit/test_prefilter.cpp.
  EXPECT_GE(recall, 0.85);
  EXPECT_GT(mapping_scans_.load(), 200);
  EXPECT_GT(clouds_.load(), 200);
}

TEST_F(ChainTest, HandMadeSurfacesGiveTypedLabels) {
  ros::Publisher surfaces_pub =
      nh_.advertise<rc::ReflectiveSurfaceArray>("postfilter/surfaces", 1, true);
  rc::ReflectiveSurfaceArray surfaces;
  surfaces.header.frame_id = "map";
  surfaces.header.stamp = ros::Time::now();
  rc::ReflectiveSurface glass;
  glass.id = 1;
  glass.start.x = 3.0;
  glass.end.x = 4.5;
  glass.material = rc::ReflectiveSurface::GLASS;
  glass.confidence = 1.0;
  surfaces.surfaces.push_back(glass);
  surfaces_pub.publish(surfaces);
  ros::WallDuration(1.0).sleep();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    classified_.clear();
  }
  collect(3.0);
  std::lock_guard<std::mutex> lock(mutex_);
  size_t transparent = 0, behind = 0, truth_transparent = 0, truth_behind = 0, matched = 0;
  for (const auto& scan : classified_) {
    const auto truth = truthOf(*scan);
    if (!truth) continue;
    ++matched;
    for (size_t k = 0; k < scan->labels.size(); ++k) {
      if (truth->labels[k] == rc::kTransparent) {
        ++truth_transparent;
        transparent += scan->labels[k] == rc::kTransparent;
      }
      if (truth->labels[k] == rc::kTransparentAffected) {
        ++truth_behind;
        behind += scan->labels[k] == rc::kTransparentAffected;
      }
    }
  }
  std::printf("typed: %zu/%zu TRANSPARENT, %zu/%zu TRANSPARENT_AFFECTED over %zu scans\n",
              transparent, truth_transparent, behind, truth_behind, matched);
  ASSERT_GT(truth_behind, 100u);
  EXPECT_GE(static_cast<double>(behind) / truth_behind, 0.95);
  EXPECT_GE(static_cast<double>(transparent) / std::max<size_t>(1, truth_transparent), 0.9);
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_prefilter_chain"); }
