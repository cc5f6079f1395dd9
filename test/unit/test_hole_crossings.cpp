// Holes in straight walls, one scan at a time: silent and deep gaps between two flanks of one
// wall give crossings on its line; an object in front, a grazing view, a gap too short or too
// wide, and flanks that are no wall give none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reflection_classifier/hole_crossings.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;

namespace {

constexpr double kStep = 0.25 * M_PI / 180.0;  // the UTM-30LX-EW's 0.25 degrees
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

// A scan from the origin facing +x over +-0.6 rad; `range(angle)` gives each beam's only return
// (kNoReturn for none), `label(angle)` the pre-filter's label of it.
template <typename Range, typename Label>
std::shared_ptr<rc::StoredScan> scanOf(Range range, Label label) {
  rc::EchoScan scan;
  scan.angle_min = -0.6;
  scan.angle_increment = kStep;
  scan.offsets.push_back(0);
  std::vector<uint8_t> labels;
  for (double a = -0.6; a <= 0.6 + 1e-9; a += kStep) {
    scan.ranges.push_back(range(a));
    scan.intensities.push_back(1000.0f);
    labels.push_back(label(a));
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  }
  return rc::StoredScan::fromScan(scan, labels, rc::Pose2D(), 0);
}

uint8_t valid(double) { return rc::kValid; }

// A wall along x = 4 with a gap for |y| < half_gap whose beams get `in_gap(wall_range)`.
template <typename InGap>
std::shared_ptr<rc::StoredScan> wallWithGap(double half_gap, InGap in_gap,
                                            uint8_t (*label)(double) = valid) {
  return scanOf(
      [&](double a) {
        const double wall = 4.0 / std::cos(a);
        return static_cast<float>(std::abs(4.0 * std::tan(a)) < half_gap ? in_gap(wall) : wall);
      },
      label);
}

}  // namespace

TEST(HoleCrossings, SilentGapInAWallCrossesItsLine) {
  const auto scan = wallWithGap(0.4, [](double) { return kNoReturn; });
  const std::vector<rc::HoleCrossing> crossings = rc::holeCrossings(*scan, 0.349);
  // 0.8 m at 4 m: about 0.2 rad of beams.
  EXPECT_NEAR(static_cast<double>(crossings.size()), 0.2 / kStep, 3.0);
  for (const rc::HoleCrossing& c : crossings) {
    EXPECT_NEAR(c.point.x(), 4.0, 0.01);
    EXPECT_LT(std::abs(c.point.y()), 0.4);
    EXPECT_TRUE(c.silent);
    EXPECT_NEAR(c.facing, 4.0 / c.point.norm(), 1e-3);
    EXPECT_NEAR(c.left_flank.x(), 4.0, 0.01);
    EXPECT_NEAR(c.right_flank.x(), 4.0, 0.01);
    EXPECT_LT(c.left_flank.y(), -0.38);
    EXPECT_GT(c.right_flank.y(), 0.38);
  }
}

TEST(HoleCrossings, ReturnsFarBehindTheLineMakeAHoleThatIsNotSilent) {
  const auto crossings =
      rc::holeCrossings(*wallWithGap(0.4, [](double wall) { return wall + 3.0; }), 0.349);
  ASSERT_GT(crossings.size(), 40u);
  for (const rc::HoleCrossing& c : crossings) EXPECT_FALSE(c.silent);
}

TEST(HoleCrossings, NoHoleWhereTheWallOrAnObjectAnswers) {
  EXPECT_TRUE(
      rc::holeCrossings(*wallWithGap(0.4, [](double wall) { return wall; }), 0.349).empty());
  // A recess 10 cm deep is still the wall; an object 1 m in front hides the wall's line.
  EXPECT_TRUE(
      rc::holeCrossings(*wallWithGap(0.4, [](double wall) { return wall + 0.1; }), 0.349).empty());
  EXPECT_TRUE(
      rc::holeCrossings(*wallWithGap(0.4, [](double wall) { return wall - 1.0; }), 0.349).empty());
}

TEST(HoleCrossings, GapsTooShortOrTooWideAreNoHoles) {
  const auto none = [](double) { return kNoReturn; };
  EXPECT_TRUE(rc::holeCrossings(*wallWithGap(0.1, none), 0.349).empty());  // 0.2 m
  EXPECT_FALSE(rc::holeCrossings(*wallWithGap(0.2, none), 0.349).empty());
  EXPECT_TRUE(rc::holeCrossings(*wallWithGap(1.6, none), 0.349).empty());  // 3.2 m
}

TEST(HoleCrossings, NoHoleSeenAtGrazingIncidence) {
  // A wall along y = 1 seen from the origin: beams near +x meet it at grazing incidence. The
  // gap lies where the beams are 10 degrees off the wall's plane.
  const auto scan = scanOf(
      [](double a) {
        if (a < 0.05) return kNoReturn;
        const double along = 1.0 / std::tan(a);
        return along > 5.5 && along < 6.5 ? kNoReturn : static_cast<float>(1.0 / std::sin(a));
      },
      valid);
  EXPECT_TRUE(rc::holeCrossings(*scan, 0.349).empty());
  EXPECT_FALSE(rc::holeCrossings(*scan, 0.1).empty());
}

TEST(HoleCrossings, FlanksThePreFilterDoesNotTakeForWallsMakeNoHole) {
  const auto none = [](double) { return kNoReturn; };
  EXPECT_TRUE(
      rc::holeCrossings(
          *wallWithGap(0.4, none, [](double) -> uint8_t { return rc::kMirrorAffected; }), 0.349)
          .empty());
  EXPECT_TRUE(rc::holeCrossings(
                  *wallWithGap(0.4, none, [](double) -> uint8_t { return rc::kNoise; }), 0.349)
                  .empty());
}
