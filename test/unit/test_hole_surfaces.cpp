// Hole surfaces over a history: the sensor passing through one, trimming one to where beams
// pass it open, the silent share and facing of its crossings, and the silent-mirror verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "reflection_classifier/hole_surfaces.h"
#include "reflection_classifier/labels.h"
#include "surface_along.h"

namespace rc = reflection_classifier;

namespace {

constexpr double kStep = 0.25 * M_PI / 180.0;

using rc::testing::along;

// What a beam at angle `a` from (x, y) returns, given where it meets the line x = 4.
using BeamRange = std::function<float(double x, double a, double wall_y)>;

// 20 scans from (0, -0.5) to (0.95, 0.45), facing +x over +-0.6 rad, every return VALID.
std::vector<std::shared_ptr<const rc::StoredScan>> driveBy(const BeamRange& range) {
  std::vector<std::shared_ptr<const rc::StoredScan>> scans;
  for (int i = 0; i < 20; ++i) {
    const double x = 0.05 * i, y = -0.5 + 0.05 * i;
    rc::EchoScan scan;
    scan.angle_min = -0.6;
    scan.angle_increment = kStep;
    scan.offsets.push_back(0);
    for (double a = -0.6; a <= 0.6 + 1e-9; a += kStep) {
      scan.ranges.push_back(range(x, a, y + (4.0 - x) * std::tan(a)));
      scan.intensities.push_back(1000.0f);
      scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
    }
    scans.push_back(rc::StoredScan::fromScan(scan, std::vector<uint8_t>(scan.returns(), rc::kValid),
                                             rc::Pose2D{x, y, 0.0}, 0));
  }
  return scans;
}

// The range from x along a beam at angle `a` to the wall along x = wall_x.
float rangeTo(double wall_x, double x, double a) {
  return static_cast<float>((wall_x - x) / std::cos(a));
}

constexpr float kNothing = std::numeric_limits<float>::infinity();

// The drive past the wall along x = 4: no return where |wall y| < half_gap (a mirror whose
// image lies out of reach), the wall everywhere else.
std::vector<std::shared_ptr<const rc::StoredScan>> drive(double half_gap) {
  return driveBy([&](double x, double a, double wall_y) {
    return std::abs(wall_y) < half_gap ? kNothing : rangeTo(4.0, x, a);
  });
}

// The same drive past a gap that brings back a room behind (a wall along x = 6), framed by the
// wall along x = 4 out to |wall y| = half_wall, and open to the room beyond that (`silent_beyond`:
// no return there, a far wall dropping its returns).
std::vector<std::shared_ptr<const rc::StoredScan>> roomDrive(double half_gap, double half_wall,
                                                             bool silent_beyond = false) {
  return driveBy([&](double x, double a, double wall_y) {
    wall_y = std::abs(wall_y);
    if (wall_y >= half_wall) return silent_beyond ? kNothing : rangeTo(6.0, x, a);
    return rangeTo(wall_y >= half_gap ? 4.0 : 6.0, x, a);
  });
}

}  // namespace

// A hole that brings a room back is a hole in a wall only where the wall goes on past its ends;
// two posts that frame a gap from these poses have open space past theirs.
TEST(HoleSurfaces, AHoleThatBringsTheRoomBackNeedsTheWallPastItsEnds) {
  const rc::GlobalSurface hole = along({4, -0.4}, {4, 0.4});
  EXPECT_TRUE(rc::walledAtBothEnds(hole, roomDrive(0.4, 10.0), 0.05));
  EXPECT_FALSE(rc::walledAtBothEnds(hole, roomDrive(0.4, 0.6), 0.05));
  // Open past one end is enough to fail.
  EXPECT_FALSE(rc::walledAtBothEnds(along({4, -0.4}, {4, 0.9}), roomDrive(0.4, 1.0), 0.05));
  // Beams that bring nothing back past an end say nothing: a wall that stops those that do come
  // back is a wall, however many drop out (counted as open, the same posts would be no wall).
  EXPECT_TRUE(rc::walledAtBothEnds(hole, roomDrive(0.4, 0.6, true), 0.05));
}

TEST(HoleSurfaces, TheSensorCannotPassThroughASurface) {
  const auto scans = drive(0.4);  // the sensor moves from (0, -0.5) to (0.95, 0.45)
  EXPECT_TRUE(rc::sensorPassedThrough(along({0.5, -1}, {0.5, 1}), scans));
  EXPECT_FALSE(rc::sensorPassedThrough(along({0.5, 0.2}, {0.5, 1}), scans));
  EXPECT_FALSE(rc::sensorPassedThrough(along({4, -1}, {4, 1}), scans));
}

TEST(HoleSurfaces, TrimmedToWhereBeamsPassOpen) {
  const auto scans = drive(0.4);
  rc::GlobalSurface hole = along({4, -0.9}, {4, 0.9});
  ASSERT_TRUE(rc::trimToOpen(hole, scans, 0.05));
  EXPECT_NEAR(hole.start.y(), -0.4, 0.06);
  EXPECT_NEAR(hole.end.y(), 0.4, 0.06);
  // A stretch of the wall that answers every beam is no hole.
  rc::GlobalSurface wall = along({4, 0.5}, {4, 1.2});
  EXPECT_FALSE(rc::trimToOpen(wall, scans, 0.05));
}

TEST(HoleSurfaces, PooledCrossingsDescribeTheHole) {
  const auto scans = drive(0.4);
  const std::vector<rc::PooledCrossing> pooled = rc::poolHoleCrossings(scans, {}, {}, 0.349, 0.05);
  ASSERT_GT(pooled.size(), 500u);
  for (const rc::PooledCrossing& c : pooled) {
    EXPECT_NEAR(c.crossing.point.x(), 4.0, 0.01);
    EXPECT_TRUE(c.crossing.silent);
    EXPECT_TRUE(rc::nearNormal(c.crossing));
  }
  const rc::HoleSurface hole = rc::describeHole(along({4, -0.4}, {4, 0.4}), pooled, 0.05);
  EXPECT_DOUBLE_EQ(hole.silent_share, 1.0);
  EXPECT_GT(hole.silent_facing, 0.95);
  EXPECT_EQ(hole.silent_sample.size(), rc::HoleSurface::kSilentSample);
  // Crossings on a found surface are pooled but marked, and tell nothing of the hole; those
  // behind one are not pooled.
  const rc::GlobalSurface found = along({4, -0.5}, {4, 0.5});
  const auto on_found = rc::poolHoleCrossings(scans, {found}, {}, 0.349, 0.05);
  ASSERT_EQ(on_found.size(), pooled.size());
  for (const rc::PooledCrossing& c : on_found) EXPECT_TRUE(c.on_found);
  EXPECT_DOUBLE_EQ(rc::describeHole(along({4, -0.4}, {4, 0.4}), on_found, 0.05).silent_share, 0.0);
  EXPECT_TRUE(rc::poolHoleCrossings(scans, {along({2, -3}, {2, 3})}, {}, 0.349, 0.05).empty());
  // A known glass pane there excludes them too; a known mirror may grow by its hole.
  rc::GlobalSurface pane = along({4, -0.5}, {4, 0.5}), mirror = pane;
  pane.material = rc::Material::kGlass;
  mirror.material = rc::Material::kMirror;
  EXPECT_TRUE(rc::poolHoleCrossings(scans, {}, {pane}, 0.349, 0.05).empty());
  EXPECT_EQ(rc::poolHoleCrossings(scans, {}, {mirror}, 0.349, 0.05).size(), pooled.size());
}

TEST(HoleSurfaces, SilentMirrorNeedsSilenceNearTheNormalThroughOpenSpace) {
  const auto scans = drive(0.4);
  const auto pooled = rc::poolHoleCrossings(scans, {}, {}, 0.349, 0.05);
  const rc::HoleSurface hole = rc::describeHole(along({4, -0.4}, {4, 0.4}), pooled, 0.05);
  const rc::PointDensity open_space({}, 0.05);
  EXPECT_TRUE(rc::silentMirror(hole, open_space));

  // A wall the history saw again and again across the beams' way: they ran beyond a corner.
  std::vector<Eigen::Vector2d> wall;
  for (int i = 0; i < 20; ++i)
    for (double y = -2.0; y <= 2.0; y += 0.02) wall.push_back({2.5, y});
  EXPECT_FALSE(rc::silentMirror(hole, rc::PointDensity(wall, 0.05)));

  rc::HoleSurface grazing = hole;
  grazing.silent_facing = 0.5;
  EXPECT_FALSE(rc::silentMirror(grazing, open_space));
  rc::HoleSurface answered = hole;
  answered.silent_share = 0.6;
  EXPECT_FALSE(rc::silentMirror(answered, open_space));
}

TEST(HoleSurfaces, AHoleGrowsOverItsCrossingsThatBringTheRoomBack) {
  // Crossings on x = 4: for |y| <= 0.2 every other one silent (the room in the mirror within
  // reach but for its far end), for y up to 0.8 the room coming back, then one 0.7 m further on;
  // below, a crossing at grazing incidence and one on a found surface.
  const auto pooled = [](bool piece_silent) {
    std::vector<rc::PooledCrossing> crossings;
    const auto add = [&](double y, bool silent, double facing, bool on_found) {
      rc::PooledCrossing c;
      c.crossing.point = {4.0, y};
      c.crossing.silent = silent;
      c.crossing.facing = facing;
      c.on_found = on_found;
      crossings.push_back(c);
    };
    int i = 0;
    for (double y = -0.2; y <= 0.2 + 1e-9; y += 0.02)
      add(y, piece_silent || i++ % 2 == 0, 0.95, false);
    for (double y = 0.22; y <= 0.8 + 1e-9; y += 0.02) add(y, false, 0.9, false);
    add(1.5, false, 0.9, false);
    add(-0.3, false, 0.3, false);
    add(-0.25, false, 0.9, true);
    return crossings;
  };
  rc::GlobalSurface hole = along({4, -0.2}, {4, 0.2});
  rc::growOverCrossings(hole, pooled(false), 0.05, 0.3);
  EXPECT_NEAR(hole.start.y(), -0.2, 1e-9);
  EXPECT_NEAR(hole.end.y(), 0.8, 1e-9);
  EXPECT_NEAR(hole.end.x(), 4.0, 1e-9);
  // A silent hole is whole: what comes back beside it is its edges'.
  rc::GlobalSurface silent = along({4, -0.2}, {4, 0.2});
  rc::growOverCrossings(silent, pooled(true), 0.05, 0.3);
  EXPECT_NEAR(silent.start.y(), -0.2, 1e-9);
  EXPECT_NEAR(silent.end.y(), 0.2, 1e-9);
}

TEST(HoleSurfaces, AHoleLiesOnTheWallOfItsFlanks) {
  // Crossings fitted 2 degrees off the wall x = 4; their flanks lie on it, either side.
  std::vector<rc::PooledCrossing> pooled;
  for (int i = 0; i < 20; ++i) {
    rc::PooledCrossing c;
    const double y = -0.4 + 0.04 * i;
    c.crossing.point = {4.0 + 0.035 * y, y};
    c.crossing.silent = true;
    c.crossing.facing = 0.95;
    c.crossing.left_flank = {4.0, -0.5 - 0.01 * i};
    c.crossing.right_flank = {4.0, 0.5 + 0.01 * i};
    pooled.push_back(c);
  }
  rc::GlobalSurface hole = along({4.0 - 0.014, -0.4}, {4.0 + 0.014, 0.4});
  rc::alignToFlanks(hole, pooled, 0.05);
  EXPECT_NEAR(hole.start.x(), 4.0, 1e-9);
  EXPECT_NEAR(hole.end.x(), 4.0, 1e-9);
  EXPECT_NEAR(hole.start.y(), -0.4, 1e-3);
  EXPECT_NEAR(hole.end.y(), 0.4, 1e-3);
  // Too few flanks to tell the wall: the hole stays as it was.
  pooled.resize(4);
  rc::GlobalSurface few = along({4.0 - 0.014, -0.4}, {4.0 + 0.014, 0.4});
  rc::alignToFlanks(few, pooled, 0.05);
  EXPECT_NEAR(few.start.x(), 4.0 - 0.014, 1e-12);
}

TEST(HoleSurfaces, AMirrorAnswersTheBeamsThatMeetItHeadOn) {
  // The drive passes 3 to 4 m in front of the line x = 4, facing it: a few beams of each scan
  // meet it within the beam spacing of its normal.
  const rc::GlobalSurface line = along({4.0, -1.0}, {4.0, 1.0});
  const double band = 0.05;
  // A mirror: silent but for the beams its lobe sends straight back.
  EXPECT_FALSE(rc::passedHeadOn(line, driveBy([](double x, double a, double) {
                                  return std::abs(a) < kStep ? rangeTo(4.0, x, a) : kNothing;
                                }),
                                band));
  // An error code head-on may be a receiver the mirror saturated: no evidence either way.
  EXPECT_FALSE(rc::passedHeadOn(line, driveBy([](double, double a, double) {
                                  return std::abs(a) < kStep ? std::nanf("") : kNothing;
                                }),
                                band));
  // Silent head-on as well: a corridor going on, its walls silent at grazing incidence.
  EXPECT_TRUE(rc::passedHeadOn(line, drive(2.0), band));
  // A doorway with a room behind.
  EXPECT_TRUE(rc::passedHeadOn(
      line, driveBy([](double x, double a, double) { return rangeTo(6.0, x, a); }), band));
  // Something in front hides the line: no evidence either way.
  EXPECT_FALSE(rc::passedHeadOn(
      line, driveBy([](double x, double a, double) { return rangeTo(2.0, x, a); }), band));
  // Farther than kHeadOnRange even a mirror may not answer.
  EXPECT_FALSE(rc::passedHeadOn(along({9.0, -1.0}, {9.0, 1.0}), drive(2.0), band));
  // Scans whose angles give no beam numbers (a corrupt bag) say nothing; the sanitizer build
  // checks that no cast overflows on the way.
  for (const float angle_min : {1e20f, std::numeric_limits<float>::infinity()}) {
    std::vector<std::shared_ptr<const rc::StoredScan>> corrupt;
    for (const auto& scan : drive(2.0)) {
      auto copy = std::make_shared<rc::StoredScan>(*scan);
      copy->angle_min = angle_min;
      corrupt.push_back(std::move(copy));
    }
    EXPECT_FALSE(rc::passedHeadOn(line, corrupt, band)) << angle_min;
  }
}
