// The mapper in the chain: its sensor pose against the emulator's truth, the map, the services.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>

#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include "rostest_main.h"

#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>

#include "reflection_classifier/evaluation/trajectory_error.h"
#include "reflection_classifier/geometry.h"

namespace rc = reflection_classifier;

namespace {

rc::Pose2D fromMsg(const geometry_msgs::Pose& p) {
  const auto& q = p.orientation;
  return {p.position.x, p.position.y,
          std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))};
}

TEST(MapperChain, PoseFollowsTheTruth) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::map<int64_t, rc::Pose2D> truth;  // base_link in the emulator's map, by ms
  std::vector<std::pair<ros::Time, rc::Pose2D>> estimates;
  std::atomic<int> maps{0};
  ros::Subscriber truth_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "ground_truth/pose", 200, [&](const geometry_msgs::PoseStamped::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        truth[static_cast<int64_t>(msg->header.stamp.toNSec() / 1000000)] = fromMsg(msg->pose);
      });
  ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "pose", 200, [&](const geometry_msgs::PoseStamped::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        estimates.emplace_back(msg->header.stamp, fromMsg(msg->pose));
      });
  ros::Subscriber map_sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr&) { ++maps; });
  nav_msgs::Path::ConstPtr trajectory;
  ros::Subscriber trajectory_sub =
      nh.subscribe<nav_msgs::Path>("trajectory", 1, [&](const nav_msgs::Path::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        trajectory = msg;
      });
  ros::WallDuration(12.0).sleep();

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GT(estimates.size(), 300u);
  // The truth of the sensor (mount 0.1 m ahead of base_link) at each estimate's stamp.
  const auto truthAt = [&](const ros::Time& stamp, rc::Pose2D& out) {
    const auto it = truth.lower_bound(static_cast<int64_t>(stamp.toNSec() / 1000000));
    if (it == truth.end() || it->first - static_cast<int64_t>(stamp.toNSec() / 1000000) > 20)
      return false;
    out = it->second.compose({0.1, 0.0, 0.0});
    return true;
  };
  rc::Pose2D first_truth, first_estimate;
  size_t start = 0;
  while (start < estimates.size() && !truthAt(estimates[start].first, first_truth)) ++start;
  ASSERT_LT(start, estimates.size());
  first_estimate = estimates[start].second;
  // The mapper's map frame is its first pose: compare motions relative to the first pair.
  rc::evaluation::TrajectoryError error;
  for (size_t i = start; i < estimates.size(); ++i) {
    rc::Pose2D t;
    if (!truthAt(estimates[i].first, t)) continue;
    error.add(estimates[i].second, first_estimate.compose(first_truth.inverse().compose(t)));
  }
  const size_t n = error.poses();
  ASSERT_GT(n, 200u);
  const double rms = error.rms();
  std::printf("mapper chain: %zu poses compared, RMS error %.4f m, %d maps\n", n, rms, maps.load());
  EXPECT_LT(rms, 0.05);
  EXPECT_GT(maps, 3);
  // The trajectory: the integrated poses, in order, each one also published on `pose`.
  ASSERT_TRUE(trajectory);
  EXPECT_EQ(trajectory->header.frame_id, "map");
  EXPECT_GT(trajectory->poses.size(), 20u);
  size_t found = 0, compared = 0;
  for (const auto& p : trajectory->poses) {
    if (p.header.stamp < estimates.front().first) continue;  // before this test subscribed
    ++compared;
    for (const auto& e : estimates)
      if (e.first == p.header.stamp) {
        found += std::hypot(e.second.x - p.pose.position.x, e.second.y - p.pose.position.y) < 1e-9;
        break;
      }
  }
  EXPECT_GT(compared, 20u);
  EXPECT_EQ(found, compared);

  nav_msgs::GetMap get;
  ASSERT_TRUE(ros::service::call("static_map", get));
  EXPECT_GT(get.response.map.info.width, 100u);
  std_srvs::Trigger save;
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  EXPECT_TRUE(std::ifstream("/tmp/reflection_classifier_mapper_chain.pgm").good());
  EXPECT_TRUE(std::ifstream("/tmp/reflection_classifier_mapper_chain.yaml").good());
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_mapper_chain"); }
