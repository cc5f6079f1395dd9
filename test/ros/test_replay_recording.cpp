// replay.launch on the real recording: every scan mapped at the recorded rate, no jump above
// 10 cm between consecutive poses, the map saved as an image.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <vector>

#include "replay_start.h"
#include "rostest_main.h"

namespace {

constexpr int kRecordedScans = 222;
constexpr double kRecordedRate = 35.3;  // scans per second in the bag

TEST(ReplayRecording, ChainKeepsTheRecordedRateAndMapsWithoutJumps) {
  ros::NodeHandle pnh("~");
  const std::string bag = pnh.param<std::string>("bag", "");
  if (!std::ifstream(bag).good()) GTEST_SKIP() << "no shared data at " << bag;
  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<geometry_msgs::Point> positions;
  std::vector<ros::WallTime> arrivals;
  int filtered_scans = 0;
  ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "pose", 300, [&](const geometry_msgs::PoseStamped::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        positions.push_back(msg->pose.position);
        arrivals.push_back(ros::WallTime::now());
      });
  ros::Subscriber scan_sub = nh.subscribe<sensor_msgs::LaserScan>(
      "prefilter/scan", 300, [&](const sensor_msgs::LaserScan::ConstPtr&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++filtered_scans;
      });
  ASSERT_TRUE(startPausedPlayback());
  // Until the bag has ended: two seconds without a pose after the first one.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::WallTime::now() < deadline) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (!arrivals.empty() && ros::WallTime::now() - arrivals.back() > ros::WallDuration(2.0)) break;
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GT(positions.size(), 10u) << "the mapper published no poses";
  double largest_step = 0.0;
  for (size_t i = 1; i < positions.size(); ++i)
    largest_step = std::max(largest_step, std::hypot(positions[i].x - positions[i - 1].x,
                                                     positions[i].y - positions[i - 1].y));
  const double seconds = (arrivals.back() - arrivals.front()).toSec();
  const double rate = (arrivals.size() - 1) / seconds;
  std::printf(
      "replay: %d pre-filtered scans, %zu poses of %d scans in %.2f s (%.1f Hz, recorded "
      "%.1f Hz), largest step %.4f m\n",
      filtered_scans, positions.size(), kRecordedScans, seconds, rate, kRecordedRate, largest_step);
  EXPECT_GE(static_cast<int>(positions.size()), kRecordedScans - 2);
  EXPECT_GE(filtered_scans, kRecordedScans - 2);
  EXPECT_NEAR(rate, kRecordedRate, 0.1 * kRecordedRate);
  EXPECT_LT(largest_step, 0.10);

  std_srvs::Trigger save;
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  std::printf("replay map: /tmp/reflection_classifier_replay_recording.png (%s)\n",
              save.response.message.c_str());
  EXPECT_TRUE(std::ifstream("/tmp/reflection_classifier_replay_recording.png").good());
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_replay_recording"); }
