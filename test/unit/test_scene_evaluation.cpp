// A smoke run of the generalization evaluation on two training scenes and a development scene:
// the offline chain with truth poses and with the mapper's, scored against each scene's truth,
// and the tool's files.
// The bounds are a little outside what the chain measures on these seeds (README,
// "Generated scenes"), so that a regression in any figure fails.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "reflection_classifier/evaluation/scene_evaluation.h"

namespace rc = reflection_classifier;
namespace ev = reflection_classifier::evaluation;

namespace {

void print(const ev::SceneEvaluation& e) {
  const ev::ChainEvaluation& t = e.truth_poses;
  std::printf(
      "%s, %zu scans: phantoms kept %.4f, seen through glass kept %.4f, valid removed %.4f, "
      "surfaces %zu of %zu (+%zu spurious), pre-filter precision %.3f recall %.3f, mapper "
      "trajectory %.1f mm, ghost cells %zu of %zu, free outside %zu of %zu\n",
      e.name.c_str(), e.scans, 1 - t.labels.phantoms_removed.value(),
      t.labels.behind_glass_kept.value(), 1 - t.labels.valid_kept.value(), t.surfaces.found,
      t.surfaces.real.size(), t.surfaces.spurious, e.prefilter_precision.value(),
      e.prefilter_recall.value(), 1000 * e.mapped.trajectory_rms, e.map_score.off_world,
      e.map_score.occupied, e.free_outside, e.free_cells);
}

double share(size_t part, size_t whole) { return whole ? static_cast<double>(part) / whole : 1.0; }

}  // namespace

TEST(SceneEvaluation, CorridorWithMirrorsGlassAndMetal) {
  const ev::SceneEvaluation e = ev::evaluateScene(rc::emulator::generateScene(2), {});
  print(e);
  EXPECT_EQ(e.layout, "corridor");
  EXPECT_GT(e.scans, 2000u);
  const ev::ChainEvaluation& t = e.truth_poses;
  EXPECT_GT(t.labels.phantoms_removed.total, 20000u);
  EXPECT_LE(1 - t.labels.phantoms_removed.value(), 0.002);
  EXPECT_GE(t.labels.behind_glass_kept.value(), 0.93);
  EXPECT_LE(1 - t.labels.valid_kept.value(), 0.01);
  EXPECT_EQ(t.surfaces.real.size(), 6u);
  EXPECT_EQ(t.surfaces.found, 6u);  // the far-wall mirror too, by its hole
  EXPECT_LE(t.surfaces.spurious, 1u);
  EXPECT_GE(e.prefilter_precision.value(), 0.93);
  EXPECT_GE(e.prefilter_recall.value(), 0.93);
  EXPECT_LE(e.mapped.trajectory_rms, 0.025);
  EXPECT_LE(share(e.map_score.off_world, e.map_score.occupied), 0.01);
  EXPECT_LE(share(e.free_outside, e.free_cells), 0.01);
  EXPECT_EQ(e.truth_poses.trajectory_rms, 0.0);
}

// Development scene 61: a mirror on a far wall reflects a room the history never sees, so none
// of its tested scans fits and only its steady I2/I1 (1.10, relative spread 0.172) tells it
// from glass. With mirror_factor_spread 0.17 it is taken for glass: 10 of 11 surfaces, 9.9 % of
// the phantoms kept.
TEST(SceneEvaluation, HallWithAFarWallMirrorBeforeAnUnseenRoom) {
  const ev::SceneEvaluation e = ev::evaluateScene(rc::emulator::generateScene(61), {});
  print(e);
  const ev::ChainEvaluation& t = e.truth_poses;
  EXPECT_LE(1 - t.labels.phantoms_removed.value(), 0.02);
  EXPECT_EQ(t.surfaces.real.size(), 11u);
  EXPECT_EQ(t.surfaces.found, 11u);
}

TEST(SceneEvaluation, ToolWritesTableImagesAndWorldForAHall) {
  const std::string out = ::testing::TempDir() + "/scene_evaluation";
  const std::string command = std::string(TOOLS_DIR) +
                              "/evaluate_scenes --seeds 3 --jobs 1 --out " + out + " > " + out +
                              ".log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  struct stat info;
  for (const char* file :
       {"evaluation.csv", "evaluation.png", "scene_3_hall/layers.png", "scene_3_hall/map.png",
        "scene_3_hall/map.yaml", "scene_3_hall/surfaces.csv", "scene_3_hall/world.yaml"})
    EXPECT_EQ(::stat((out + "/" + file).c_str(), &info), 0) << file;
  const YAML::Node table = YAML::LoadFile(out + "/evaluation.yaml");
  const YAML::Node a = table["aggregate"];
  std::printf(
      "scene_3_hall: phantoms kept %.4f, seen through glass kept %.4f, valid removed %.4f, "
      "surfaces %d of %d (+%d), trajectory %.1f mm\n",
      a["phantoms_kept"].as<double>(), a["behind_glass_kept"].as<double>(),
      a["valid_removed"].as<double>(), a["surfaces_found"].as<int>(), a["surfaces_real"].as<int>(),
      a["surfaces_spurious"].as<int>(), 1000 * a["trajectory_rms"].as<double>());
  EXPECT_LE(a["phantoms_kept"].as<double>(), 0.025);
  EXPECT_GE(a["behind_glass_kept"].as<double>(), 0.97);
  EXPECT_LE(a["valid_removed"].as<double>(), 0.006);
  EXPECT_EQ(a["surfaces_real"].as<int>(), 11);
  EXPECT_EQ(a["surfaces_found"].as<int>(), 11);
  EXPECT_LE(a["surfaces_spurious"].as<int>(), 2);
  EXPECT_LE(a["trajectory_rms"].as<double>(), 0.025);
  EXPECT_GE(a["prefilter_recall"].as<double>(), 0.8);
  EXPECT_LE(a["map_ghost_cells"].as<double>(), 0.03);
  EXPECT_LE(a["map_free_outside"].as<double>(), 0.01);
  // postfilter/scan as published, first visit included.
  for (const char* figure :
       {"nav_stopped_at_surface", "nav_behind_specular", "nav_short_off_surface"})
    ASSERT_TRUE(a[figure].IsDefined()) << figure;
  std::printf(
      "scene_3_hall navigation scan: %.4f stop at known surfaces, %.5f behind specular, "
      "%d short off them\n",
      a["nav_stopped_at_surface"].as<double>(), a["nav_behind_specular"].as<double>(),
      a["nav_short_off_surface"].as<int>());
  // The world file the online chain would load gives the same scene back.
  const rc::emulator::World world = rc::emulator::loadWorld(out + "/scene_3_hall/world.yaml");
  EXPECT_EQ(world.segments.size(), rc::emulator::generateScene(3).world.segments.size());
  EXPECT_EQ(table["worst"]["phantoms_kept"]["seed"].as<int>(), 3);
}
