// Message conversions without a roscore: SCIP records to REP-138 messages and back to the core.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;

namespace {

rc::scip::EchoRecord record() {
  rc::scip::EchoRecord r;
  r.offsets = {0, 1, 3, 4, 5};
  r.distance_mm = {1000, 2000, 3500, 1, 7};  // "no object" and another error code last
  r.intensity = {100, 50, 900, 0, 0};
  return r;
}

}  // namespace

TEST(Conversions, RecordToMultiEchoScan) {
  rc::scip::DeviceParameters device;
  rc::scip::DataRequest request;
  request.name = "NE";
  request.start = 0;
  request.end = 3;
  sensor_msgs::MultiEchoLaserScan msg;
  rc::toMultiEchoScan(record(), device, request, msg);
  EXPECT_NEAR(msg.angle_min, -135.0 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(msg.angle_increment, 0.25 * M_PI / 180.0, 1e-7);
  EXPECT_NEAR(msg.angle_max, msg.angle_min + 3 * msg.angle_increment, 1e-6);
  EXPECT_NEAR(msg.scan_time, 0.025, 1e-9);
  EXPECT_NEAR(msg.time_increment, 0.025 / 1440, 1e-12);
  EXPECT_FLOAT_EQ(msg.range_min, 0.023f);
  EXPECT_FLOAT_EQ(msg.range_max, 60.0f);
  ASSERT_EQ(msg.ranges.size(), 4u);
  ASSERT_EQ(msg.ranges[1].echoes.size(), 2u);
  EXPECT_FLOAT_EQ(msg.ranges[1].echoes[1], 3.5f);
  EXPECT_TRUE(std::isinf(msg.ranges[2].echoes[0]));
  EXPECT_TRUE(std::isnan(msg.ranges[3].echoes[0]));
  EXPECT_FLOAT_EQ(msg.intensities[1].echoes[1], 900.0f);

  // Clusters are reported at their centre.
  request.start = 100;
  request.cluster = 3;
  rc::toMultiEchoScan(record(), device, request, msg);
  EXPECT_NEAR(msg.angle_min, device.stepAngle(101), 1e-6);
  EXPECT_NEAR(msg.angle_increment, 0.75 * M_PI / 180.0, 1e-7);
}

TEST(Conversions, EchoSelections) {
  rc::scip::DataRequest request;
  request.name = "NE";
  sensor_msgs::MultiEchoLaserScan msg;
  rc::toMultiEchoScan(record(), rc::scip::DeviceParameters(), request, msg);
  sensor_msgs::LaserScan first, last, strongest;
  rc::toLaserScan(msg, rc::EchoSelection::kFirst, first);
  rc::toLaserScan(msg, rc::EchoSelection::kLast, last);
  rc::toLaserScan(msg, rc::EchoSelection::kMostIntense, strongest);
  ASSERT_EQ(first.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(first.ranges[1], 2.0f);
  EXPECT_FLOAT_EQ(last.ranges[1], 3.5f);
  EXPECT_FLOAT_EQ(strongest.ranges[1], 3.5f);
  EXPECT_FLOAT_EQ(strongest.intensities[1], 900.0f);
  EXPECT_FLOAT_EQ(first.ranges[0], 1.0f);
  EXPECT_FLOAT_EQ(last.ranges[0], 1.0f);  // first and last beams are single-echo
  EXPECT_TRUE(std::isnan(last.ranges[3]));
}

TEST(Conversions, FromMultiEchoScanChecksLengths) {
  sensor_msgs::MultiEchoLaserScan msg;
  msg.angle_min = -1.0f;
  msg.angle_increment = 0.1f;
  msg.range_max = 30.0f;
  msg.ranges.resize(3);
  msg.ranges[0].echoes = {1.0f};
  msg.ranges[1].echoes = {1.0f, std::numeric_limits<float>::quiet_NaN()};
  msg.ranges[2].echoes = {std::numeric_limits<float>::infinity()};
  rc::EchoScan scan;
  std::string error;
  ASSERT_TRUE(rc::fromMultiEchoScan(msg, scan, error)) << error;
  EXPECT_EQ(scan.beams(), 3u);
  EXPECT_EQ(scan.returns(), 4u);
  EXPECT_EQ(scan.offsets, (std::vector<uint32_t>{0, 1, 3, 4}));
  EXPECT_FALSE(scan.hasIntensities());

  msg.intensities.resize(2);
  EXPECT_FALSE(rc::fromMultiEchoScan(msg, scan, error));
  EXPECT_NE(error.find("3 beams but intensities 2"), std::string::npos) << error;
  msg.intensities.resize(3);
  msg.intensities[0].echoes = {1};
  msg.intensities[1].echoes = {1};
  msg.intensities[2].echoes = {1};
  EXPECT_FALSE(rc::fromMultiEchoScan(msg, scan, error));
  EXPECT_NE(error.find("beam 1 has 2 ranges but 1 intensities"), std::string::npos) << error;
  msg.intensities.clear();
  msg.angle_increment = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(rc::fromMultiEchoScan(msg, scan, error));
}

TEST(Conversions, PoseRoundTrip) {
  for (double yaw = -3.1; yaw < 3.14; yaw += 0.2) {
    const rc::Pose2D back = rc::fromPoseMsg(rc::toPoseMsg({1.5, -2.0, yaw}));
    EXPECT_NEAR(back.x, 1.5, 1e-12);
    EXPECT_NEAR(back.yaw, yaw, 1e-9);
  }
}

TEST(Conversions, TransformRoundTrip) {
  const rc::Pose2D pose{1.5, -2.0, 2.5};
  const geometry_msgs::TransformStamped t = rc::toTransformMsg(pose, ros::Time(3.0), "map", "odom");
  EXPECT_EQ(t.header.frame_id, "map");
  EXPECT_EQ(t.child_frame_id, "odom");
  EXPECT_EQ(t.header.stamp, ros::Time(3.0));
  geometry_msgs::Transform lifted = t.transform;
  lifted.translation.z = 0.4;  // a laser mounted above the floor keeps its height as a pose
  const geometry_msgs::Pose p = rc::toPoseMsg(lifted);
  EXPECT_DOUBLE_EQ(p.position.z, 0.4);
  const rc::Pose2D back = rc::fromPoseMsg(p);
  EXPECT_NEAR(back.x, 1.5, 1e-12);
  EXPECT_NEAR(back.y, -2.0, 1e-12);
  EXPECT_NEAR(back.yaw, 2.5, 1e-9);
}
