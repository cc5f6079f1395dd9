// The offline chain on emulator scans: with truth poses and with the mapper's, the mirror found
// and typed, phantoms out, and the pre-filter typing returns on the known surface after a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reflection_classifier/chain.h"
#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/emulator/scene_generator.h"
#include "reflection_classifier/evaluation/emulated_drive.h"
#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/evaluation/trajectory_error.h"
#include "reflection_classifier/io/surface_file.h"

namespace rc = reflection_classifier;
namespace ev = reflection_classifier::evaluation;

namespace {

struct ChainRun {
  std::vector<rc::GlobalSurface> surfaces;
  double trajectory_rms = 0.0, largest_error = 0.0;
  size_t phantoms = 0, phantoms_kept = 0;
  size_t typed_by_prefilter = 0;  // returns the pre-filter labelled MIRROR(_AFFECTED)
};

// Every `stride`th of the model's first `scans` scans; with truth poses `passes` times over
// (the robot drives by again: the pre-filter then knows the surfaces of the first pass's runs).
ChainRun runChain(const rc::emulator::ScannerModel& model, const std::string& world, bool mapping,
                  uint64_t scans, int passes, uint64_t stride) {
  rc::ReflectionChain chain(rc::ChainOptions(), mapping, ev::emulateScan(model, 0).sensor_pose);
  ChainRun out;
  ev::TrajectoryError trajectory;
  std::vector<std::vector<uint8_t>> truth;
  std::vector<std::vector<float>> ranges;
  for (uint64_t n = 0; n < passes * scans; n += stride) {
    const bool later_pass = n >= scans;
    const ev::EmulatedScan s = ev::emulateScan(model, n % scans);
    const rc::ReflectionChain::Step step = chain.process(
        s.scan, s.stamp_ns, mapping ? std::nullopt : std::optional<rc::Pose2D>(s.sensor_pose));
    EXPECT_TRUE(step.posed);
    trajectory.add(step.pose, s.sensor_pose);
    for (uint8_t l : step.prefilter_labels)
      out.typed_by_prefilter += later_pass && (l == rc::kMirror || l == rc::kMirrorAffected);
    if (!step.stored) continue;
    truth.push_back(s.truth);
    ranges.push_back(s.scan.ranges);
  }
  const rc::ClassificationRun run = chain.finish();
  out.surfaces = run.surfaces;
  out.trajectory_rms = trajectory.rms();
  out.largest_error = trajectory.largest();
  ev::LabelScores scores;
  for (size_t i = 0; i < run.labels.size() && i < truth.size(); ++i)
    EXPECT_TRUE(scores.add(truth[i], run.labels[i], ranges[i]));
  out.phantoms = scores.phantoms_removed.total;
  out.phantoms_kept = out.phantoms - scores.phantoms_removed.hits;
  std::printf(
      "%s (%s poses): %zu surfaces, trajectory RMS %.4f m (largest %.4f m), phantoms kept %zu "
      "of %zu, %zu returns typed by the pre-filter\n",
      world.c_str(), mapping ? "mapper" : "truth", out.surfaces.size(), out.trajectory_rms,
      out.largest_error, out.phantoms_kept, out.phantoms, out.typed_by_prefilter);
  return out;
}

// A world of worlds/, every second scan, seed 3.
ChainRun runChain(const char* world, bool mapping, uint64_t scans, int passes = 1) {
  const rc::emulator::ScannerModel model(
      rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/" + world), 3);
  return runChain(model, world, mapping, scans, passes, 2);
}

void expectMirrorFound(const ChainRun& run, bool known_on_the_second_pass) {
  ASSERT_FALSE(run.surfaces.empty());
  const rc::GlobalSurface& s = run.surfaces.front();
  EXPECT_EQ(s.material, rc::Material::kMirror);
  EXPECT_NEAR(std::min(s.start.x(), s.end.x()), 5.0, 0.15);
  EXPECT_NEAR(std::max(s.start.x(), s.end.x()), 6.2, 0.15);
  EXPECT_GT(run.phantoms, 1000u);
  EXPECT_LE(run.phantoms_kept, 0.01 * run.phantoms);
  // After the pass-by run the pre-filter knows the mirror: on the way back its returns come
  // typed.
  if (known_on_the_second_pass) {
    EXPECT_GT(run.typed_by_prefilter, 1000u);
  }
}

}  // namespace

TEST(Chain, DriveByMirrorWithTruthPoses) {
  const ChainRun run = runChain("drive_by_mirror.yaml", false, 1400, 2);
  EXPECT_EQ(run.trajectory_rms, 0.0);
  expectMirrorFound(run, true);
}

TEST(Chain, DriveByMirrorWithMapperPoses) {
  const ChainRun run = runChain("drive_by_mirror.yaml", true, 1400);
  EXPECT_LT(run.trajectory_rms, 0.02);
  expectMirrorFound(run, false);
}

// Development scene 57 (a generated hall, not a held-out seed), without odometry: along the
// east wall a mapper that carries a fit's yaw correction on as a turn is lost (2.6 m off at
// scan 1800, 10.7 m RMS over the drive).
TEST(Chain, MapperDoesNotTakeACorrectionForATurn) {
  const rc::emulator::ScannerModel model(rc::emulator::generateScene(57).world, 57);
  const ChainRun run = runChain(model, "generated scene 57", true, 1800, 1, 1);
  EXPECT_LE(run.trajectory_rms, 0.03);
  EXPECT_LE(run.largest_error, 0.06);
}

TEST(Chain, KnownSurfacesInTheSensorFrame) {
  rc::GlobalSurface mirror;
  mirror.start = {2, -1};
  mirror.end = {2, 1};
  mirror.material = rc::Material::kMirror;
  rc::GlobalSurface unknown = mirror;
  unknown.material = rc::Material::kUnknown;
  const std::vector<rc::SurfaceLine> lines =
      rc::surfacesInSensorFrame({mirror, unknown}, {1.0, 0.0, M_PI / 2});
  ASSERT_EQ(lines.size(), 1u);  // untyped surfaces are the post-filter's business
  // Seen from (1, 0) facing +y, the mirror at x = 2 lies to the right, 1 m away.
  EXPECT_NEAR(lines[0].offset, 1.0, 1e-9);
  EXPECT_NEAR(lines[0].normal.y(), -1.0, 1e-9);
  EXPECT_EQ(lines[0].behind_label, rc::kMirrorAffected);
}

namespace {

struct EarlyPhantoms {
  size_t phantoms = 0, labelled = 0;
};

// The museum's first `scans` scans with truth poses through `chain`: how many of the returns
// the truth puts behind the mirror wall the post-filter labels as phantoms.
EarlyPhantoms mirrorWallPhantoms(rc::ReflectionChain& chain, uint64_t scans) {
  const rc::emulator::World world =
      rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml");
  int mirror_wall = -1;
  for (size_t i = 0; i < world.segments.size(); ++i)
    if (world.segments[i].material_name == "mirror") mirror_wall = static_cast<int>(i);
  const rc::emulator::ScannerModel model(world, 3);
  EarlyPhantoms out;
  ev::emulateDrive(model, scans, 1, [&](ev::EmulatedScan& s) {
    const rc::ReflectionChain::Step step = chain.process(s.scan, s.stamp_ns, s.sensor_pose);
    for (size_t k = 0; k < s.truth.size() && k < step.labels.size(); ++k) {
      if (s.truth[k] != rc::kMirrorAffected || s.truth_surfaces[k] != mirror_wall) continue;
      ++out.phantoms;
      out.labelled += step.labels[k] == rc::kMirrorAffected;
    }
  });
  return out;
}

}  // namespace

// A robot back in the museum with the surfaces of its first visit knows the mirror wall from its
// first scan on; a fresh one has no run in its first 10 s and labels none of its phantoms.
TEST(Chain, KnownSurfacesLabelPhantomsFromTheFirstScan) {
  const ChainRun visit = runChain("museum.yaml", false, 3700);
  rc::SurfacesFile saved;
  saved.frame_id = "map";
  saved.surfaces = visit.surfaces;
  const std::string path = ::testing::TempDir() + "/museum_surfaces.yaml";
  std::string error;
  ASSERT_TRUE(rc::writeSurfacesFile(path, saved, error)) << error;

  rc::SurfacesFile known;
  std::vector<std::string> errors;
  ASSERT_TRUE(rc::readSurfacesFile(path, known, errors)) << errors.front();
  rc::ReflectionChain returning(rc::ChainOptions(), false);
  returning.classifier().setSurfaces(known.surfaces);
  const EarlyPhantoms with_file = mirrorWallPhantoms(returning, 400);
  rc::ReflectionChain fresh(rc::ChainOptions(), false);
  const EarlyPhantoms without = mirrorWallPhantoms(fresh, 400);
  std::printf("first 10 s: %zu of %zu mirror wall phantoms labelled with the file, %zu without\n",
              with_file.labelled, with_file.phantoms, without.labelled);
  ASSERT_GT(with_file.phantoms, 500u);
  EXPECT_GE(with_file.labelled, 0.98 * with_file.phantoms);
  EXPECT_EQ(without.labelled, 0u);

  // The runs of the second visit refine the loaded surfaces and keep their ids and materials.
  const rc::ClassificationRun run = returning.finish();
  for (const rc::GlobalSurface& loaded : known.surfaces) {
    if (loaded.material != rc::Material::kMirror) continue;
    const auto same = std::find_if(run.surfaces.begin(), run.surfaces.end(),
                                   [&](const rc::GlobalSurface& s) { return s.id == loaded.id; });
    ASSERT_NE(same, run.surfaces.end()) << "surface " << loaded.id << " lost its id";
    EXPECT_EQ(same->material, rc::Material::kMirror);
    EXPECT_LT((same->start - loaded.start).norm() + (same->end - loaded.end).norm(), 0.2);
  }
}
