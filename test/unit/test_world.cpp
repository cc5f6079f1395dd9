// World files: the shipped ones load; every kind of mistake names file and line.
#include <gtest/gtest.h>

#include "reflection_classifier/emulator/world.h"

#include "malformed_worlds.h"

namespace rc = reflection_classifier::emulator;

namespace {

std::string errorOf(const std::string& text) {
  try {
    rc::parseWorld(text, "test.yaml");
  } catch (const rc::WorldError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "name: box\n"
    "segments:\n"
    "  - {from: [0, 0], to: [4, 0], material: wall}\n"
    "trajectory: {waypoints: [[1, 1]]}\n";

}  // namespace

TEST(World, ShippedWorldsLoad) {
  for (const char* name :
       {"experiment1", "drive_by", "drive_by_glass_05", "drive_by_glass_16", "drive_by_mirror",
        "drive_by_aluminium", "drive_by_plastic", "museum", "corridor", "hall"}) {
    const rc::World world = rc::loadWorld(std::string(WORLDS_DIR) + "/" + name + ".yaml");
    EXPECT_EQ(world.name, name);
    EXPECT_GE(world.segments.size(), 9u) << name;
    EXPECT_FALSE(world.trajectory.waypoints.empty()) << name;
  }
}

TEST(World, MinimalWorldAndMaterialOverride) {
  const rc::World world = rc::parseWorld(kMinimal, "test.yaml");
  ASSERT_EQ(world.segments.size(), 1u);
  EXPECT_EQ(world.segments[0].material.kind, rc::MaterialKind::kDiffuse);
  EXPECT_DOUBLE_EQ(world.trajectory.speed, 0.4);

  const rc::World custom = rc::parseWorld(
      "segments:\n"
      "  - {from: [0, 0], to: [4, 0], material: frosted}\n"
      "materials:\n"
      "  frosted: {base: glass, surface_return_probability: 0.9}\n"
      "trajectory: {waypoints: [[1, 1]]}\n",
      "test.yaml");
  EXPECT_EQ(custom.segments[0].material.kind, rc::MaterialKind::kTransparent);
  EXPECT_DOUBLE_EQ(custom.segments[0].material.surface_return_probability, 0.9);
}

TEST(World, ErrorsNameFileAndLine) {
  EXPECT_EQ(errorOf("name: x\nsegmets: []\n").rfind("test.yaml:2: unknown key 'segmets'", 0), 0u)
      << errorOf("name: x\nsegmets: []\n");
  const std::string unknown_material = errorOf(
      "segments:\n  - {from: [0, 0], to: [4, 0], material: wood}\ntrajectory: {waypoints: [[1, "
      "1]]}\n");
  EXPECT_NE(unknown_material.find("test.yaml:2: unknown material 'wood'"), std::string::npos)
      << unknown_material;
  const std::string bad_number = errorOf(
      "segments:\n  - {from: [0, x], to: [4, 0], material: wall}\ntrajectory: {waypoints: [[1, "
      "1]]}\n");
  EXPECT_NE(bad_number.find("test.yaml:2: from y must be a finite number"), std::string::npos)
      << bad_number;
  const std::string bad_speed = errorOf(std::string(kMinimal) + "seed: -3\n");
  EXPECT_NE(bad_speed.find("test.yaml:5: seed = -3 is outside"), std::string::npos) << bad_speed;
  EXPECT_NE(errorOf("segments: [\n").find("test.yaml:"), std::string::npos);
  EXPECT_NE(errorOf("segments:\n  - {from: [1, 1], to: [1, 1], material: wall}\n"
                    "trajectory: {waypoints: [[1, 1]]}\n")
                .find("zero length"),
            std::string::npos);
  EXPECT_NE(
      errorOf("segments:\n  - {from: [0, 0], to: [1, 1], material: wall}\n").find("trajectory"),
      std::string::npos);
  EXPECT_THROW(rc::loadWorld("/nonexistent/world.yaml"), rc::WorldError);
}

TEST(World, ValuesOfTheWrongShapeNameFileAndLine) {
  // Each names the file and line; none escapes past every caller as yaml-cpp's conversion
  // error, which names no file.
  for (const auto& [text, after_name] : reflection_classifier::testing::malformedWorlds()) {
    const std::string error = errorOf(text);
    EXPECT_EQ(error.rfind("test.yaml" + after_name, 0), 0u) << "got '" << error << "' for:\n"
                                                            << text;
  }
}
