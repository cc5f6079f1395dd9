// postfilter/history's flat message: stored scans and a run's labels out and back, and the
// malformed messages a subscriber must refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/ros/history_msg.h"

namespace rc = reflection_classifier;

namespace {

// Beams of 1, 0, 2 and 1 returns: a wall, nothing at all, a pane and what lies behind it, and
// "no object".
std::shared_ptr<rc::StoredScan> storedScan(double x, int64_t stamp_ns) {
  rc::EchoScan scan;
  scan.angle_min = -0.5;
  scan.angle_increment = 0.25;
  scan.offsets = {0, 1, 1, 3, 4};
  scan.ranges = {2.5f, 1.25f, 3.75f, std::numeric_limits<float>::infinity()};
  scan.intensities = {900, 300, 700, 0};
  const std::vector<uint8_t> labels = {rc::kValid, rc::kReflective, rc::kAffected, rc::kValid};
  return rc::StoredScan::fromScan(scan, labels, {x, 1.0, 0.5}, stamp_ns);
}

rc::ClassifiedHistory message() {
  std_msgs::Header header;
  header.frame_id = "map";
  // A run covered the first scan; the second keeps the labels it was stored with.
  const auto covered = storedScan(0.0, 1000000000);
  covered->setLabels({rc::kValid, rc::kTransparent, rc::kTransparentAffected, rc::kValid});
  return rc::toHistoryMsg({covered, storedScan(2.0, 1025000000)}, header, "laser");
}

}  // namespace

TEST(HistoryMsg, ScansAndLabelsComeBackAsStored) {
  const rc::ClassifiedHistory msg = message();
  ASSERT_EQ(rc::historyMsgError(msg), "");
  ASSERT_EQ(rc::historyScans(msg), 2u);
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.sensor_frame, "laser");
  EXPECT_EQ(msg.echoes.size(), 8u);
  ASSERT_EQ(msg.range_mm.size(), 8u);
  EXPECT_EQ(msg.range_mm[0], 2500);

  const rc::HistoryEntry first = rc::historyEntry(msg, 0);
  EXPECT_EQ(first.stamp_ns, 1000000000);
  EXPECT_DOUBLE_EQ(first.sensor_pose.y, 1.0);
  EXPECT_DOUBLE_EQ(first.sensor_pose.yaw, 0.5);
  EXPECT_DOUBLE_EQ(first.scan.angle_min, -0.5);
  EXPECT_EQ(first.scan.offsets, (std::vector<uint32_t>{0, 1, 1, 3, 4}));
  EXPECT_FLOAT_EQ(first.scan.ranges[2], 3.75f);
  EXPECT_TRUE(std::isinf(first.scan.ranges[3]));
  // The run's labels where it covered the scan; the stored ones for the scan it did not.
  EXPECT_EQ(first.labels, (std::vector<uint8_t>{rc::kValid, rc::kTransparent,
                                                rc::kTransparentAffected, rc::kValid}));
  const rc::HistoryEntry second = rc::historyEntry(msg, 1);
  EXPECT_EQ(second.stamp_ns, 1025000000);
  EXPECT_DOUBLE_EQ(second.sensor_pose.x, 2.0);
  EXPECT_EQ(second.labels,
            (std::vector<uint8_t>{rc::kValid, rc::kReflective, rc::kAffected, rc::kValid}));
  // What the mapper stores again is what was stored.
  const auto restored =
      rc::StoredScan::fromScan(second.scan, second.labels, second.sensor_pose, second.stamp_ns);
  ASSERT_TRUE(restored);
  EXPECT_EQ(restored->range_mm, storedScan(2.0, 0)->range_mm);
  // The codes: 0 is no object, 1 an error code.
  rc::ClassifiedHistory coded = msg;
  coded.range_mm[0] = rc::StoredScan::kError;
  EXPECT_TRUE(std::isnan(rc::historyEntry(coded, 0).scan.ranges[0]));
  EXPECT_EQ(coded.range_mm[3], rc::StoredScan::kNoObject);
}

TEST(HistoryMsg, AnEmptyHistoryIsAValidMessage) {
  const rc::ClassifiedHistory msg = rc::toHistoryMsg({}, std_msgs::Header(), "laser");
  EXPECT_EQ(rc::historyMsgError(msg), "");
  EXPECT_EQ(rc::historyScans(msg), 0u);
}

TEST(HistoryMsg, ArraysThatDoNotFitTogetherAreNamed) {
  rc::ClassifiedHistory msg = message();
  msg.labels.pop_back();
  EXPECT_EQ(rc::historyMsgError(msg), "7 labels for 8 ranges");

  msg = message();
  msg.sensor_poses.pop_back();
  EXPECT_EQ(rc::historyMsgError(msg), "per-scan arrays of different lengths");

  msg = message();
  msg.scan_beam_offset.pop_back();
  EXPECT_EQ(rc::historyMsgError(msg), "offsets are not scans + 1 entries");

  msg = message();
  msg.scan_return_offset.back() = 7;
  EXPECT_EQ(rc::historyMsgError(msg), "offsets do not span the arrays");

  msg = message();
  msg.echoes[0] = 2;  // scan 0 now claims 5 returns of its 4
  EXPECT_EQ(rc::historyMsgError(msg), "scan 0: 5 echoes for 4 returns");

  msg = message();
  msg.scan_beam_offset[1] = 9;  // beyond the next scan's offset
  EXPECT_EQ(rc::historyMsgError(msg), "offsets fall at scan 1");
}
