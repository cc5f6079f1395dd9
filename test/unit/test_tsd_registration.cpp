// Registration against the TSD field: a known offset recovered, implausible fits rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "reflection_classifier/tsd_registration.h"
#include "room_world.h"

namespace rc = reflection_classifier;
namespace emulator = reflection_classifier::emulator;
using rc::testing::firstEchoes;
using rc::testing::kRoom;
using rc::testing::roomGrid;

// A scan of the room from `truth`, registered from 10 cm and 5 degrees off.
class RoomOffset : public ::testing::Test {
 protected:
  const emulator::ScannerModel model{emulator::parseWorld(kRoom, "room.yaml"), 1};
  const rc::TsdGrid grid = roomGrid(model);
  const rc::Pose2D truth{2.0, 2.6, 0.4};
  const rc::RangeScan scan = firstEchoes(model, truth, 7);
  const rc::Pose2D start{truth.x + 0.1, truth.y - 0.05, truth.yaw + 5.0 * M_PI / 180.0};
};

TEST_F(RoomOffset, RegistrationRecoversTenCentimetresAndFiveDegrees) {
  const rc::RegistrationResult r = rc::registerScan(grid, scan, start);
  std::printf("registration: error %.4f m, %.3f deg, rms %.4f, inliers %.2f, %d iterations\n",
              std::hypot(r.pose.x - truth.x, r.pose.y - truth.y),
              (r.pose.yaw - truth.yaw) * 180 / M_PI, r.rms, r.inlier_share, r.iterations);
  EXPECT_TRUE(r.accepted);
  EXPECT_LT(std::hypot(r.pose.x - truth.x, r.pose.y - truth.y), 0.01);
  EXPECT_LT(std::abs(r.pose.yaw - truth.yaw), 0.5 * M_PI / 180.0);
}

TEST(TsdRegistration, RejectsAJumpBeyondMaxJump) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  const rc::TsdGrid grid = roomGrid(model);
  const rc::Pose2D truth{2.0, 2.6, 0.4};
  const rc::RangeScan scan = firstEchoes(model, truth, 7);
  rc::RegistrationOptions options;
  options.max_jump = 0.05;  // the fit moves 10 cm: more than allowed
  const rc::RegistrationResult r =
      rc::registerScan(grid, scan, {truth.x + 0.1, truth.y, truth.yaw}, options);
  EXPECT_FALSE(r.accepted);
}

TEST(TsdRegistration, TooFewPointsKeepThePrediction) {
  const rc::TsdGrid grid;
  rc::RangeScan scan;
  scan.angles = {0.0f, 0.1f};
  scan.ranges = {1.0f, std::numeric_limits<float>::infinity()};
  const rc::Pose2D prediction{1.0, 2.0, 0.3};
  const rc::RegistrationResult r = rc::registerScan(grid, scan, prediction);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.pose.x, prediction.x);
  EXPECT_EQ(r.pose.yaw, prediction.yaw);
}

TEST_F(RoomOffset, GivesUpAfterTheCoarsestLevelOnlyAboveTheGivenRms) {
  const rc::RegistrationResult full = rc::registerScan(grid, scan, start);
  ASSERT_TRUE(full.accepted);
  const rc::RegistrationOptions defaults;
  // A bar the fit clears changes nothing.
  const rc::RegistrationResult cleared =
      rc::registerScan(grid, scan, start, defaults, 2.0 * full.rms);
  EXPECT_EQ(cleared.pose.x, full.pose.x);
  EXPECT_EQ(cleared.pose.yaw, full.pose.yaw);
  EXPECT_EQ(cleared.iterations, full.iterations);
  EXPECT_TRUE(cleared.accepted);
  // One it cannot clear stops it after the coarsest level's iterations, not accepted.
  const rc::RegistrationResult given_up =
      rc::registerScan(grid, scan, start, defaults, 0.5 * full.rms);
  EXPECT_FALSE(given_up.accepted);
  EXPECT_LE(given_up.iterations, defaults.iterations);
  EXPECT_LT(given_up.iterations, full.iterations);
  EXPECT_GT(given_up.rms, 0.5 * full.rms);
}

// Pulled toward a prediction 5 mm and 0.1 degrees off, with the weights of the emulator's
// odometry at walking speed (which outweigh one scan): the fit stays near the prediction, the
// room fixes the position (constrained), and the scan's own pose, the pull taken back out, is
// the unpulled fit's.
TEST_F(RoomOffset, TheScanPoseTakesThePullBackOut) {
  const rc::RegistrationResult alone = rc::registerScan(grid, scan, truth);
  rc::RegistrationOptions options;
  options.prediction_weight_position = 3000.0;
  options.prediction_weight_yaw = 26000.0;
  const rc::Pose2D prediction{truth.x + 0.005, truth.y, truth.yaw + 0.002};
  const rc::RegistrationResult pulled = rc::registerScan(grid, scan, prediction, options);
  std::printf("pulled: %.4f m, %.4f rad from the unpulled fit; its scan pose %.5f m, %.5f rad\n",
              std::hypot(pulled.pose.x - alone.pose.x, pulled.pose.y - alone.pose.y),
              pulled.pose.yaw - alone.pose.yaw,
              std::hypot(pulled.scan_pose.x - alone.pose.x, pulled.scan_pose.y - alone.pose.y),
              pulled.scan_pose.yaw - alone.pose.yaw);
  ASSERT_TRUE(alone.accepted && pulled.accepted);
  EXPECT_TRUE(alone.constrained);
  EXPECT_TRUE(pulled.constrained);
  EXPECT_GT(std::abs(pulled.pose.yaw - alone.pose.yaw), 0.001);  // the pull is felt
  EXPECT_LT(std::hypot(pulled.scan_pose.x - alone.pose.x, pulled.scan_pose.y - alone.pose.y),
            0.001);
  EXPECT_LT(std::abs(pulled.scan_pose.yaw - alone.pose.yaw), 0.0003);
  EXPECT_LT(std::abs(pulled.scan_yaw - alone.pose.yaw), 0.0003);
  // Without a pull the scan's pose is the pose.
  EXPECT_EQ(alone.scan_pose.x, alone.pose.x);
  EXPECT_EQ(alone.scan_pose.yaw, alone.pose.yaw);
}

// An 80 m corridor, its ends beyond the grid's 30 m range, and a prediction 5 cm off along it and
// 3 cm across: across, the scan's walls outweigh an odometry a tenth as firm as the emulator's
// and fix the position; along it nothing does (not constrained), and the prediction holds.
TEST(TsdRegistration, AlongACorridorThePredictionHoldsThePosition) {
  const emulator::ScannerModel model(
      emulator::parseWorld("segments:\n"
                           "  - {from: [0, 0], to: [80, 0], material: wall}\n"
                           "  - {from: [80, 2], to: [0, 2], material: wall}\n"
                           "trajectory: {waypoints: [[40, 1]]}\n",
                           "corridor.yaml"),
      1);
  rc::TsdGrid grid;
  for (double x : {36.0, 38.0, 40.0, 42.0, 44.0})
    grid.integrate(firstEchoes(model, {x, 1.0, 0.0}, static_cast<uint64_t>(x)), {x, 1.0, 0.0});
  const rc::RangeScan scan = firstEchoes(model, {40.0, 1.0, 0.0}, 99);
  const rc::Pose2D prediction{40.05, 1.03, 0.0};
  rc::RegistrationOptions options;
  options.prediction_weight_position = 100.0;
  options.prediction_weight_yaw = 1000.0;
  const rc::RegistrationResult r = rc::registerScan(grid, scan, prediction, options);
  std::printf("corridor: along %.4f m, across %.4f m from the truth\n", r.pose.x - 40.0,
              r.pose.y - 1.0);
  ASSERT_TRUE(r.accepted);
  EXPECT_FALSE(r.constrained);
  EXPECT_NEAR(r.pose.x, prediction.x, 0.005);
  EXPECT_NEAR(r.pose.y, 1.0, 0.005);
  // The walls fix the yaw there: a prediction 0.5 mrad off, held with the emulator's odometry's
  // weight, pulls the fit, and the scan's own yaw, the pull taken out, is the unpulled fit's.
  const rc::Pose2D turned_prediction{40.0, 1.0, 0.0005};
  const rc::RegistrationResult alone = rc::registerScan(grid, scan, turned_prediction);
  options.prediction_weight_yaw = 80000.0;
  const rc::RegistrationResult turned = rc::registerScan(grid, scan, turned_prediction, options);
  std::printf("corridor: yaw %.5f rad held, %.5f the scan's own, %.5f unpulled\n", turned.pose.yaw,
              turned.scan_yaw, alone.pose.yaw);
  ASSERT_TRUE(turned.accepted && alone.accepted);
  EXPECT_GT(std::abs(turned.pose.yaw - alone.pose.yaw), 0.0002);
  EXPECT_LT(std::abs(turned.scan_yaw - alone.pose.yaw), 0.0001);
}
