// UrgDriver against the emulator as one device profile, over a pseudo-terminal (serial_port)
// or TCP: beam count and rate of the profile, ranges against the world's true geometry, one
// echo per beam when the device has no multi-echo (and the diagnostics saying so), and a
// reconnect after the device hangs up.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>

#include "driver_fixture.h"
#include "rostest_main.h"

namespace scip = reflection_classifier::scip;
namespace emulator = reflection_classifier::emulator;

namespace {

std::string g_device = "UTM-30LX-EW";
std::string g_serial_port;
int g_port = 10953;

// Distance along the ray to the nearest diffuse segment, +inf when a reflective or
// transparent one comes first (their echoes are not the wall's geometry).
double trueRange(const emulator::World& world, const Eigen::Vector2d& origin, double angle) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double best = std::numeric_limits<double>::infinity();
  bool diffuse = false;
  for (const emulator::Segment& s : world.segments) {
    const Eigen::Vector2d e = s.to - s.from;
    const double denom = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d w = s.from - origin;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
    const double u = (w.x() * d.y() - w.y() * d.x()) / denom;
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) {
      best = t;
      diffuse = s.material.kind == emulator::MaterialKind::kDiffuse;
    }
  }
  return diffuse ? best : std::numeric_limits<double>::infinity();
}

class DeviceTest : public EmulatedDriverTest {
 protected:
  void SetUp() override {
    emulator::EmulatorOptions options;
    options.port = g_port;
    options.serial_port = g_serial_port;
    std::string error;
    ASSERT_TRUE(emulator::findDeviceProfile(g_device, options.device, error)) << error;
    profile_ = options.device;
    start(options);
  }

  emulator::DeviceProfile profile_;
};

TEST_F(DeviceTest, BeamsRateRangesAndEchoesOfTheProfile) {
  ASSERT_TRUE(waitFor(1, 15.0)) << "no scan from the driver on " << g_device;
  clearRecording();
  const double rate = 1.0 / profile_.parameters.scanPeriod();
  const size_t wanted = static_cast<size_t>(rate * 4.0) + 1;  // four seconds of scans
  ASSERT_TRUE(waitFor(wanted, 10.0));
  std::lock_guard<std::mutex> lock(mutex_);
  const scip::DeviceParameters& p = profile_.parameters;
  const size_t steps = static_cast<size_t>(p.max_step - p.min_step + 1);
  const double measured = (wanted - 1) / (arrivals_[wanted - 1] - arrivals_[0]).toSec();
  std::printf("%s over %s: %zu beams (profile %zu), %.2f Hz (profile %.2f Hz)\n", g_device.c_str(),
              g_serial_port.empty() ? "TCP" : g_serial_port.c_str(), scans_.front()->ranges.size(),
              steps, measured, rate);
  EXPECT_NEAR(static_cast<double>(scans_.front()->ranges.size()), steps, 0.05 * steps);
  EXPECT_NEAR(measured, rate, 0.05 * rate);
  EXPECT_NEAR(scans_.front()->range_max, p.max_range_mm / 1000.0, 1e-6);

  // Every return against the true geometry, from the pose the emulator served the scan at.
  ASSERT_GE(served_poses_.size(), scans_.size() - 2);
  const size_t offset = served_poses_.size() - scans_.size();
  std::vector<double> errors;
  size_t max_echoes = 0;
  for (size_t i = 0; i < scans_.size(); ++i) {
    const reflection_classifier::Pose2D& pose = served_poses_[i + offset];
    const auto& scan = *scans_[i];
    for (size_t b = 0; b < scan.ranges.size(); ++b) {
      max_echoes = std::max(max_echoes, scan.ranges[b].echoes.size());
      if (scan.ranges[b].echoes.empty()) continue;
      const double truth = trueRange(model_->world(), {pose.x, pose.y},
                                     pose.yaw + scan.angle_min + b * scan.angle_increment);
      if (!std::isfinite(truth) || truth > p.max_range_mm / 1000.0) continue;
      errors.push_back(std::abs(scan.ranges[b].echoes.front() - truth));
    }
  }
  ASSERT_GT(errors.size(), 1000u);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], p90 = errors[errors.size() * 9 / 10];
  std::printf(
      "range error against the world: median %.4f m, 90%% %.4f m over %zu returns; up "
      "to %zu echoes per beam\n",
      median, p90, errors.size(), max_echoes);
  EXPECT_LT(median, 0.03);
  EXPECT_LT(p90, 0.03);
  if (profile_.multi_echo) {
    EXPECT_GE(max_echoes, 2u);
  } else {
    EXPECT_EQ(max_echoes, 1u);
    EXPECT_NE(device_message_.find("no multi-echo, one echo per beam"), std::string::npos)
        << "diagnostics: '" << device_message_ << "'";
  }
  EXPECT_GT(first_count_.load(), 0);
}

TEST_F(DeviceTest, ReconnectsAfterTheDeviceHangsUp) {
  ASSERT_TRUE(waitFor(5, 15.0));
  emulator::FaultInjection faults;
  faults.drop_after_scans = 1;  // the device hangs up after its next scan
  emulator_->setFaults(faults);
  const uint64_t sessions = emulator_->statistics().sessions;
  ros::WallDuration(0.5).sleep();
  emulator_->setFaults(emulator::FaultInjection());
  const size_t before = count();
  const ros::WallTime hung_up = ros::WallTime::now();
  ASSERT_TRUE(waitFor(before + 5, 10.0)) << "the driver did not come back";
  std::printf("%s: scans again %.2f s after the hang-up\n", g_device.c_str(),
              (ros::WallTime::now() - hung_up).toSec());
  EXPECT_GT(emulator_->statistics().sessions, sessions);
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "test_driver_device", [](ros::NodeHandle& pnh) {
    pnh.param("device", g_device, g_device);
    pnh.param("serial_port", g_serial_port, g_serial_port);
    pnh.param("port", g_port, g_port);
  });
}
