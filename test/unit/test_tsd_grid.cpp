// The TSD grid and mapper: zero crossings on the walls, ray casting, registration of an
// offset, map files, the grid file, and SLAM on the emulator against its truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/scip/scanner_model.h"
#include "reflection_classifier/tsd_mapper.h"

namespace rc = reflection_classifier;
namespace scip = reflection_classifier::scip;

namespace {

const char* kRoom =
    "segments:\n"
    "  - {from: [0, 0], to: [6, 0], material: wall}\n"
    "  - {from: [6, 0], to: [6, 4], material: wall}\n"
    "  - {from: [6, 4], to: [0, 4], material: wall}\n"
    "  - {from: [0, 4], to: [0, 0], material: wall}\n"
    "  - {from: [2.5, 1.5], to: [3.0, 1.5], material: paper}\n"
    "  - {from: [3.0, 1.5], to: [3.0, 2.0], material: paper}\n"
    "  - {from: [3.0, 2.0], to: [2.5, 2.0], material: paper}\n"
    "  - {from: [2.5, 2.0], to: [2.5, 1.5], material: paper}\n"
    "trajectory: {waypoints: [[1, 1]]}\n";

// First echoes of an emulated scan from `pose`, as the mapper takes them.
rc::RangeScan firstEchoes(const scip::ScannerModel& model, const rc::Pose2D& pose, uint64_t seed) {
  scip::SimulatedScan s;
  model.scanFrom(pose, seed, s);
  rc::RangeScan out;
  for (size_t i = 0; i < s.record.steps(); ++i) {
    out.angles.push_back(static_cast<float>(model.spec().stepAngle(static_cast<int>(i))));
    out.ranges.push_back(scip::rangeOf(s.record.distance_mm[s.record.offsets[i]], model.spec()));
  }
  return out;
}

rc::TsdGrid roomGrid(const scip::ScannerModel& model) {
  rc::TsdGrid grid;
  int seed = 0;
  for (const rc::Pose2D pose :
       {rc::Pose2D{1, 1, 0}, rc::Pose2D{5, 1, 1.6}, rc::Pose2D{5, 3, 3.1}, rc::Pose2D{1, 3, -1.6},
        rc::Pose2D{3, 0.7, 0.5}, rc::Pose2D{3, 3.3, -2.5}})
    grid.integrate(firstEchoes(model, pose, seed++), pose);
  return grid;
}

}  // namespace

TEST(TsdGrid, ZeroCrossingsOnTheWallsWithinOneCell) {
  const scip::ScannerModel model(scip::parseWorld(kRoom, "room.yaml"), 1);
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

TEST(TsdGrid, RayCastReturnsTheWalls) {
  const scip::ScannerModel model(scip::parseWorld(kRoom, "room.yaml"), 1);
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

TEST(TsdGrid, RegistrationRecoversTenCentimetresAndFiveDegrees) {
  const scip::ScannerModel model(scip::parseWorld(kRoom, "room.yaml"), 1);
  const rc::TsdGrid grid = roomGrid(model);
  const rc::Pose2D truth{2.0, 2.6, 0.4};
  const rc::RangeScan scan = firstEchoes(model, truth, 7);
  const rc::Pose2D start{truth.x + 0.1, truth.y - 0.05, truth.yaw + 5.0 * M_PI / 180.0};
  const rc::RegistrationResult r = rc::registerScan(grid, scan, start);
  std::printf("registration: error %.4f m, %.3f deg, rms %.4f, inliers %.2f, %d iterations\n",
              std::hypot(r.pose.x - truth.x, r.pose.y - truth.y),
              (r.pose.yaw - truth.yaw) * 180 / M_PI, r.rms, r.inlier_share, r.iterations);
  EXPECT_TRUE(r.accepted);
  EXPECT_LT(std::hypot(r.pose.x - truth.x, r.pose.y - truth.y), 0.01);
  EXPECT_LT(std::abs(r.pose.yaw - truth.yaw), 0.5 * M_PI / 180.0);
}

TEST(TsdGrid, MapFilesAndGridFileRoundTrip) {
  const scip::ScannerModel model(scip::parseWorld(kRoom, "room.yaml"), 1);
  rc::TsdGrid grid = roomGrid(model);
  const rc::OccupancyMap map = rc::toOccupancy(grid);
  ASSERT_GT(map.width, 200);
  size_t occupied = 0;
  for (int8_t v : map.cells) occupied += v == 100;
  EXPECT_GT(occupied, 500u);
  const std::string prefix = ::testing::TempDir() + "/room_map";
  std::string error;
  ASSERT_TRUE(rc::saveMapFiles(map, prefix, error)) << error;
  rc::OccupancyMap back;
  ASSERT_TRUE(rc::loadMapFiles(prefix + ".yaml", back, error)) << error;
  EXPECT_EQ(back.width, map.width);
  EXPECT_EQ(back.height, map.height);
  EXPECT_NEAR(back.origin_x, map.origin_x, 1e-6);
  EXPECT_EQ(back.cells, map.cells);

  ASSERT_TRUE(grid.save(prefix + ".tsd"));
  rc::TsdGrid loaded;
  ASSERT_TRUE(loaded.load(prefix + ".tsd", error)) << error;
  EXPECT_EQ(rc::toOccupancy(loaded).cells, map.cells);
  EXPECT_FALSE(loaded.load(prefix + ".yaml", error));
  EXPECT_NE(error.find("not a TSD grid file"), std::string::npos);
}

struct MappedRun {
  int scans = 0, registered = 0;
  double rms = 0.0, largest_error = 0.0, largest_step = 0.0;
  size_t partitions = 0;
};

// The mapper on the pre-filter's mapping scans of a world, without odometry, against the truth.
MappedRun mapWithoutOdometry(const std::string& world, uint64_t scans) {
  const scip::ScannerModel model(scip::loadWorld(std::string(WORLDS_DIR) + "/" + world), 1);
  rc::TsdMapperCore mapper;
  rc::PreFilter prefilter;
  rc::PreFilterResult labels;
  scip::DataRequest full;
  full.name = "HE";
  MappedRun run;
  double sq = 0.0;
  rc::Pose2D previous;
  for (uint64_t index = 0; index < scans; ++index) {
    scip::SimulatedScan s;
    model.scan(index, s);
    rc::EchoScan scan;
    scip::toEchoScan(s.record, model.spec(), full, scan);
    prefilter.process(scan, labels);
    rc::RangeScan ranges;  // as prefilter/scan: the nearest kept return of every beam
    rc::mappingRanges(scan, labels.labels, ranges.ranges);
    for (size_t i = 0; i < scan.beams(); ++i)
      ranges.angles.push_back(static_cast<float>(scan.angle(i)));
    // The map frame starts at the first truth pose, for comparison.
    if (index == 0) mapper.reset(s.sensor_pose);
    const rc::MapperUpdate update = mapper.addScan(ranges);
    run.registered += update.registered;
    const double error =
        std::hypot(update.pose.x - s.sensor_pose.x, update.pose.y - s.sensor_pose.y);
    sq += error * error;
    run.largest_error = std::max(run.largest_error, error);
    if (index > 0)
      run.largest_step = std::max(
          run.largest_step, std::hypot(update.pose.x - previous.x, update.pose.y - previous.y));
    previous = update.pose;
    ++run.scans;
  }
  run.rms = std::sqrt(sq / run.scans);
  run.partitions = mapper.grid().partitions();
  std::printf(
      "mapper on %s: %d scans, %d registered, trajectory RMS error %.4f m (largest %.4f m), "
      "largest step %.4f m, %zu partitions\n",
      world.c_str(), run.scans, run.registered, run.rms, run.largest_error, run.largest_step,
      run.partitions);
  return run;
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
