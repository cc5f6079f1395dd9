// The TsdMapper's gate on plain values: odometry late, never, found after the first scans, out
// of order; the mount missing then present; a reset.
#include "reflection_classifier/mapper_scan_gate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rc = reflection_classifier;
using Gate = rc::MapperScanGate;

namespace {

constexpr int64_t kSecond = 1'000'000'000;

Gate::Input odometry(double x, double y = 0.0, double yaw = 0.0) {
  Gate::Input input;
  input.odometry = rc::Pose2D{x, y, yaw};
  return input;
}

Gate::Input withoutOdometry(bool has_base = false, std::optional<rc::Pose2D> mount = std::nullopt,
                            int64_t clock_ns = 0) {
  Gate::Input input;
  input.has_base = has_base;
  input.mount = mount;
  input.clock_ns = clock_ns;
  return input;
}

Gate withRobotDescription() {
  rc::MapperScanGateOptions options;
  options.mount_expected = true;
  return Gate(options);
}

// The verdict on a scan without odometry whose base tf has no mount for at `clock_ns`.
Gate::Verdict mountMissingAt(Gate& gate, int64_t clock_ns) {
  return gate.decide(withoutOdometry(true, std::nullopt, clock_ns)).verdict;
}

void expectPose(const rc::Pose2D& actual, double x, double y, double yaw) {
  EXPECT_NEAR(actual.x, x, 1e-9);
  EXPECT_NEAR(actual.y, y, 1e-9);
  EXPECT_NEAR(actual.yaw, yaw, 1e-9);
}

}  // namespace

TEST(MapperScanGate, OdometryTooLateDropsTheScanAndSendsTheCorrectionAgain) {
  Gate gate;
  EXPECT_TRUE(gate.waitsForOdometry());
  const Gate::Decision first = gate.decide(odometry(2.0));
  EXPECT_EQ(first.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(first.child, Gate::MapChild::kOdometry);
  EXPECT_FALSE(first.odometry_delta);  // nothing to move from
  // The mapper put the sensor at (3, 1): map -> odom is the shift by (1, 1).
  expectPose(gate.placeInMap(first, {3.0, 1.0, 0.0}), 1.0, 1.0, 0.0);

  // The next scan's odometry did not come within the wait.
  const Gate::Decision late = gate.decide(withoutOdometry());
  EXPECT_EQ(late.verdict, Gate::Verdict::kDropNoOdometry);
  ASSERT_TRUE(late.resend_correction);
  expectPose(*late.resend_correction, 1.0, 1.0, 0.0);
  EXPECT_TRUE(gate.waitsForOdometry());

  // The one after has it: its prior spans the dropped scan.
  const Gate::Decision next = gate.decide(odometry(2.5));
  EXPECT_EQ(next.verdict, Gate::Verdict::kIntegrate);
  ASSERT_TRUE(next.odometry_delta);
  expectPose(*next.odometry_delta, 0.5, 0.0, 0.0);
  EXPECT_EQ(gate.droppedWithoutOdometry(), 1u);
}

TEST(MapperScanGate, OdometryThatNeverComesIsWaitedForFiveScansThenNotAtAll) {
  Gate gate;
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(gate.waitsForOdometry(), i < 5) << i;
    const Gate::Decision decision = gate.decide(withoutOdometry());
    EXPECT_EQ(decision.verdict, Gate::Verdict::kIntegrate) << i;
    EXPECT_EQ(decision.child, Gate::MapChild::kSensor) << i;
    EXPECT_FALSE(decision.odometry_delta) << i;
    EXPECT_FALSE(decision.sensor_in_child) << i;
    // Without odometry the map frame is the sensor's parent: the transform is the pose.
    expectPose(gate.placeInMap(decision, {0.1 * i, 0.0, 0.0}), 0.1 * i, 0.0, 0.0);
  }
  EXPECT_FALSE(gate.odometrySeen());
  EXPECT_EQ(gate.droppedWithoutOdometry(), 0u);
}

TEST(MapperScanGate, OdometryFoundAfterTheFirstScansIsNeededFromThenOn) {
  Gate gate;
  for (int i = 0; i < 7; ++i) gate.decide(withoutOdometry());
  EXPECT_FALSE(gate.waitsForOdometry());
  const Gate::Decision found = gate.decide(odometry(0.0));
  EXPECT_EQ(found.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(found.child, Gate::MapChild::kOdometry);
  EXPECT_FALSE(found.odometry_delta);
  EXPECT_TRUE(gate.odometrySeen());
  EXPECT_TRUE(gate.waitsForOdometry());
  // No correction sent yet: nothing to send again.
  const Gate::Decision missing = gate.decide(withoutOdometry());
  EXPECT_EQ(missing.verdict, Gate::Verdict::kDropNoOdometry);
  EXPECT_FALSE(missing.resend_correction);
}

TEST(MapperScanGate, OdometryOutOfOrderGivesTheMotionBackInThePreviousSensorFrame) {
  Gate gate;
  gate.decide(odometry(1.0));
  // A scan of an earlier stamp: its odometry lies behind.
  const Gate::Decision back = gate.decide(odometry(0.4));
  ASSERT_TRUE(back.odometry_delta);
  expectPose(*back.odometry_delta, -0.6, 0.0, 0.0);
  // Facing +y, one metre along y is one metre ahead.
  gate.decide(odometry(0.0, 0.0, M_PI / 2));
  const Gate::Decision ahead = gate.decide(odometry(0.0, 1.0, M_PI / 2));
  ASSERT_TRUE(ahead.odometry_delta);
  expectPose(*ahead.odometry_delta, 1.0, 0.0, 0.0);
}

TEST(MapperScanGate, AnExpectedMountIsWaitedForThenUsed) {
  Gate gate = withRobotDescription();
  EXPECT_EQ(mountMissingAt(gate, 5 * kSecond), Gate::Verdict::kDropWaitingForMount);
  EXPECT_EQ(mountMissingAt(gate, 6 * kSecond), Gate::Verdict::kDropWaitingForMount);
  // robot_state_publisher is up: the mapper places the base.
  const rc::Pose2D mount{0.2, 0.0, M_PI};
  const Gate::Decision mounted = gate.decide(withoutOdometry(true, mount, 6 * kSecond + 1));
  EXPECT_EQ(mounted.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(mounted.child, Gate::MapChild::kBase);
  // The sensor at (1, 0) facing -x sits 0.2 m ahead of the base, turned round: the base is at
  // (0.8, 0) facing +x.
  expectPose(gate.placeInMap(mounted, {1.0, 0.0, M_PI}), 0.8, 0.0, 0.0);
  EXPECT_EQ(gate.droppedWaitingForMount(), 2u);
  // Once seen, a mount that tf misses for a scan is not waited for again.
  const Gate::Decision missed = gate.decide(withoutOdometry(true, std::nullopt, 7 * kSecond));
  EXPECT_EQ(missed.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(missed.child, Gate::MapChild::kSensor);
}

TEST(MapperScanGate, AMountThatNeverComesIsWaitedForTwoSeconds) {
  Gate gate = withRobotDescription();
  EXPECT_EQ(mountMissingAt(gate, 10 * kSecond), Gate::Verdict::kDropWaitingForMount);
  EXPECT_EQ(mountMissingAt(gate, 12 * kSecond - 1), Gate::Verdict::kDropWaitingForMount);
  const Gate::Decision given_up = gate.decide(withoutOdometry(true, std::nullopt, 12 * kSecond));
  EXPECT_EQ(given_up.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(given_up.child, Gate::MapChild::kSensor);
}

TEST(MapperScanGate, WithoutARobotDescriptionOrABaseNothingWaitsForTheMount) {
  Gate gate;  // no robot description
  EXPECT_EQ(gate.decide(withoutOdometry(true)).child, Gate::MapChild::kSensor);
  EXPECT_EQ(gate.decide(withoutOdometry(true, rc::Pose2D{0.1, 0.0, 0.0})).child,
            Gate::MapChild::kBase);
  Gate sensor_is_base = withRobotDescription();
  const Gate::Decision decision = sensor_is_base.decide(withoutOdometry(false));
  EXPECT_EQ(decision.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(decision.child, Gate::MapChild::kSensor);
  EXPECT_EQ(sensor_is_base.droppedWaitingForMount(), 0u);
}

TEST(MapperScanGate, WithOdometryTheMountIsNotLookedAt) {
  Gate gate = withRobotDescription();
  Gate::Input input = odometry(0.0);
  input.has_base = true;
  const Gate::Decision decision = gate.decide(input);
  EXPECT_EQ(decision.verdict, Gate::Verdict::kIntegrate);
  EXPECT_EQ(decision.child, Gate::MapChild::kOdometry);
}

TEST(MapperScanGate, AResetForgetsThePriorAndTheCorrectionNotTheOdometry) {
  Gate gate;
  gate.placeInMap(gate.decide(odometry(1.0)), {1.0, 0.0, 0.0});
  gate.reset();
  const Gate::Decision first = gate.decide(odometry(1.5));
  EXPECT_FALSE(first.odometry_delta);
  gate.reset();
  const Gate::Decision missing = gate.decide(withoutOdometry());
  EXPECT_EQ(missing.verdict, Gate::Verdict::kDropNoOdometry);
  EXPECT_FALSE(missing.resend_correction);
}
