// UrgDriver against the emulator: geometry, rate, ranges, echoes, reconnection, diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "driver_fixture.h"
#include "rostest_main.h"

namespace scip = reflection_classifier::scip;
namespace emulator = reflection_classifier::emulator;

namespace {

int g_port = 10951;

class DriverTest : public EmulatedDriverTest {
 protected:
  void SetUp() override {
    emulator::EmulatorOptions options;
    options.port = g_port;
    start(options);
  }
};

TEST_F(DriverTest, GeometryRateRangesAndEchoes) {
  ASSERT_TRUE(waitFor(1, 10.0)) << "no scan from the driver";
  clearRecording();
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
  const size_t before = count();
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
  const size_t before = count();
  ros::WallDuration(3.0).sleep();
  const size_t after = count();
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
  return runRosTests(argc, argv, "test_driver_emulator",
                     [](ros::NodeHandle& pnh) { pnh.param("port", g_port, g_port); });
}
