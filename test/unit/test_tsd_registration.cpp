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
