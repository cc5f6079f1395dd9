// The TSD grid and mapper: zero crossings on the walls, ray casting, the grid file, and SLAM on
// the emulator against its truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/evaluation/emulated_drive.h"
#include "reflection_classifier/evaluation/trajectory_error.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/tsd_mapper.h"
#include "room_world.h"

namespace rc = reflection_classifier;
namespace emulator = reflection_classifier::emulator;

namespace {

using rc::testing::firstEchoes;
using rc::testing::kRoom;
using rc::testing::roomGrid;

}  // namespace

TEST(TsdGrid, ZeroCrossingsOnTheWallsWithinOneCell) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  const rc::TsdGrid grid = roomGrid(model);
  const double cell = grid.options().cell_size;
  int checked = 0;
  // Where the field crosses zero along the wall normal, against where the wall is, up to 0.1 m
  // from each corner. (With distances taken along the beams instead of to the surface the
  // field bent near corners: 2.7 cm off at 0.2 m from one.)
  const auto crossing = [&](const Eigen::Vector2d& wall, const Eigen::Vector2d& inward) {
    double previous = 0.0;
    for (double t = 3.0 * cell; t >= -3.0 * cell; t -= 0.1 * cell) {
      double d;
      if (!grid.distanceAt(wall + t * inward, d)) return std::numeric_limits<double>::infinity();
      if (t < 3.0 * cell && previous > 0.0 && d <= 0.0) return t + 0.1 * cell * d / (d - previous);
      previous = d;
    }
    return std::numeric_limits<double>::infinity();
  };
  for (double x = 0.1; x < 5.95; x += 0.1) {
    const double bottom = crossing({x, 0.0}, {0.0, 1.0}), top = crossing({x, 4.0}, {0.0, -1.0});
    EXPECT_LT(std::abs(bottom), cell) << "bottom wall at x = " << x;
    EXPECT_LT(std::abs(top), cell) << "top wall at x = " << x;
    checked += 2;
  }
  for (double y = 0.1; y < 3.95; y += 0.1) {
    EXPECT_LT(std::abs(crossing({0.0, y}, {1.0, 0.0})), cell) << "left wall at y = " << y;
    EXPECT_LT(std::abs(crossing({6.0, y}, {-1.0, 0.0})), cell) << "right wall at y = " << y;
    checked += 2;
  }
  EXPECT_GT(checked, 150);
  double inside;
  ASSERT_TRUE(grid.distanceAt({1.5, 2.5}, inside));
  EXPECT_GT(inside, 0.0);  // free space in front of the walls
  EXPECT_GT(grid.partitions(), 1u);
}

TEST(TsdGrid, DistancesAtManyPointsAreDistanceAtEach) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  const rc::TsdGrid grid = roomGrid(model);
  // A sweep over the room and past it (unobserved cells), across partition edges (every
  // 1.6 m at 2.5 cm cells), with points outside the extent and NaN among them.
  std::vector<Eigen::Vector2d> points;
  for (double y = -1.0; y < 5.0; y += 0.0137)
    for (double x = -1.0; x < 7.0; x += 0.219) points.emplace_back(x, y);
  points.emplace_back(1e19, 0.0);
  points.emplace_back(std::numeric_limits<double>::quiet_NaN(), 1.0);
  std::vector<double> distances;
  std::vector<Eigen::Vector2d> gradients;
  std::vector<uint8_t> valid;
  grid.distancesAt(points, distances, gradients, valid);
  ASSERT_EQ(valid.size(), points.size());
  size_t in_field = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    double d = 0.0;
    Eigen::Vector2d g;
    const bool one = grid.distanceAt(points[i], d, &g);
    ASSERT_EQ(bool(valid[i]), one) << "point " << points[i].transpose();
    if (!one) continue;
    ++in_field;
    EXPECT_EQ(distances[i], d);
    EXPECT_EQ(gradients[i], g);
  }
  EXPECT_GT(in_field, points.size() / 4);
  EXPECT_LT(in_field, points.size());
}

TEST(TsdGrid, RayCastReturnsTheWalls) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  const rc::TsdGrid grid = roomGrid(model);
  const rc::Pose2D pose{1.5, 2.5, 0.3};
  const rc::RangeScan measured = firstEchoes(model, pose, 99);
  std::vector<Eigen::Vector2d> normals;
  const rc::RangeScan cast = grid.rayCast(pose, measured.angles, &normals);
  int compared = 0, close = 0;
  for (size_t i = 0; i < cast.ranges.size(); i += 5) {
    if (!std::isfinite(measured.ranges[i]) || !std::isfinite(cast.ranges[i])) continue;
    ++compared;
    close += std::abs(cast.ranges[i] - measured.ranges[i]) < 2 * grid.options().cell_size;
  }
  EXPECT_GT(compared, 150);
  EXPECT_GE(static_cast<double>(close) / compared, 0.95);
  // First and last beams too.
  EXPECT_NEAR(cast.ranges.front(), measured.ranges.front(), 0.05);
  EXPECT_NEAR(cast.ranges.back(), measured.ranges.back(), 0.05);
}

struct MappedRun {
  int scans = 0, registered = 0;
  double rms = 0.0, largest_error = 0.0, largest_step = 0.0;
  size_t partitions = 0;
};

// The mapper on the pre-filter's mapping scans of a world, without odometry, against the truth.
MappedRun mapWithoutOdometry(const std::string& world, uint64_t scans) {
  const emulator::ScannerModel model(emulator::loadWorld(std::string(WORLDS_DIR) + "/" + world), 1);
  rc::TsdMapperCore mapper;
  rc::PreFilter prefilter;
  rc::PreFilterResult labels;
  MappedRun run;
  rc::evaluation::TrajectoryError trajectory;
  rc::Pose2D previous;
  rc::evaluation::emulateDrive(model, scans, 1, [&](rc::evaluation::EmulatedScan& s) {
    const rc::EchoScan& scan = s.scan;
    prefilter.process(scan, labels);
    rc::RangeScan ranges;  // as prefilter/scan: the nearest kept return of every beam
    rc::mappingRanges(scan, labels.labels, ranges.ranges);
    for (size_t i = 0; i < scan.beams(); ++i)
      ranges.angles.push_back(static_cast<float>(scan.angle(i)));
    // The map frame starts at the first truth pose, for comparison.
    if (s.index == 0) mapper.reset(s.sensor_pose);
    const rc::MapperUpdate update = mapper.addScan(ranges);
    run.registered += update.registered;
    trajectory.add(update.pose, s.sensor_pose);
    if (s.index > 0)
      run.largest_step = std::max(
          run.largest_step, std::hypot(update.pose.x - previous.x, update.pose.y - previous.y));
    previous = update.pose;
  });
  run.scans = static_cast<int>(trajectory.poses());
  run.rms = trajectory.rms();
  run.largest_error = trajectory.largest();
  run.partitions = mapper.grid().partitions();
  std::printf(
      "mapper on %s: %d scans, %d registered, trajectory RMS error %.4f m (largest %.4f m), "
      "largest step %.4f m, %zu partitions\n",
      world.c_str(), run.scans, run.registered, run.rms, run.largest_error, run.largest_step,
      run.partitions);
  return run;
}

// Beams without a return (a dark wall, a mirror sending the beam away) clear free space only up
// to the first surface the grid knows along them: none leaks past the room's walls, also where
// a beam's share of the cells begins beyond a wall near the sensor.
TEST(TsdGrid, BeamsWithoutAReturnStopAtKnownWalls) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  // The room from its returns only (the emulator's walls give none at grazing incidence, and
  // those beams, integrated before the walls were known, clear beyond them).
  rc::TsdGrid grid;
  int seed = 0;
  for (const rc::Pose2D pose : {rc::Pose2D{1, 1, 0}, rc::Pose2D{5, 1, 1.6}, rc::Pose2D{5, 3, 3.1},
                                rc::Pose2D{1, 3, -1.6}, rc::Pose2D{3, 0.7, 0.5}}) {
    rc::RangeScan scan = firstEchoes(model, pose, seed++);
    for (float& r : scan.ranges)
      if (!std::isfinite(r)) r = std::numeric_limits<float>::quiet_NaN();
    grid.integrate(scan, pose);
  }
  rc::RangeScan blind = firstEchoes(model, {3.0, 2.0, 0.4}, 7);
  std::fill(blind.ranges.begin(), blind.ranges.end(), std::numeric_limits<float>::infinity());
  ASSERT_TRUE(grid.integrate(blind, {3.0, 2.0, 0.4}));
  const double cell = grid.options().cell_size;
  int free_inside = 0, free_outside = 0;
  for (double x = -8.0; x <= 14.0; x += cell) {
    for (double y = -8.0; y <= 12.0; y += cell) {
      const rc::TsdCell* c = grid.cell(static_cast<int64_t>(std::floor(x / cell)),
                                       static_cast<int64_t>(std::floor(y / cell)));
      if (!c || c->weight <= 0.0f || c->distance < 1.0f) continue;
      const bool outside = x < -0.2 || x > 6.2 || y < -0.2 || y > 4.2;
      (outside ? free_outside : free_inside)++;
    }
  }
  EXPECT_GT(free_inside, 20000);  // most of the 6 x 4 m room, 1600 cells a square metre
  EXPECT_EQ(free_outside, 0);
}

TEST(TsdMapper, TrajectoryWithoutOdometryOnTheEmulator) {
  const MappedRun run = mapWithoutOdometry("experiment1.yaml", 1200);
  EXPECT_LE(run.rms, 0.01);
  EXPECT_LT(run.largest_step, 0.1);
}

// A 46 m loop through a hall with a mirror wall, metal panels and glass cases. (3.1 cm RMS
// while beams without a return cleared the space behind far walls; 9.5 mm since.)
TEST(TsdMapper, TrajectoryWithoutOdometryAroundTheMuseum) {
  const MappedRun run = mapWithoutOdometry("museum.yaml", 3700);
  EXPECT_LE(run.rms, 0.02);
  EXPECT_LE(run.largest_error, 0.04);
  EXPECT_LT(run.largest_step, 0.1);
}

TEST(TsdGrid, PosesBeyondTheExtentAreRejectedNotAllocated) {
  const emulator::ScannerModel model(emulator::parseWorld(kRoom, "room.yaml"), 1);
  const rc::RangeScan scan = firstEchoes(model, {1, 1, 0}, 1);
  rc::TsdGrid grid;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(grid.integrate(scan, {1e19, 0, 0}));
  EXPECT_FALSE(grid.integrate(scan, {0, -1e16, 0}));
  EXPECT_FALSE(grid.integrate(scan, {nan, 0, 0}));
  EXPECT_FALSE(grid.integrate(scan, {0, 0, nan}));
  EXPECT_EQ(grid.partitions(), 0u);
  EXPECT_EQ(grid.rejectedScans(), 4u);
  EXPECT_TRUE(grid.integrate(scan, {1, 1, 0}));
  double distance;
  EXPECT_FALSE(grid.distanceAt({1e19, 1e19}, distance));
  EXPECT_FALSE(grid.distanceAt({nan, 0}, distance));
  // A mapper started far out registers nothing and integrates nothing.
  rc::TsdMapperCore mapper;
  mapper.reset({1e19, 0, 0});
  EXPECT_FALSE(mapper.addScan(scan).integrated);
  EXPECT_FALSE(mapper.addScan(scan).registered);
  EXPECT_EQ(mapper.grid().partitions(), 0u);
}

// A beam without a return clears at most half a metre past the nearer of its neighbours'
// returns, free_range where no neighbour has one; NaN stays NaN and returns keep their range.
TEST(TsdGrid, NoReturnReachEndsHalfAMetrePastTheNearerNeighbour) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  rc::RangeScan scan;
  scan.ranges = {inf, 2.0f, inf, inf, 5.0f, nan, inf, 40.0f, inf};
  for (size_t i = 0; i < scan.ranges.size(); ++i) scan.angles.push_back(0.01f * i);
  const std::vector<float> reach = rc::noReturnReach(scan, 30.0, 10.0);
  ASSERT_EQ(reach.size(), scan.ranges.size());
  EXPECT_FLOAT_EQ(reach[0], 2.5f);  // only a neighbour on the right
  EXPECT_FLOAT_EQ(reach[1], 2.0f);
  EXPECT_FLOAT_EQ(reach[2], 2.5f);  // 2 m on the left, 5 m on the right
  EXPECT_FLOAT_EQ(reach[3], 2.5f);
  EXPECT_TRUE(std::isnan(reach[5]));
  EXPECT_FLOAT_EQ(reach[6], 5.5f);  // 40 m is beyond max_range: no neighbour there
  EXPECT_FLOAT_EQ(reach[8], 5.5f);
  rc::RangeScan empty;
  empty.ranges.assign(4, inf);
  empty.angles = {0.0f, 0.1f, 0.2f, 0.3f};
  for (float r : rc::noReturnReach(empty, 30.0, 10.0)) EXPECT_FLOAT_EQ(r, 10.0f);
}

namespace {

// A scan of `beams` beams fanning around `centre` rad, each with the range to the line y = 0
// from a sensor at height `height` (all beams point below the horizon).
rc::RangeScan floorBeams(double centre, double height, int beams) {
  rc::RangeScan scan;
  for (int i = 0; i < beams; ++i) {
    const double a = centre + 0.005 * (i - beams / 2);
    scan.angles.push_back(static_cast<float>(a));
    scan.ranges.push_back(static_cast<float>(height / -std::sin(a)));
  }
  return scan;
}

}  // namespace

// A speck a beam later passes through on its way to the wall behind is carved away, and the
// wall stays where it is.
// A glass pane across y = 1 and an exhibit at y = 1.4 behind it, seen through it by 61 beams
// fanning up from the origin; the pane echoes in every other beam. The exhibit enters the map,
// the pane's cells stay surface (no beam seen through it clears them), and a scan without the
// through-glass ranges leaves the exhibit out.
TEST(TsdGrid, ObjectsSeenThroughGlassEnterTheMapAndThePaneStays) {
  const auto build = [](bool through_glass) {
    rc::TsdGrid grid;
    rc::RangeScan scan;
    for (int i = -30; i <= 30; ++i) {
      const double a = M_PI / 2 + 0.004 * i;
      scan.angles.push_back(static_cast<float>(a));
      const float pane = static_cast<float>(1.0 / std::sin(a));
      const bool echo = i % 2 == 0;
      scan.ranges.push_back(echo ? pane : std::numeric_limits<float>::quiet_NaN());
      scan.through_glass.push_back(through_glass ? static_cast<float>(1.4 / std::sin(a))
                                                 : std::numeric_limits<float>::infinity());
      scan.pane.push_back(echo ? pane : std::numeric_limits<float>::quiet_NaN());
    }
    for (int k = 0; k < 5; ++k) grid.integrate(scan, {0.0, 0.0, 0.0});
    return grid;
  };
  const rc::TsdGrid with = build(true), without = build(false);
  for (double x : {-0.08, 0.0, 0.08}) {
    double pane = 1.0, exhibit = 1.0;
    ASSERT_TRUE(with.distanceAt({x, 1.0}, pane));
    EXPECT_LT(std::abs(pane), 0.015) << "pane at x " << x;
    ASSERT_TRUE(with.distanceAt({x, 1.4}, exhibit));
    EXPECT_LT(std::abs(exhibit), 0.015) << "exhibit at x " << x;
    // A band of free space before the exhibit, none between it and the pane's own band.
    double before = 0.0, between = 0.0;
    ASSERT_TRUE(with.distanceAt({x, 1.34}, before));
    EXPECT_GT(before, 0.04) << "before the exhibit at x " << x;
    EXPECT_FALSE(with.distanceAt({x, 1.2}, between) && between < 0.09)
        << "between pane and exhibit at x " << x << ": " << between;
    double unseen = 0.0;
    EXPECT_FALSE(without.distanceAt({x, 1.4}, unseen) && std::abs(unseen) < 0.05)
        << "exhibit without through-glass ranges at x " << x;
  }
}

TEST(TsdGrid, PassingBeamsCarveSpecks) {
  const rc::Pose2D above{0.0, 1.0, 0.0};
  double after;
  // A speck seen before anything behind it, then beams through it to the wall.
  rc::TsdGrid specked;
  for (int look = 0; look < 3; ++look) specked.integrate(floorBeams(-M_PI / 2, 0.5, 15), above);
  double inside;
  ASSERT_TRUE(specked.distanceAt({0.0, 0.48}, inside));
  EXPECT_LT(inside, 0.0);
  for (int look = 0; look < 5; ++look) specked.integrate(floorBeams(-M_PI / 2, 1.0, 61), above);
  ASSERT_TRUE(specked.distanceAt({0.0, 0.48}, inside));
  EXPECT_GT(inside, 0.0);
  ASSERT_TRUE(specked.distanceAt({0.0, 0.0}, after));
  EXPECT_NEAR(after, 0.0, 0.01);
}

// Partitions are found by a table over their bounding box, grown as the map grows and given up
// for hashing when the box would be too large: a wall seen from poses 3 km apart in both axes
// is found in both places, before and after each growth.
TEST(TsdGrid, WallsFarApartAreFoundAlike) {
  rc::RangeScan circle;
  for (int i = 0; i < 720; ++i) {
    circle.angles.push_back(static_cast<float>(-M_PI + i * M_PI / 360.0));
    circle.ranges.push_back(2.0f);
  }
  rc::TsdGrid grid;
  const auto wallAt = [&](const rc::Pose2D& pose) {
    double d = 1.0;
    // On the circle straight ahead of the pose, and 0.05 m inside it (in front of the wall).
    const bool on = grid.distanceAt({pose.x + 2.0, pose.y}, d);
    double inside = 0.0;
    const bool in = grid.distanceAt({pose.x + 1.95, pose.y}, inside);
    return on && in && std::abs(d) < 0.01 && inside > 0.03;
  };
  const rc::Pose2D here{0.0, 0.0, 0.0}, next{60.0, -40.0, 0.0}, far{3000.0, 3000.0, 0.0};
  ASSERT_TRUE(grid.integrate(circle, here));
  EXPECT_TRUE(wallAt(here));
  ASSERT_TRUE(grid.integrate(circle, next));  // beyond the first table's margin
  EXPECT_TRUE(wallAt(here));
  EXPECT_TRUE(wallAt(next));
  ASSERT_TRUE(grid.integrate(circle, far));  // a box of millions of partitions: hashed
  EXPECT_TRUE(wallAt(here));
  EXPECT_TRUE(wallAt(next));
  EXPECT_TRUE(wallAt(far));
  double d;
  EXPECT_FALSE(grid.distanceAt({1500.0, 1500.0}, d));  // between them nothing is observed
}
