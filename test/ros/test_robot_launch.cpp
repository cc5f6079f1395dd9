// robot.launch: robot_state_publisher mounts the laser from the URDF, the mapper places
// base_link in the map (no odometry), the post-filter's scans carry map poses at the mount height.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "rostest_main.h"

namespace {

TEST(RobotLaunch, UrdfMountAndMapperShareOneTfTree) {
  ros::NodeHandle nh;
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer, nh);
  std::mutex mutex;
  reflection_classifier::ClassifiedScan last;
  std::atomic<int> posed{0};
  ros::Subscriber sub = nh.subscribe<reflection_classifier::ClassifiedScan>(
      "postfilter/classified", 10, [&](const reflection_classifier::ClassifiedScan::ConstPtr& msg) {
        if (msg->fixed_frame.empty()) return;
        std::lock_guard<std::mutex> lock(mutex);
        last = *msg;
        ++posed;
      });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::WallTime::now() < deadline &&
         (posed < 20 || !buffer.canTransform("map", "laser", ros::Time(0))))
    ros::WallDuration(0.1).sleep();
  ASSERT_TRUE(buffer.canTransform("map", "laser", ros::Time(0))) << "no map->laser in tf";
  ASSERT_GE(posed, 20) << "the post-filter got no scan posed in the map frame";

  const geometry_msgs::TransformStamped mount =
      buffer.lookupTransform("base_link", "laser", ros::Time(0));
  EXPECT_NEAR(mount.transform.translation.x, 0.20, 1e-9);
  EXPECT_NEAR(mount.transform.translation.z, 0.30, 1e-9);
  std::string parent;
  ASSERT_TRUE(buffer._getParent("base_link", ros::Time(0), parent));
  EXPECT_EQ(parent, "map");
  ASSERT_TRUE(buffer._getParent("laser", ros::Time(0), parent));
  EXPECT_EQ(parent, "base_link");

  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(last.fixed_frame, "map");
  EXPECT_NEAR(last.sensor_pose.position.z, 0.30, 1e-6);
  std::printf("robot.launch: %d scans in the map frame, sensor at (%.3f, %.3f, %.3f)\n",
              posed.load(), last.sensor_pose.position.x, last.sensor_pose.position.y,
              last.sensor_pose.position.z);
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_robot_launch"); }
