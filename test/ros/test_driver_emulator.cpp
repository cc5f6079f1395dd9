// UrgDriver against the emulator: geometry, rate, ranges, echoes, reconnection, diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "reflection_classifier/emulator/emulator.h"

namespace scip = reflection_classifier::scip;
namespace emulator = reflection_classifier::emulator;

namespace {

int g_port = 10951;

class DriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = std::make_shared<emulator::ScannerModel>(
        emulator::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"), 1);
    startEmulator();
    sub_ = nh_.subscribe("echoes", 100, &DriverTest::onScan, this);
    diag_sub_ = nh_.subscribe("diagnostics", 100, &DriverTest::onDiagnostics, this);
    first_sub_ = nh_.subscribe("first", 10, &DriverTest::onFirst, this);
  }
  // The emulator's observer and the subscriptions end before the members they use go.
  void TearDown() override {
    emulator_->stop();
    sub_.shutdown();
    diag_sub_.shutdown();
    first_sub_.shutdown();
  }

  void startEmulator() {
    emulator::EmulatorOptions options;
    options.port = g_port;
    emulator_ = std::make_unique<emulator::ScipEmulator>(model_, options);
    emulator_->setObserver([this](const emulator::SimulatedScan& scan, const scip::DataRequest&) {
      std::lock_guard<std::mutex> lock(mutex_);
      served_poses_.push_back(scan.sensor_pose);
    });
    std::string error;
    ASSERT_TRUE(emulator_->start(error)) << error;
  }

  void onScan(const sensor_msgs::MultiEchoLaserScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    scans_.push_back(msg);
    arrivals_.push_back(ros::WallTime::now());
  }
  void onFirst(const sensor_msgs::LaserScan::ConstPtr&) { ++first_count_; }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    for (const auto& status : msg->status) {
      for (const auto& kv : status.values) {
        if (kv.key == "Scans dropped")
          dropped_reported_ = std::max(dropped_reported_.load(), std::stoi(kv.value));
      }
    }
  }

  bool waitFor(size_t scans, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (scans_.size() >= scans) return true;
      }
      ros::WallDuration(0.005).sleep();
    }
    return false;
  }

  ros::NodeHandle nh_;
  ros::Subscriber sub_, diag_sub_, first_sub_;
  std::shared_ptr<emulator::ScannerModel> model_;
  std::unique_ptr<emulator::ScipEmulator> emulator_;
  std::mutex mutex_;
  std::vector<sensor_msgs::MultiEchoLaserScan::ConstPtr> scans_;
  std::vector<ros::WallTime> arrivals_;
  std::vector<reflection_classifier::Pose2D> served_poses_;
  std::atomic<int> dropped_reported_{0};
  std::atomic<int> first_count_{0};
};

TEST_F(DriverTest, GeometryRateRangesAndEchoes) {
  ASSERT_TRUE(waitFor(1, 10.0)) << "no scan from the driver";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    scans_.clear();
    arrivals_.clear();
    served_poses_.clear();
  }
  ASSERT_TRUE(waitFor(161, 10.0));
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& scan = *scans_.front();
  EXPECT_EQ(scan.ranges.size(), 1081u);
  EXPECT_EQ(scan.intensities.size(), 1081u);
  EXPECT_EQ(scan.header.frame_id, "laser");
  EXPECT_NEAR(scan.angle_min, -135.0 * M_PI / 180.0, 1e-5);
  EXPECT_NEAR(scan.angle_max, 135.0 * M_PI / 180.0, 1e-5);
  EXPECT_NEAR(scan.angle_increment, 0.25 * M_PI / 180.0, 1e-7);
  EXPECT_NEAR(scan.scan_time, 0.025, 1e-6);
  EXPECT_NEAR(scan.range_max, 60.0, 1e-6);

  const double seconds = (arrivals_[160] - arrivals_[0]).toSec();
  const double rate = 160.0 / seconds;
  std::printf("driver rate %.2f Hz\n", rate);
  EXPECT_NEAR(rate, 40.0, 2.0);
  for (size_t i = 1; i < scans_.size(); ++i)
    EXPECT_GT(scans_[i]->header.stamp, scans_[i - 1]->header.stamp);

  // Range to the plain part of the top wall (y = 6, x in [0, 4]) along the +90 degree beam,
  // from the pose the emulator served each scan at.
  ASSERT_GE(served_poses_.size(), scans_.size() - 2);
  std::vector<double> errors;
  int glass_double_echoes = 0;
  const size_t offset = served_poses_.size() - scans_.size();
  for (size_t i = 0; i < scans_.size(); ++i) {
    const reflection_classifier::Pose2D& pose = served_poses_[i + offset];
    const size_t beam = 540 + 360;
    const double a = pose.yaw + scans_[i]->angle_min + beam * scans_[i]->angle_increment;
    if (std::sin(a) < 0.5) continue;
    const double t = (6.0 - pose.y) / std::sin(a);
    const double x = pose.x + t * std::cos(a);
    if (x < 0.2 || x > 3.8) continue;
    errors.push_back(std::abs(scans_[i]->ranges[beam].echoes.front() - t));
    // Beams towards the glass pane (y = 0, x in [3, 4.5]) with a second echo from the niche.
    for (size_t b = 0; b < scans_[i]->ranges.size(); ++b) {
      const auto& echoes = scans_[i]->ranges[b].echoes;
      if (echoes.size() >= 2 && echoes[1] - echoes[0] > 0.5) ++glass_double_echoes;
    }
  }
  ASSERT_GE(errors.size(), 20u);
  std::sort(errors.begin(), errors.end());
  std::printf("range error to the wall: median %.4f m, 95%% %.4f m over %zu scans\n",
              errors[errors.size() / 2], errors[errors.size() * 95 / 100], errors.size());
  EXPECT_LT(errors[errors.size() / 2], 0.03);
  EXPECT_GT(glass_double_echoes, 100);
}

TEST_F(DriverTest, ReconnectsWithinTwoSecondsAfterRestart) {
  ASSERT_TRUE(waitFor(5, 10.0));
  emulator_->stop();
  emulator_.reset();
  ros::WallDuration(1.0).sleep();
  size_t before;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    before = scans_.size();
  }
  const ros::WallTime restarted = ros::WallTime::now();
  startEmulator();
  ASSERT_TRUE(waitFor(before + 1, 5.0)) << "driver did not come back";
  double delay;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    delay = (arrivals_[before] - restarted).toSec();
  }
  std::printf("first scan %.3f s after the emulator restarted\n", delay);
  EXPECT_LT(delay, 2.0);
}

TEST_F(DriverTest, CorruptedLinesAreCountedWhilePublishingGoesOn) {
  ASSERT_TRUE(waitFor(5, 10.0));
  emulator::FaultInjection faults;
  faults.corrupt_every_lines = 200;  // about 100 data lines per scan here: one scan in two
  emulator_->setFaults(faults);
  size_t before;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    before = scans_.size();
  }
  ros::WallDuration(3.0).sleep();
  size_t after;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    after = scans_.size();
  }
  const double published_rate = (after - before) / 3.0;
  std::printf("rate with corrupted lines %.1f Hz, dropped reported %d\n", published_rate,
              dropped_reported_.load());
  EXPECT_GT(published_rate, 10.0);
  EXPECT_LT(published_rate, 32.0);
  EXPECT_GT(dropped_reported_.load(), 10);
}

TEST_F(DriverTest, DerivedScansOnlyWhenSubscribed) {
  ASSERT_TRUE(waitFor(5, 10.0));
  ros::WallDuration(1.0).sleep();
  EXPECT_GT(first_count_.load(), 20);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_driver_emulator");
  ros::NodeHandle pnh("~");
  pnh.param("port", g_port, g_port);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
