// OdometryCalibration: the systematic errors of a wheel odometry, estimated from steps the scan
// matcher fixed, applied only once enough was driven, and deaf to steps no calibration explains.
#include <gtest/gtest.h>

#include <random>

#include "reflection_classifier/odometry_calibration.h"

namespace rc = reflection_classifier;

namespace {

struct OdometryErrors {
  double scale = 0.0, turn_scale = 0.0, turn_per_metre = 0.0;
};

// A step of the true motion as an odometry with these errors reads it.
rc::Pose2D readOdometry(const rc::Pose2D& truth, const OdometryErrors& e) {
  const double driven = truth.translation().norm();
  return {truth.x * (1.0 + e.scale), truth.y * (1.0 + e.scale),
          truth.yaw * (1.0 + e.turn_scale) - e.turn_per_metre * driven};
}

// Drives `steps` of `step`, registered with 1 mm and 1 mrad of noise on each pose (a scan
// matcher's error is on the pose against the map, so between poses it telescopes).
void drive(rc::OdometryCalibration& calibration, const rc::Pose2D& step, int steps,
           const OdometryErrors& errors, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.001);
  const auto registeredError = [&] { return rc::Pose2D{noise(rng), noise(rng), noise(rng)}; };
  rc::Pose2D truth, previous = registeredError();
  for (int i = 0; i < steps; ++i) {
    const rc::Pose2D next = truth.compose(step);
    const rc::Pose2D error = registeredError();
    const rc::Pose2D registered = truth.compose(previous).inverse().compose(next.compose(error));
    EXPECT_TRUE(calibration.observe(readOdometry(step, errors), registered));
    truth = next;
    previous = error;
  }
}

}  // namespace

// 1.25 cm steps (0.5 m/s at 40 Hz), gently curving: an odometry 3 % long and turning 0.02 rad/m
// too little is measured to within 0.3 % and 2 mrad/m after 5 m, and its corrected steps are
// then closer to the truth than the raw ones by an order of magnitude.
TEST(OdometryCalibration, MeasuresScaleAndTurnPerMetreFromRegisteredSteps) {
  rc::OdometryCalibration calibration(2.0);
  std::mt19937 rng(3);
  const rc::Pose2D step{0.0125, 0.0005, 0.002};
  const OdometryErrors errors{0.03, 0.0, 0.02};
  drive(calibration, step, 400, errors, rng);
  ASSERT_TRUE(calibration.calibrated());
  EXPECT_NEAR(calibration.scale(), 1.0 / 1.03, 0.003);
  EXPECT_NEAR(calibration.turnPerMetre(), 0.02, 0.002);
  EXPECT_EQ(calibration.turnScale(), 1.0);  // 0.8 rad turned: too little to tell the scale
  const rc::Pose2D corrected = calibration.correct(readOdometry(step, errors));
  EXPECT_NEAR(corrected.x, step.x, 4e-5);      // raw: 3.75e-4 off
  EXPECT_NEAR(corrected.yaw, step.yaw, 3e-5);  // raw: 2.5e-4 off
}

// Driving straight and turning on the spot, each for a while: a turn 5 % short and 0.01 rad/m of
// unequal wheels are told apart, to 0.5 % and 1 mrad/m.
TEST(OdometryCalibration, TellsTheTurnsScaleFromTheTurnPerMetre) {
  rc::OdometryCalibration calibration(2.0);
  std::mt19937 rng(5);
  const OdometryErrors errors{0.0, -0.05, 0.01};
  for (int leg = 0; leg < 4; ++leg) {
    drive(calibration, {0.0125, 0.0, 0.0}, 200, errors, rng);
    drive(calibration, {0.0, 0.0, 0.02}, 100, errors, rng);
  }
  ASSERT_TRUE(calibration.calibrated());
  EXPECT_NEAR(calibration.turnScale(), 1.0 / 0.95, 0.005);
  EXPECT_NEAR(calibration.turnPerMetre(), 0.01, 0.001);
  EXPECT_NEAR(calibration.scale(), 1.0, 0.002);
}

// Before min_distance is observed the odometry passes unchanged; a step off by more than any
// calibration explains is refused; estimates beyond the limits are held at them.
TEST(OdometryCalibration, LeavesOdometryAloneUntilEnoughIsDrivenAndBoundsTheEstimate) {
  rc::OdometryCalibration calibration(2.0);
  const rc::Pose2D odometry{0.01, 0.0, 0.0};
  const rc::Pose2D too_long_and_turning{0.0135, 0.0, 0.0105};
  for (int i = 0; i < 199; ++i) ASSERT_TRUE(calibration.observe(odometry, too_long_and_turning));
  EXPECT_FALSE(calibration.calibrated());
  EXPECT_EQ(calibration.summary(),
            "measuring: 1.99 of 2.00 m driven where the scan fixes the pose");
  const rc::Pose2D unchanged = calibration.correct(odometry);
  EXPECT_EQ(unchanged.x, odometry.x);
  EXPECT_EQ(unchanged.yaw, odometry.yaw);
  EXPECT_FALSE(calibration.observe(odometry, {0.3, 0.0, 0.0}));  // a fit jumping onto the map
  EXPECT_FALSE(calibration.observe(odometry, {0.01, 0.0, 0.1}));
  EXPECT_NEAR(calibration.observedDistance(), 1.99, 1e-9);
  calibration.observe(odometry, too_long_and_turning);
  calibration.observe(odometry, too_long_and_turning);
  ASSERT_TRUE(calibration.calibrated());
  EXPECT_DOUBLE_EQ(calibration.scale(), 1.0 + rc::OdometryCalibration::kMaxScaleError);
  EXPECT_DOUBLE_EQ(calibration.turnPerMetre(), rc::OdometryCalibration::kMaxTurnPerMetre);
  EXPECT_EQ(calibration.summary(),
            "translation x 1.2000, turn x 1.0000, +0.1000 rad per metre (from 2.0 m)");
  calibration.reset();
  EXPECT_FALSE(calibration.calibrated());
  EXPECT_DOUBLE_EQ(calibration.scale(), 1.0);
}
