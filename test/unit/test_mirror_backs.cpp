// Mirror backs: where beams cross a solid wall to a return behind it, how the beams cross a
// line from either side, and the verdict that a line is solid from one side alone.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/mirror_backs.h"
#include "surface_along.h"

namespace rc = reflection_classifier;

namespace {

constexpr double kStep = 0.25 * M_PI / 180.0;

using rc::testing::along;

// Range along a world ray from `origin` in direction `d` to what the world returns first.
using World = std::function<double(const Eigen::Vector2d& origin, const Eigen::Vector2d& d)>;

// Range to the line x = `x` within |y| <= half (infinity when missed or behind).
double toLineX(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double x, double half) {
  if (std::abs(d.x()) < 1e-9) return std::numeric_limits<double>::infinity();
  const double t = (x - o.x()) / d.x();
  if (t <= 0.0 || std::abs(o.y() + t * d.y()) > half)
    return std::numeric_limits<double>::infinity();
  return t;
}

std::shared_ptr<const rc::StoredScan> scanOf(const World& world, double x, double y, double yaw) {
  rc::EchoScan scan;
  scan.angle_min = -0.6;
  scan.angle_increment = kStep;
  scan.offsets.push_back(0);
  for (double a = -0.6; a <= 0.6 + 1e-9; a += kStep) {
    const Eigen::Vector2d d(std::cos(yaw + a), std::sin(yaw + a));
    scan.ranges.push_back(static_cast<float>(world({x, y}, d)));
    scan.intensities.push_back(1000.0f);
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  }
  return rc::StoredScan::fromScan(scan, std::vector<uint8_t>(scan.returns(), rc::kValid),
                                  rc::Pose2D{x, y, yaw}, 0);
}

// Rooms bounded by x = 0 and x = 9, with a 1.2 m element on x = 4 (|y| <= 0.6). From the side
// x < 4 a mirror's front passes every beam on (to the wall at x = 9, standing in for the room
// in the mirror); from x > 4, or for a wall from both sides, the element stops them.
World room(bool mirror_front) {
  return [mirror_front](const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
    const double element = toLineX(o, d, 4.0, 0.6);
    const double far = std::min(toLineX(o, d, 0.0, 50.0), toLineX(o, d, 9.0, 50.0));
    const bool passes = mirror_front && o.x() < 4.0;
    return passes ? far : std::min(element, far);
  };
}

// Scans from both sides of the element, facing it: 20 from x = 1, 20 from x = 7.
std::vector<std::shared_ptr<const rc::StoredScan>> drive(const World& world) {
  std::vector<std::shared_ptr<const rc::StoredScan>> scans;
  for (int i = 0; i < 20; ++i) {
    const double y = -1.0 + 0.1 * i;
    scans.push_back(scanOf(world, 1.0, y, 0.0));
    scans.push_back(scanOf(world, 7.0, y, M_PI));
  }
  return scans;
}

}  // namespace

TEST(MirrorBacks, BeamsPassTheBackOfAMirrorFromItsFront) {
  const auto scans = drive(room(true));
  const std::vector<Eigen::Vector2d> passings = rc::wallPassings(scans);
  ASSERT_GT(passings.size(), 200u);
  for (const Eigen::Vector2d& p : passings) {
    EXPECT_NEAR(p.x(), 4.0, 0.1);
    EXPECT_LE(std::abs(p.y()), 0.7);
  }
  const rc::SidedCrossings c = rc::sidedCrossings(along({4, -0.6}, {4, 0.6}), scans, 0.1);
  // along() points the normal to -x: side 0 is the mirror's front.
  EXPECT_GT(c.passed[0], 200);
  EXPECT_EQ(c.stopped[0], 0);
  EXPECT_GT(c.stopped[1], 200);
  EXPECT_EQ(c.passed[1], 0);
  EXPECT_TRUE(rc::solidFromOneSide(c));
}

TEST(MirrorBacks, AWallStopsBeamsFromBothSides) {
  const auto scans = drive(room(false));
  // Only beams that pass just beside its ends come within its cells: no line through them.
  for (const Eigen::Vector2d& p : rc::wallPassings(scans)) EXPECT_NEAR(std::abs(p.y()), 0.6, 0.15);
  const rc::SidedCrossings c = rc::sidedCrossings(along({4, -0.6}, {4, 0.6}), scans, 0.1);
  EXPECT_GT(c.stopped[0], 200);
  EXPECT_GT(c.stopped[1], 200);
  EXPECT_FALSE(rc::solidFromOneSide(c));
}

TEST(MirrorBacks, OnlyALineSolidFromOneSideAloneIsAMirrorsBack) {
  rc::SidedCrossings back;
  back.passed[1] = 1000;
  back.stopped[1] = 60;  // near-normal specular returns of the mirror's front
  back.stopped[0] = 900;
  back.passed[0] = 40;
  EXPECT_TRUE(rc::solidFromOneSide(back));
  rc::SidedCrossings pane = back;  // a pane, or a phantom wall: beams pass from both sides
  pane.passed[0] = 900;
  pane.stopped[0] = 40;
  EXPECT_FALSE(rc::solidFromOneSide(pane));
  rc::SidedCrossings few = back;  // too few beams from the front to tell
  few.passed[1] = 400;
  few.stopped[1] = 5;
  EXPECT_FALSE(rc::solidFromOneSide(few));
  rc::SidedCrossings leaky = back;  // the back lets one beam in five through: no wall
  leaky.passed[0] = 225;
  EXPECT_FALSE(rc::solidFromOneSide(leaky));
}

// Scans posed kilometres apart, or not at all (a NaN pose), make no grid and no passings: the
// search keeps to what fits kMaxCells and drops what is not finite.
TEST(MirrorBacks, PosesFarApartOrNotFiniteGiveNoPassings) {
  auto scans = drive(room(true));
  const size_t near = rc::wallPassings(scans).size();
  EXPECT_GT(near, 200u);
  const World wall_ahead = [](const Eigen::Vector2d&, const Eigen::Vector2d&) { return 2.0; };
  scans.push_back(scanOf(wall_ahead, 1.0e6, 0.0, 0.0));
  EXPECT_TRUE(rc::wallPassings(scans).empty());
  scans.pop_back();
  scans.push_back(scanOf(room(true), std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_EQ(rc::wallPassings(scans).size(), near);
  const rc::SidedCrossings c = rc::sidedCrossings(along({4, -0.6}, {4, 0.6}), scans, 0.1);
  EXPECT_TRUE(rc::solidFromOneSide(c));
}
