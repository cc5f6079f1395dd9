// robot.launch: robot_state_publisher mounts the laser from the URDF, the emulator scans from the
// same URDF's mount, the mapper places base_link in the map (no odometry), the post-filter's
// scans carry map poses at the mount height. The expected mount comes from the .test file.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <geometry_msgs/PoseStamped.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "rostest_main.h"

namespace {

// The laser mount the .test file's URDF gives.
double mount_x = 0.2, mount_y = 0.0, mount_z = 0.3, mount_yaw = 0.0;
std::string urdf, world;  // the .test file's URDF and the emulator's world

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

TEST(RobotLaunch, UrdfMountAndMapperShareOneTfTree) {
  ros::NodeHandle nh;
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer, nh);
  std::mutex mutex;
  reflection_classifier::ClassifiedScan last;
  std::atomic<int> posed{0};
  // The emulator's truth: base_link by ms, and the sensor of every scan.
  std::map<int64_t, geometry_msgs::Pose> bases;
  std::vector<reflection_classifier::ClassifiedScan::ConstPtr> truth;
  ros::Subscriber base_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "ground_truth/pose", 100, [&](const geometry_msgs::PoseStamped::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        bases[static_cast<int64_t>(msg->header.stamp.toNSec() / 1000000)] = msg->pose;
      });
  ros::Subscriber truth_sub = nh.subscribe<reflection_classifier::ClassifiedScan>(
      "ground_truth/classified", 100,
      [&](const reflection_classifier::ClassifiedScan::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        truth.push_back(msg);
      });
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
  EXPECT_NEAR(mount.transform.translation.x, mount_x, 1e-9);
  EXPECT_NEAR(mount.transform.translation.y, mount_y, 1e-9);
  EXPECT_NEAR(mount.transform.translation.z, mount_z, 1e-9);
  EXPECT_NEAR(yawOf(mount.transform.rotation), mount_yaw, 1e-9);
  std::string parent;
  ASSERT_TRUE(buffer._getParent("base_link", ros::Time(0), parent));
  EXPECT_EQ(parent, "map");
  // The laser hangs below base_link, through the URDF's links (robot_state_publisher).
  std::string frame = "laser";
  for (int depth = 0; depth < 5 && frame != "base_link"; ++depth) {
    ASSERT_TRUE(buffer._getParent(frame, ros::Time(0), parent)) << frame << " has no parent";
    frame = parent;
  }
  EXPECT_EQ(frame, "base_link");

  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(last.fixed_frame, "map");
  EXPECT_NEAR(last.sensor_pose.position.z, mount_z, 1e-6);
  // The emulated scans come from the URDF's mount: each scan's truth sensor pose is the truth
  // base pose (50 Hz, the nearest within 10 ms: up to 5 mm of motion) moved by the mount.
  size_t compared = 0;
  double worst = 0.0, worst_yaw = 0.0;
  for (const auto& scan : truth) {
    const int64_t ms = static_cast<int64_t>(scan->header.stamp.toNSec() / 1000000);
    const auto base = bases.lower_bound(ms - 10);
    if (base == bases.end() || base->first > ms + 10) continue;
    const double yaw = yawOf(base->second.orientation);
    const double x = base->second.position.x + std::cos(yaw) * mount_x - std::sin(yaw) * mount_y;
    const double y = base->second.position.y + std::sin(yaw) * mount_x + std::cos(yaw) * mount_y;
    worst = std::max(
        worst, std::hypot(scan->sensor_pose.position.x - x, scan->sensor_pose.position.y - y));
    worst_yaw = std::max(
        worst_yaw,
        std::abs(std::remainder(yawOf(scan->sensor_pose.orientation) - yaw - mount_yaw, 2 * M_PI)));
    ++compared;
  }
  std::printf(
      "emulated scans against base_link and the URDF mount: %zu compared, worst %.4f m, "
      "%.4f rad\n",
      compared, worst, worst_yaw);
  EXPECT_GT(compared, 10u);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(worst_yaw, 0.01);
  std::printf("robot.launch: %d scans in the map frame, sensor at (%.3f, %.3f, %.3f)\n",
              posed.load(), last.sensor_pose.position.x, last.sensor_pose.position.y,
              last.sensor_pose.position.z);
}

// classify_bag on a bag that emulate_bag recorded with the same URDF: its poses follow the
// mount, the height included (tf gives them; the bag's base_link->laser is the URDF's).
TEST(RobotLaunch, ClassifyBagPosesFollowTheSameUrdf) {
  ASSERT_FALSE(urdf.empty() || world.empty());
  const std::string bag = "/tmp/reflection_classifier_robot_launch_" +
                          std::to_string(static_cast<int>(1000 * mount_z)) + ".bag";
  const std::string out = bag + ".out.bag";
  ASSERT_EQ(std::system(("rosrun reflection_classifier emulate_bag " + world + " " + bag +
                         " --scans 200 --urdf " + urdf + " > /dev/null 2>&1")
                            .c_str()),
            0);
  ASSERT_EQ(std::system(("rosrun reflection_classifier classify_bag " + bag + " " + out +
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
  std::map<uint64_t, geometry_msgs::Pose> truth;
  {
    rosbag::Bag in(bag);
    for (const auto& m : rosbag::View(in, rosbag::TopicQuery("/ground_truth/classified"))) {
      const auto msg = m.instantiate<reflection_classifier::ClassifiedScan>();
      truth[msg->header.stamp.toNSec()] = msg->sensor_pose;
    }
  }
  rosbag::Bag classified(out);
  size_t compared = 0;
  double worst = 0.0, worst_height = 0.0;
  for (const auto& m : rosbag::View(classified, rosbag::TopicQuery("/postfilter/classified"))) {
    const auto msg = m.instantiate<reflection_classifier::ClassifiedScan>();
    const auto it = truth.find(msg->header.stamp.toNSec());
    if (it == truth.end()) continue;
    worst = std::max(worst, std::hypot(msg->sensor_pose.position.x - it->second.position.x,
                                       msg->sensor_pose.position.y - it->second.position.y));
    worst_height = std::max(worst_height, std::abs(msg->sensor_pose.position.z - mount_z));
    ++compared;
  }
  std::printf(
      "classify_bag with the URDF: %zu poses, worst %.6f m from the truth, height off by "
      "%.6f m\n",
      compared, worst, worst_height);
  EXPECT_EQ(compared, 200u);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst_height, 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "test_robot_launch", [](ros::NodeHandle& pnh) {
    pnh.param("mount_x", mount_x, mount_x);
    pnh.param("mount_y", mount_y, mount_y);
    pnh.param("mount_z", mount_z, mount_z);
    pnh.param("mount_yaw", mount_yaw, mount_yaw);
    urdf = pnh.param<std::string>("urdf", "");
    world = pnh.param<std::string>("world", "");
  });
}
