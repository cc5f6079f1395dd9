// The TsdMapper in localization mode, online: the map of a first museum drive (the core mapper,
// written before the chain starts) is the map; a second drive with other sensor noise and
// odometry is tracked within 3 cm of the truth, the map file stays as it was and save_map is
// refused; a start pose 0.5 m off is reported as lost in the diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/io/scip_scan.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/tsd_mapper.h"
#include "rostest_main.h"

namespace rc = reflection_classifier;

namespace {

std::string map_file, world_file, map_bytes;
bool expect_lost = false;

std::string bytesOf(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

// The first drive: one museum loop through the pre-filter and the mapper, from the truth's
// first pose, saved as the emulator's map frame.
void writeFirstDriveMap() {
  const rc::emulator::ScannerModel model(rc::emulator::loadWorld(world_file), 1);
  rc::TsdMapperCore mapper;
  rc::PreFilter prefilter;
  rc::PreFilterResult labels;
  rc::scip::DataRequest full;
  full.name = "HE";
  for (uint64_t index = 0; index < 3700; ++index) {
    rc::emulator::SimulatedScan s;
    model.scan(index, s);
    rc::EchoScan scan;
    rc::scip::toEchoScan(s.record, model.spec(), full, scan);
    prefilter.process(scan, labels);
    if (index == 0) mapper.reset(s.sensor_pose);
    mapper.addScan(rc::mappingScan(scan, labels.labels));
  }
  if (mapper.grid().save(map_file)) map_bytes = bytesOf(map_file);
}

class Localization : public ::testing::Test {
 protected:
  void SetUp() override {
    truth_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "ground_truth/classified", 100, [this](const rc::ClassifiedScan::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          truth_[msg->header.stamp.toNSec()] = rc::fromPoseMsg(msg->sensor_pose);
        });
    pose_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
        "pose", 100, [this](const geometry_msgs::PoseStamped::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          poses_.emplace_back(msg->header.stamp.toNSec(), rc::fromPoseMsg(msg->pose));
        });
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 20, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& status : msg->status) {
            if (status.name.find("Mapper") == std::string::npos) continue;
            worst_level_ = std::max<int>(worst_level_, status.level);
            for (const auto& kv : status.values)
              if (kv.key == "Times lost") times_lost_ = std::stol(kv.value);
          }
        });
  }
  void TearDown() override {
    truth_sub_.shutdown();
    pose_sub_.shutdown();
    diagnostics_sub_.shutdown();
  }

  ros::NodeHandle nh_;
  ros::Subscriber truth_sub_, pose_sub_, diagnostics_sub_;
  std::mutex mutex_;
  std::map<uint64_t, rc::Pose2D> truth_;
  std::vector<std::pair<uint64_t, rc::Pose2D>> poses_;
  int worst_level_ = 0;
  long times_lost_ = -1;
};

TEST_F(Localization, OnTheSavedMap) {
  ASSERT_FALSE(map_bytes.empty()) << "the first drive's map was not written to " << map_file;
  // 15 s of the second drive once the mapper publishes.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!poses_.empty() && poses_.back().first - poses_.front().first > 15'000'000'000ull &&
          times_lost_ >= 0)
        break;
    }
    ASSERT_LT(ros::WallTime::now(), deadline) << "no 15 s of poses and diagnostics";
    ros::WallDuration(0.1).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  double sq = 0.0;
  size_t matched = 0;
  constexpr uint64_t kSlack = 10'000'000;  // driver and emulator stamp the scan apart
  for (const auto& [stamp, pose] : poses_) {
    const auto it = truth_.lower_bound(stamp - kSlack);
    if (it == truth_.end() || it->first > stamp + kSlack) continue;
    sq += std::pow(pose.x - it->second.x, 2) + std::pow(pose.y - it->second.y, 2);
    ++matched;
  }
  ASSERT_GT(matched, 400u);
  const double rms = std::sqrt(sq / matched);
  std::printf(
      "localization: %zu poses against the truth, RMS %.4f m, times lost %ld, worst "
      "diagnostics level %d\n",
      matched, rms, times_lost_, worst_level_);
  if (expect_lost) {
    EXPECT_GE(times_lost_, 1);
    EXPECT_GE(worst_level_, diagnostic_msgs::DiagnosticStatus::WARN);
    return;
  }
  EXPECT_LE(rms, 0.03);
  EXPECT_EQ(times_lost_, 0);
  std_srvs::Trigger save;
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_FALSE(save.response.success) << "save_map in localization mode";
  EXPECT_TRUE(bytesOf(map_file) == map_bytes) << "the map file changed";
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "test_localization", [](ros::NodeHandle& pnh) {
    map_file = pnh.param<std::string>("map_file", "");
    world_file = pnh.param<std::string>("world", "");
    expect_lost = pnh.param("expect_lost", false);
    writeFirstDriveMap();
  });
}
