// Generated scenes: deterministic in the seed, written and read back unchanged, every catalogue
// element in the mix, a trajectory on the floor and clear of every segment, physics that
// differs from seed to seed within the measured ranges, and training and held-out seeds apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/emulator/scene_generator.h"
#include "reflection_classifier/evaluation/world_truth.h"

namespace rc = reflection_classifier;
namespace emulator = reflection_classifier::emulator;

TEST(SceneGenerator, DeterministicInTheSeed) {
  EXPECT_EQ(emulator::formatWorld(emulator::generateScene(7).world),
            emulator::formatWorld(emulator::generateScene(7).world));
  EXPECT_NE(emulator::formatWorld(emulator::generateScene(7).world),
            emulator::formatWorld(emulator::generateScene(9).world));
}

TEST(SceneGenerator, WorldFileReadsBackUnchanged) {
  for (uint32_t seed : {2u, 3u}) {
    const emulator::GeneratedScene scene = emulator::generateScene(seed);
    const emulator::World back = emulator::parseWorld(emulator::formatWorld(scene.world), "back");
    ASSERT_EQ(back.segments.size(), scene.world.segments.size());
    for (size_t i = 0; i < back.segments.size(); ++i) {
      const emulator::Segment& a = scene.world.segments[i];
      const emulator::Segment& b = back.segments[i];
      EXPECT_LT((a.from - b.from).norm() + (a.to - b.to).norm(), 1e-6) << i;
      EXPECT_EQ(a.material.kind, b.material.kind) << i;
      EXPECT_NEAR(a.material.surface_return_probability, b.material.surface_return_probability,
                  1e-6);
      EXPECT_NEAR(a.material.grazing_angle_deg, b.material.grazing_angle_deg, 1e-6);
    }
    EXPECT_NEAR(back.scanner.range_noise, scene.world.scanner.range_noise, 1e-9);
    EXPECT_NEAR(back.scanner.mixed_pixel_probability, scene.world.scanner.mixed_pixel_probability,
                1e-9);
    EXPECT_EQ(back.trajectory.waypoints.size(), scene.world.trajectory.waypoints.size());
    EXPECT_EQ(back.trajectory.loop, scene.world.trajectory.loop);
    EXPECT_EQ(back.name, scene.world.name);
  }
}

TEST(SceneGenerator, EveryCatalogueElementAppearsOnTheTrainingSeeds) {
  std::map<std::string, int> count;
  std::set<std::string> layouts;
  for (uint32_t seed : emulator::trainingSeeds()) {
    const emulator::GeneratedScene scene = emulator::generateScene(seed);
    ASSERT_EQ(scene.elements.size(), scene.world.segments.size());
    layouts.insert(scene.layout);
    for (const std::string& e : std::set<std::string>(scene.elements.begin(), scene.elements.end()))
      ++count[e];
  }
  EXPECT_EQ(layouts.size(), 2u);
  for (const char* element :
       {"flush mirror", "far-wall mirror", "free-standing mirror", "glass partition", "glass door",
        "display case", "exhibit", "plastic screen", "aluminium panel", "aluminium door", "pillar",
        "clutter", "room behind", "object behind glass"})
    EXPECT_GE(count[element], 2) << element;
  // Halls always have the case, the far-wall mirror and a free-standing mirror.
  EXPECT_GE(count["display case"], 9);
  EXPECT_EQ(count["far-wall mirror"], 20);
}

TEST(SceneGenerator, TrajectoryStaysOnTheFloorAndClearOfEverySegment) {
  for (uint32_t seed : emulator::trainingSeeds()) {
    const emulator::GeneratedScene scene = emulator::generateScene(seed);
    const emulator::ScannerModel model(scene.world, seed);
    ASSERT_GT(model.duration(), 30.0) << seed;
    double closest = 1e9;
    for (double t = 0.0; t <= model.duration(); t += 0.25) {
      const rc::Pose2D pose = model.basePoseAt(t);
      ASSERT_TRUE(emulator::onFloor(scene, pose.translation())) << seed << " at " << t << " s";
      closest = std::min(closest, rc::evaluation::distanceToWorld(scene.world, pose.translation()));
    }
    EXPECT_GT(closest, 0.4) << scene.world.name;
  }
}

TEST(SceneGenerator, PhysicsDiffersBetweenSeedsWithinTheMeasuredRanges) {
  std::set<double> glass_dropouts, metal_floors, noise;
  for (uint32_t seed : emulator::trainingSeeds()) {
    const emulator::GeneratedScene scene = emulator::generateScene(seed);
    for (const emulator::Segment& s : scene.world.segments) {
      if (s.material_name == "glass") {
        glass_dropouts.insert(s.material.surface_return_probability);
        EXPECT_GE(s.material.grazing_angle_deg, 65.0);
        EXPECT_LE(s.material.grazing_angle_deg, 78.0);
      }
      if (s.material_name == "aluminium") {
        metal_floors.insert(s.material.surface_return_factor);
        EXPECT_GE(s.material.phong_exponent, 2500.0);
      }
    }
    noise.insert(scene.world.scanner.range_noise);
    EXPECT_GE(scene.world.scanner.range_noise, 0.008);
    EXPECT_LE(scene.world.scanner.range_noise, 0.015);
  }
  EXPECT_GE(glass_dropouts.size(), 15u);
  EXPECT_GE(metal_floors.size(), 15u);
  EXPECT_EQ(noise.size(), 20u);
}

// Held-out physics: the seed's building, with every drawn value outside the span the
// thresholds were chosen under, and the real sensor's grazing returns on some seeds.
TEST(SceneGenerator, HeldOutPhysicsLiesOutsideTheTrainingSpansInTheSameBuilding) {
  size_t grazing = 0, glass_without_echo = 0, mirrors_without_front = 0;
  for (uint32_t seed : emulator::heldOutSeeds()) {
    const emulator::GeneratedScene trained = emulator::generateScene(seed);
    const emulator::GeneratedScene outer =
        emulator::generateScene(seed, emulator::PhysicsRange::kHeldOut);
    EXPECT_EQ(outer.physics, emulator::PhysicsRange::kHeldOut);
    EXPECT_EQ(outer.world.name, trained.world.name + "_outer_physics");
    ASSERT_EQ(outer.world.segments.size(), trained.world.segments.size());
    for (size_t i = 0; i < outer.world.segments.size(); ++i) {
      EXPECT_EQ(outer.world.segments[i].from, trained.world.segments[i].from);
      EXPECT_EQ(outer.world.segments[i].material_name, trained.world.segments[i].material_name);
    }
    EXPECT_EQ(outer.world.trajectory.waypoints.size(), trained.world.trajectory.waypoints.size());
    for (const emulator::Segment& s : outer.world.segments) {
      const emulator::MaterialPhysics& m = s.material;
      if (s.material_name == "glass") {
        EXPECT_TRUE(m.grazing_angle_deg < 65.0 || m.grazing_angle_deg > 78.0) << seed;
        EXPECT_TRUE(m.surface_return_probability < 0.3 || m.surface_return_probability > 0.7);
        glass_without_echo += m.surface_return_probability < 0.1;
      }
      if (s.material_name == "mirror") {
        EXPECT_TRUE(m.phong_exponent < 2000.0 || m.phong_exponent > 5000.0) << seed;
        mirrors_without_front += m.surface_return_probability < 0.2;
      }
      if (s.material_name == "aluminium")
        EXPECT_TRUE(m.surface_return_factor < 0.05 || m.surface_return_factor > 0.2) << seed;
    }
    const double noise = outer.world.scanner.range_noise;
    EXPECT_TRUE(noise < 0.008 || noise > 0.015) << seed;
    EXPECT_FALSE(trained.world.scanner.grazing_returns);
    grazing += outer.world.scanner.grazing_returns;
  }
  EXPECT_GE(grazing, 5u);
  EXPECT_LE(grazing, 15u);
  EXPECT_GT(glass_without_echo, 0u);
  EXPECT_GT(mirrors_without_front, 0u);
}

TEST(SceneGenerator, TrainingAndHeldOutSeedsAreApart) {
  const std::vector<uint32_t> training = emulator::trainingSeeds(), held = emulator::heldOutSeeds();
  EXPECT_EQ(training.size(), 20u);
  EXPECT_EQ(held.size(), 20u);
  for (uint32_t s : held) EXPECT_EQ(std::count(training.begin(), training.end(), s), 0) << s;
}

TEST(SceneGenerator, FloorContainsTheHallButNotWhatLiesBeyondItsWalls) {
  const emulator::GeneratedScene hall = emulator::generateScene(3);
  EXPECT_TRUE(emulator::onFloor(hall, {0.5, 0.5}));
  EXPECT_FALSE(emulator::onFloor(hall, {-5.0, 0.5}));
  EXPECT_FALSE(emulator::onFloor(hall, {0.5, -0.5}));
}
