// UnexplainedTurn: the turn per metre an odometry misses, measured from registered yaws whose
// errors telescope, silent until a quarter of its horizon was driven, and forgotten over it.
#include "reflection_classifier/unexplained_turn.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace rc = reflection_classifier;

namespace {

// `steps` of `driven` m whose odometry misses `per_metre` rad/m, each registered yaw 1 mrad off
// (the error is the pose's against the map, so a step's error is the difference of two).
void drive(rc::UnexplainedTurn& turn, int steps, double driven, double per_metre, std::mt19937& rng,
           double& last_error) {
  std::normal_distribution<double> noise(0.0, 0.001);
  for (int i = 0; i < steps; ++i) {
    const double error = noise(rng);
    turn.observe(driven, per_metre * driven + error - last_error);
    last_error = error;
  }
}

}  // namespace

// 1.25 cm steps (0.5 m/s at 40 Hz): 0.01 rad/m is measured to 2 mrad/m after a metre; an
// odometry that misses nothing reads under 2 mrad/m, the noise the mapper ignores below the
// stated 0.002 rad/m.
TEST(UnexplainedTurn, MeasuresTheMissedTurnPerMetre) {
  std::mt19937 rng(7);
  double last_error = 0.0;
  rc::UnexplainedTurn biased, exact;
  drive(biased, 80, 0.0125, 0.01, rng, last_error);
  EXPECT_NEAR(biased.perMetre(), 0.01, 0.002);
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937 other(seed);
    last_error = 0.0;
    exact.reset();
    drive(exact, 400, 0.0125, 0.0, other, last_error);
    EXPECT_LT(std::abs(exact.perMetre()), 0.002) << "seed " << seed;
  }
}

// Nothing is claimed before a quarter of the horizon (0.25 m of 1 m); after the odometry's
// error stops, it is forgotten within 5 m; a step that is no number is ignored.
TEST(UnexplainedTurn, WaitsForAQuarterOfTheHorizonAndForgets) {
  std::mt19937 rng(11);
  double last_error = 0.0;
  rc::UnexplainedTurn turn(1.0);
  drive(turn, 19, 0.0125, 0.02, rng, last_error);  // 0.2375 m
  EXPECT_EQ(turn.perMetre(), 0.0);
  drive(turn, 2, 0.0125, 0.02, rng, last_error);
  EXPECT_NEAR(turn.perMetre(), 0.02, 0.01);
  drive(turn, 140, 0.0125, 0.02, rng, last_error);  // 2 m in all
  EXPECT_NEAR(turn.perMetre(), 0.02, 0.002);
  // Without forgetting, 2 of 7 m at 0.02 rad/m would still read 5.7 mrad/m.
  drive(turn, 400, 0.0125, 0.0, rng, last_error);
  EXPECT_LT(std::abs(turn.perMetre()), 0.002);
  const double before = turn.perMetre();
  turn.observe(std::nan(""), 0.1);
  turn.observe(0.01, std::numeric_limits<double>::infinity());
  turn.observe(-1.0, 0.1);
  EXPECT_EQ(turn.perMetre(), before);
}
