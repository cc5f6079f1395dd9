// The post-filter over emulator histories: every surface's material, phantoms
// removed, objects behind glass kept, valid returns untouched, the refined map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "emulated_history.h"
#include "reflection_classifier/emulator/scene_generator.h"
#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/evaluation/surface_scores.h"
#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/postfilter.h"
#include "reflection_classifier/tsd_grid.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

namespace {

// The found surface lying on a world segment with the largest overlap.
const rc::GlobalSurface* surfaceOn(const std::vector<rc::GlobalSurface>& surfaces,
                                   const rc::emulator::Segment& segment) {
  const rc::GlobalSurface* best = nullptr;
  double best_overlap = 0.0;
  for (const rc::GlobalSurface& s : surfaces) {
    const double overlap = rc::evaluation::overlapOnSegment(segment, s.start, s.end);
    if (overlap > best_overlap) best_overlap = overlap, best = &s;
  }
  return best;
}

struct Shares {
  // phantoms_kept: kept as real, VALID or not (behind a surface taken for glass they stay).
  double phantoms_valid, phantoms_kept, behind_glass_kept, valid_removed;
};

Shares evaluate(const EmulatedHistory& h, const rc::ClassificationRun& run) {
  rc::evaluation::LabelScores scores;
  for (size_t i = 0; i < h.scans.size(); ++i)
    EXPECT_TRUE(scores.addStored(h.truth[i], run.labels[i], *h.scans[i]));
  return {1.0 - scores.phantoms_labelled.value(), 1.0 - scores.phantoms_removed.value(),
          scores.behind_glass_kept.value(), 1.0 - scores.valid_kept.value()};
}

// The larger of the two ends' distances from the segment's ends.
// `max_end_error`: m, what the surface ends may be off. Without pose errors the ends come from
// where the echo differences end: the pre-filter's surface labels, pooled as well, had let a
// known surface's line run on along the wall from run to run.
void expectWorldClassified(const EmulatedHistory& h, const char* name,
                           double max_phantoms_valid = 0.005, double max_end_error = 0.06) {
  const rc::ClassificationRun run = rc::classify(h.scans, {}, rc::PostFilterOptions());
  for (const rc::emulator::Segment& segment : h.world.segments) {
    const rc::Material expected = rc::evaluation::truthMaterial(segment);
    if (expected == rc::Material::kUnknown) continue;
    const rc::GlobalSurface* found = surfaceOn(run.surfaces, segment);
    ASSERT_NE(found, nullptr) << name << ": no surface on the " << segment.material_name
                              << " from (" << segment.from.transpose() << ") to ("
                              << segment.to.transpose() << ")";
    EXPECT_EQ(found->material, expected)
        << name << ": " << segment.material_name << " at (" << segment.from.transpose()
        << ") classified " << rc::materialName(found->material) << " (f "
        << found->evidence.intensity_factor << ", fit " << found->evidence.reflection_fit << ")";
    EXPECT_GT(found->confidence, 0.5) << name << " " << segment.material_name;
    EXPECT_LE(rc::evaluation::endError(*found, segment), max_end_error)
        << name << ": " << segment.material_name << " from (" << segment.from.transpose()
        << ") to (" << segment.to.transpose() << ") found from (" << found->start.transpose()
        << ") to (" << found->end.transpose() << ")";
  }
  const Shares shares = evaluate(h, run);
  std::printf(
      "%s: %zu scans, %zu surfaces, run %.3f s; phantoms left VALID %.4f, behind glass kept %.4f, "
      "VALID removed %.4f\n",
      name, h.scans.size(), run.surfaces.size(), run.seconds, shares.phantoms_valid,
      shares.behind_glass_kept, shares.valid_removed);
  EXPECT_LE(shares.phantoms_valid, max_phantoms_valid) << name;
  EXPECT_GE(shares.behind_glass_kept, 0.95) << name;
  EXPECT_LE(shares.valid_removed, 0.01) << name;
}

// The history and its world moved rigidly by `where`, and every scan's pose perturbed in its own
// frame (Gaussian, `xy_sigma` m and `yaw_sigma` rad): what a SLAM front end far from its map's
// origin hands the post-filter.
EmulatedHistory movedWithPoseErrors(const EmulatedHistory& h, const rc::Pose2D& where,
                                    double xy_sigma, double yaw_sigma) {
  EmulatedHistory out = h;
  std::mt19937 random(7);
  std::normal_distribution<double> xy(0.0, xy_sigma), yaw(0.0, yaw_sigma);
  for (auto& scan : out.scans) {
    auto moved = std::make_shared<rc::StoredScan>(*scan);
    moved->sensor_pose =
        where.compose(scan->sensor_pose).compose({xy(random), xy(random), yaw(random)});
    scan = moved;
  }
  for (rc::emulator::Segment& segment : out.world.segments) {
    segment.from = where.apply(segment.from);
    segment.to = where.apply(segment.to);
  }
  return out;
}

}  // namespace

// A short piece on a known surface's line is part of it, however noisy its direction.
TEST(PostFilter, AShortPieceOnTheLineIsPartOfIt) {
  const rc::PostFilterOptions o;
  rc::GlobalSurface wall;
  wall.start = {0.0, 0.0};
  wall.end = {5.0, 0.0};
  rc::GlobalSurface piece;
  piece.start = {2.0, 0.04};
  piece.end = {2.5, -0.02};  // 7 degrees off the wall's direction
  rc::GlobalSurface into = wall;
  EXPECT_TRUE(rc::absorbSurface(into, piece, o));
  EXPECT_NEAR((into.end - wall.end).norm() + (into.start - wall.start).norm(), 0.0, 0.01);
  // Parallel but 0.3 m off the line, or leaving it: other surfaces.
  piece.start = {2.0, 0.3};
  piece.end = {2.5, 0.3};
  EXPECT_FALSE(rc::absorbSurface(into, piece, o));
  piece.start = {4.5, 0.0};
  piece.end = {6.5, 0.5};
  EXPECT_FALSE(rc::absorbSurface(into, piece, o));
}

TEST(PostFilter, Experiment1) {
  expectWorldClassified(recordHistory("experiment1.yaml", 2000), "experiment1");
}
TEST(PostFilter, DriveByGlass) {
  expectWorldClassified(recordHistory("drive_by.yaml", 1400), "drive_by");
}
TEST(PostFilter, DriveByGlassNearBackground) {
  expectWorldClassified(recordHistory("drive_by_glass_05.yaml", 1400), "drive_by_glass_05");
}
TEST(PostFilter, DriveByMirror) {
  expectWorldClassified(recordHistory("drive_by_mirror.yaml", 1400), "drive_by_mirror");
}
TEST(PostFilter, DriveByAluminiumPanel) {
  expectWorldClassified(recordHistory("drive_by_aluminium.yaml", 1400), "drive_by_aluminium");
}
TEST(PostFilter, DriveByPlastic) {
  expectWorldClassified(recordHistory("drive_by_plastic.yaml", 1400), "drive_by_plastic");
}
TEST(PostFilter, Museum) { expectWorldClassified(recordHistory("museum.yaml", 8000), "museum"); }

// The reflected-points test judges the correction of a fit where the points are, not at the map
// origin: 25 m away, a rotation of 0.3 degrees moves the origin by 13 cm. (Judged at the origin,
// the mirror and the aluminium panel here were taken for glass.) Glass stays glass; of its
// reflections at grazing incidence, 4.7 % stay VALID with 1 cm of pose noise (none without).
// Per-scan pose noise spreads the evidence along the line: the ends within the evaluation's
// tolerance.
constexpr double kPoseErrorEnds = 0.15;

TEST(PostFilter, MaterialsHoldWithPoseErrorsFarFromTheOrigin) {
  const rc::Pose2D where{25.0, -18.0, 0.6};
  expectWorldClassified(
      movedWithPoseErrors(recordHistory("drive_by_mirror.yaml", 1400), where, 0.01, 0.004),
      "drive_by_mirror moved, pose errors", 0.005, kPoseErrorEnds);
  expectWorldClassified(
      movedWithPoseErrors(recordHistory("drive_by_aluminium.yaml", 1400), where, 0.01, 0.004),
      "drive_by_aluminium moved, pose errors", 0.005, kPoseErrorEnds);
  expectWorldClassified(
      movedWithPoseErrors(recordHistory("drive_by.yaml", 1400), where, 0.01, 0.004),
      "drive_by moved, pose errors", 0.06, kPoseErrorEnds);
}

// The museum with 2 cm and 0.23 degrees of pose noise per scan: the aluminium panels' phantoms
// then also escape the labels here and there; a few of them among the real returns must not
// make the panels' reflections look like objects seen through glass.
TEST(PostFilter, MuseumWithPoseErrors) {
  expectWorldClassified(
      movedWithPoseErrors(recordHistory("museum.yaml", 8000), rc::Pose2D(), 0.02, 0.004),
      "museum, pose errors", 0.005, kPoseErrorEnds);
}

TEST(PostFilter, MirrorAndGlassOnTheSameWall) {
  const rc::emulator::World world = rc::emulator::parseWorld(
      "segments:\n"
      "  - {from: [0, 0], to: [3, 0], material: wall}\n"
      "  - {from: [3, 0], to: [4.2, 0], material: mirror}\n"
      "  - {from: [4.2, 0], to: [6, 0], material: wall}\n"
      "  - {from: [6, 0], to: [7.2, 0], material: glass}\n"
      "  - {from: [7.2, 0], to: [10, 0], material: wall}\n"
      "  - {from: [6, 0], to: [6, -1.1], material: wall}\n"
      "  - {from: [6, -1.1], to: [7.2, -1.1], material: paper}\n"
      "  - {from: [7.2, -1.1], to: [7.2, 0], material: wall}\n"
      "  - {from: [0, 0], to: [0, 3], material: wall}\n"
      "  - {from: [10, 0], to: [10, 3], material: wall}\n"
      "  - {from: [0, 3], to: [10, 3], material: wall}\n"
      "trajectory: {speed: 0.4, waypoints: [[1, 1.2], [9, 1.2]]}\n",
      "same_wall.yaml");
  expectWorldClassified(recordHistory(world, 1100), "mirror and glass on one wall");
}

// A corridor `length` m long with a 1 m mirror in its end wall and a doorway into a 4 m deep room
// beside it (`physics`: world keys before the segments).
rc::emulator::World corridorWithMirror(double length, const std::string& physics,
                                       const std::string& waypoints) {
  const std::string l = std::to_string(length);
  return rc::emulator::parseWorld(
      physics + "segments:\n  - {from: [0, 0], to: [" + l + ", 0], material: wall}\n" +
          "  - {from: [0, 3], to: [4, 3], material: wall}\n" + "  - {from: [5, 3], to: [" + l +
          ", 3], material: wall}\n" + "  - {from: [4, 3], to: [4, 7], material: wall}\n" +
          "  - {from: [4, 7], to: [7, 7], material: wall}\n" +
          "  - {from: [7, 7], to: [7, 3], material: wall}\n" +
          "  - {from: [0, 0], to: [0, 3], material: wall}\n" +  //
          "  - {from: [" + l + ", 0], to: [" + l + ", 1], material: wall}\n" + "  - {from: [" + l +
          ", 1], to: [" + l + ", 2], material: mirror}\n" + "  - {from: [" + l + ", 2], to: [" + l +
          ", 3], material: wall}\n" + "trajectory: {speed: 0.4, waypoints: " + waypoints + "}\n",
      "corridor_with_mirror.yaml");
}

// The corridor's one surface: the mirror in its end wall (segment 8), MIRROR and whole.
void expectTheMirrorAlone(const rc::emulator::World& world, const rc::ClassificationRun& run) {
  ASSERT_EQ(run.surfaces.size(), 1u);
  const rc::GlobalSurface& mirror = run.surfaces.front();
  EXPECT_EQ(mirror.material, rc::Material::kMirror);
  EXPECT_LE(rc::evaluation::endError(mirror, world.segments[8]), 0.15)
      << "found from (" << mirror.start.transpose() << ") to (" << mirror.end.transpose() << ")";
}

// A mirror at the end of a corridor, seen only from 11 m or more: near its normal it answers
// like a wall, a few degrees off it sends the beam back down the corridor, too far to return.
// No echo difference marks it; its silent hole in the end wall does. The doorway into the room
// beside the corridor is a hole too, with a real room behind it: no surface.
TEST(PostFilter, MirrorSeenOnlyFromAfarIsFoundByItsHole) {
  const rc::emulator::World world = corridorWithMirror(20, "", "[[1, 1.3], [9, 1.7]]");
  const EmulatedHistory h = recordHistory(world, 800);
  expectTheMirrorAlone(world, rc::classify(h.scans, {}, rc::PostFilterOptions()));
}

// A shorter corridor of bright walls, its mirror without a front return, seen off its normal,
// with the real sensor's grazing returns: every beam into the mirror brings the corridor back
// from within reach, so no crossing of its hole is silent, and no echo difference marks it.
// The hole alone shows it; the reflected-points test tells it from the doorway, whose room
// behind is real.
TEST(PostFilter, MirrorWithoutAFrontReturnIsFoundByItsHoleWithinReach) {
  const rc::emulator::World world = corridorWithMirror(
      14,
      "scanner: {grazing_returns: true}\nmaterials:\n  mirror: {surface_return_probability: "
      "0}\n  wall: {reflectance: 3}\n",
      "[[1, 2.1], [9, 2.3], [2, 2.2]]");
  const EmulatedHistory h = recordHistory(world, 1500);
  const rc::ClassificationRun run = rc::classify(h.scans, {}, rc::PostFilterOptions());
  expectTheMirrorAlone(world, run);
  const Shares shares = evaluate(h, run);
  std::printf("phantoms kept %.4f, VALID removed %.4f\n", shares.phantoms_kept,
              shares.valid_removed);
  EXPECT_LE(shares.phantoms_kept, 0.02);
  EXPECT_LE(shares.valid_removed, 0.005);
}

// Polished metal leaves the same silent hole as a mirror where its specular beams go out of
// reach, but its weak diffuse first echo is the stronger one: the hall's aluminium panel on the
// west wall, which the reflected-points test cannot try, is metal by its intensities.
TEST(PostFilter, SilentAluminiumPanelIsMetal) {
  const EmulatedHistory h = recordHistory("hall.yaml", 2600);
  const rc::ClassificationRun run = rc::classify(h.scans, {}, rc::PostFilterOptions());
  const rc::emulator::Segment& panel_segment = h.world.segments[6];
  ASSERT_EQ(panel_segment.material_name, "aluminium");
  const rc::GlobalSurface* panel = surfaceOn(run.surfaces, panel_segment);
  ASSERT_NE(panel, nullptr);
  EXPECT_EQ(panel->material, rc::Material::kMetal)
      << "I2/I1 " << panel->evidence.intensity_factor << " over " << panel->evidence.factor_scans
      << " scans";
  EXPECT_LE(rc::evaluation::endError(*panel, panel_segment), 0.15)
      << "found from (" << panel->start.transpose() << ") to (" << panel->end.transpose() << ")";
  // The mirror on the far north wall, silent as well, stays a mirror.
  const rc::GlobalSurface* mirror = surfaceOn(run.surfaces, h.world.segments[3]);
  ASSERT_NE(mirror, nullptr);
  EXPECT_EQ(mirror->material, rc::Material::kMirror);
}

// An aluminium panel facing a glass case (development scene 41): its reflection shows the case
// and the exhibit inside, which the history sees only through the panes. Fitted to the real
// returns alone, its mirrored points fitted 1 scan in 21 and the panel was taken for glass,
// leaving 9.6 % of the scene's phantoms.
TEST(PostFilter, MetalFacingAGlassCaseIsMetal) {
  const rc::emulator::World world = rc::emulator::generateScene(41).world;
  const EmulatedHistory h = recordHistory(world, 3264);
  const rc::ClassificationRun run = rc::classify(h.scans, {}, rc::PostFilterOptions());
  const auto panel_segment =
      std::find_if(world.segments.begin(), world.segments.end(),
                   [](const rc::emulator::Segment& s) { return s.material_name == "aluminium"; });
  ASSERT_NE(panel_segment, world.segments.end());
  const rc::GlobalSurface* panel = surfaceOn(run.surfaces, *panel_segment);
  ASSERT_NE(panel, nullptr);
  const Shares shares = evaluate(h, run);
  std::printf(
      "scene 41: panel %s, fit %.2f of %d scans; phantoms kept %.4f, behind glass kept %.4f\n",
      rc::materialName(panel->material), panel->evidence.reflection_fit,
      panel->evidence.reflection_tested, shares.phantoms_kept, shares.behind_glass_kept);
  EXPECT_EQ(panel->material, rc::Material::kMetal) << rc::materialName(panel->material);
  EXPECT_LE(shares.phantoms_kept, 0.01);
  EXPECT_GE(shares.behind_glass_kept, 0.98);
  // The case's panes stay glass.
  for (const rc::emulator::Segment& segment : world.segments) {
    if (segment.material_name != "glass") continue;
    const rc::GlobalSurface* found = surfaceOn(run.surfaces, segment);
    if (found) {
      EXPECT_EQ(found->material, rc::Material::kGlass)
          << "glass from (" << segment.from.transpose() << ") is "
          << rc::materialName(found->material) << ", fit " << found->evidence.reflection_fit;
    }
  }
}

// A run spread over threads joins what its blocks of scans gathered in scan order: the labels,
// the surfaces' ends and materials are those of one thread, and the evidence sums the same to
// rounding (a glass case facing an aluminium panel: holes, reflected points, the material rule).
TEST(PostFilter, ARunIsTheSameOnOneThreadAndOnSeveral) {
  const EmulatedHistory h = recordHistory(rc::emulator::generateScene(41).world, 3264);
  rc::PostFilterOptions one_thread;
  one_thread.run_threads = 1;
  const rc::ClassificationRun alone = rc::classify(h.scans, {}, one_thread);
  ASSERT_GE(alone.surfaces.size(), 3u);
  for (const int threads : {2, 3}) {
    rc::PostFilterOptions options;
    options.run_threads = threads;
    const rc::ClassificationRun run = rc::classify(h.scans, {}, options);
    EXPECT_EQ(run.labels, alone.labels) << threads << " threads";
    ASSERT_EQ(run.surfaces.size(), alone.surfaces.size()) << threads << " threads";
    for (size_t s = 0; s < run.surfaces.size(); ++s) {
      const rc::GlobalSurface &a = alone.surfaces[s], &b = run.surfaces[s];
      EXPECT_EQ(b.start, a.start);
      EXPECT_EQ(b.end, a.end);
      EXPECT_EQ(b.material, a.material);
      EXPECT_EQ(b.evidence.reflection_tested, a.evidence.reflection_tested);
      EXPECT_EQ(b.evidence.factor_scans, a.evidence.factor_scans);
      EXPECT_EQ(b.evidence.phong_samples, a.evidence.phong_samples);
      EXPECT_EQ(b.evidence.observations, a.evidence.observations);
      EXPECT_EQ(b.evidence.intensity_factor, a.evidence.intensity_factor);
      EXPECT_NEAR(b.evidence.phong_exponent, a.evidence.phong_exponent, 1e-9);
      EXPECT_NEAR(b.evidence.law_residual, a.evidence.law_residual, 1e-9);
      EXPECT_NEAR(b.confidence, a.confidence, 1e-9);
    }
  }
}

TEST(PostFilter, LaterRunsKeepIdsAndLabelNewScans) {
  const EmulatedHistory h = recordHistory("experiment1.yaml", 2000);
  const rc::PostFilterOptions options;
  const std::vector<std::shared_ptr<const rc::StoredScan>> first_half(
      h.scans.begin(), h.scans.begin() + h.scans.size() / 2);
  const rc::ClassificationRun first = rc::classify(first_half, {}, options);
  const rc::ClassificationRun second = rc::classify(h.scans, first.surfaces, options);
  ASSERT_GE(first.surfaces.size(), 1u);
  for (const rc::GlobalSurface& s : first.surfaces) {
    const auto same = std::find_if(second.surfaces.begin(), second.surfaces.end(),
                                   [&](const rc::GlobalSurface& t) { return t.id == s.id; });
    ASSERT_NE(same, second.surfaces.end());
    EXPECT_LT((same->start - s.start).norm() + (same->end - s.end).norm(), 0.3);
  }
  // A scan after the run is labelled with the known surfaces straight away.
  std::vector<uint8_t> labels;
  const size_t last = h.scans.size() - 1;
  rc::labelAgainstGlobalSurfaces(*h.scans[last], second.surfaces, options,
                                 second.real_returns.get(), rc::PrefilterVerdicts::kDropped,
                                 labels);
  EXPECT_EQ(labels, second.labels[last]);
}

// Surfaces of an earlier run that this history does not bear out go; one it finds again takes
// the new ends, however far the old ones reached.
TEST(PostFilter, EarlierSurfacesGiveWayToWhatTheHistoryShows) {
  const EmulatedHistory h = recordHistory("drive_by_mirror.yaml", 1400);
  rc::GlobalSurface overgrown;  // the mirror (5 .. 6.2 m), grown 0.8 m along the wall
  overgrown.id = 5;
  overgrown.start = {4.2, 0.0};
  overgrown.end = {6.2, 0.0};
  overgrown.material = rc::Material::kMirror;
  overgrown.evidence.observations = 1;
  rc::GlobalSurface fragment;  // glass where the far wall is plain
  fragment.id = 9;
  fragment.start = {2.0, 3.0};
  fragment.end = {2.6, 3.0};
  fragment.material = rc::Material::kGlass;
  fragment.evidence.observations = 1;
  const rc::ClassificationRun run =
      rc::classify(h.scans, {overgrown, fragment}, rc::PostFilterOptions());
  const auto withId = [&](uint32_t id) {
    return std::find_if(run.surfaces.begin(), run.surfaces.end(),
                        [&](const rc::GlobalSurface& s) { return s.id == id; });
  };
  EXPECT_EQ(withId(9), run.surfaces.end()) << "the fragment stayed";
  const auto mirror = withId(5);
  ASSERT_NE(mirror, run.surfaces.end());
  EXPECT_EQ(mirror->material, rc::Material::kMirror);
  EXPECT_NEAR(std::min(mirror->start.x(), mirror->end.x()), 5.0, 0.15);
  EXPECT_NEAR(std::max(mirror->start.x(), mirror->end.x()), 6.2, 0.15);
}

TEST(PostFilter, RecoveredReflectionsLieWhereTheObjectIs) {
  const EmulatedHistory h = recordHistory("drive_by_mirror.yaml", 1400);
  const rc::ClassificationRun run = rc::classify(h.scans, {}, rc::PostFilterOptions());
  ASSERT_GT(run.recovered.size(), 100u);
  // Phantoms behind the mirror (y < 0) map back into the corridor (0 < y < 3).
  size_t inside = 0;
  for (const Eigen::Vector2d& p : run.recovered) inside += p.y() > -0.05 && p.y() < 3.05;
  EXPECT_GE(static_cast<double>(inside) / run.recovered.size(), 0.98);
}

TEST(RefinedMap, PhantomCellsBehindTheMirrorOnlyInTheRawMap) {
  // The TSD map from raw first echoes against the one from the post-filter's labels, both
  // with the emulator's poses, on the mirror drive-by: occupied cells behind the mirror line.
  const EmulatedHistory h = recordHistory("drive_by_mirror.yaml", 1400);
  const rc::ClassificationRun run = rc::classify(h.scans, {}, rc::PostFilterOptions());
  rc::TsdGrid raw, refined;
  for (size_t i = 0; i < h.scans.size(); ++i) {
    const rc::EchoScan scan = h.scans[i]->toEchoScan();
    rc::RangeScan first, kept;
    for (size_t b = 0; b < scan.beams(); ++b) {
      first.angles.push_back(static_cast<float>(scan.angle(b)));
      first.ranges.push_back(scan.ranges[scan.offsets[b]]);
    }
    kept.angles = first.angles;
    rc::mappingRanges(scan, run.labels[i], kept.ranges);
    raw.integrate(first, h.scans[i]->sensor_pose);
    refined.integrate(kept, h.scans[i]->sensor_pose);
  }
  // Behind the mirror (5.0 .. 6.2, 0): the aisle there is 1.1 m deep, phantoms lie deeper.
  const auto phantomCells = [](const rc::TsdGrid& grid) {
    const rc::OccupancyMap map = rc::toOccupancy(grid);
    size_t count = 0;
    for (int y = 0; y < map.height; ++y) {
      for (int x = 0; x < map.width; ++x) {
        const double wx = map.origin_x + (x + 0.5) * map.resolution,
                     wy = map.origin_y + (y + 0.5) * map.resolution;
        if (wy < -0.2 && wx > 4.0 && wx < 7.2 && map.cells[y * map.width + x] == 100) ++count;
      }
    }
    return count;
  };
  const size_t raw_phantoms = phantomCells(raw), refined_phantoms = phantomCells(refined);
  std::printf("occupied cells behind the mirror: raw first echoes %zu, refined %zu\n", raw_phantoms,
              refined_phantoms);
  EXPECT_GT(raw_phantoms, 50u);
  EXPECT_EQ(refined_phantoms, 0u);
}

TEST(LayerPoints, TakeTheScansCurrentLabelsThinnedToACell) {
  // One beam straight ahead per scan, 2.0 and 2.01 m: one cell of 2 cm holds both.
  rc::EchoScan scan;
  scan.angle_min = 0.0f;
  scan.angle_increment = 0.01f;
  scan.offsets = {0, 2};
  scan.ranges = {2.0f, 3.0f};
  scan.intensities = {500, 400};
  std::vector<std::shared_ptr<const rc::StoredScan>> scans;
  for (double x : {0.0, 0.01}) {
    auto stored =
        rc::StoredScan::fromScan(scan, {rc::kReflective, rc::kAffected}, {x, 0.0, 0.0}, 0);
    // The run's labels: the pane and what it sees through it; the pre-filter's stay beside them.
    stored->setLabels({rc::kTransparent, rc::kTransparentAffected});
    scans.push_back(std::move(stored));
  }
  const std::vector<Eigen::Vector2d> panes = rc::layerPoints(scans, {rc::kTransparent}, 0.02);
  ASSERT_EQ(panes.size(), 1u);
  EXPECT_NEAR(panes[0].x(), 2.005, 1e-3);
  EXPECT_EQ(rc::layerPoints(scans, {rc::kTransparentAffected}, 0.02).size(), 1u);
  EXPECT_TRUE(rc::layerPoints(scans, {rc::kReflective, rc::kAffected}, 0.02).empty());
}
