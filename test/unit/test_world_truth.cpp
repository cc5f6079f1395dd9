// Scoring against an emulated world: materials of segments, overlaps of found lines, distances,
// map scores and shares.
#include <gtest/gtest.h>

#include "reflection_classifier/evaluation/world_truth.h"

namespace rc = reflection_classifier;
namespace evaluation = reflection_classifier::evaluation;

namespace {

const rc::emulator::World kWorld = rc::emulator::parseWorld(
    "segments:\n"
    "  - {from: [0, 0], to: [4, 0], material: wall}\n"
    "  - {from: [1, 2], to: [2, 2], material: mirror}\n"
    "  - {from: [3, 2], to: [4, 2], material: glass}\n"
    "trajectory: {waypoints: [[1, 1]]}\n",
    "truth.yaml");

}  // namespace

TEST(WorldTruth, MaterialsOfSegments) {
  EXPECT_EQ(evaluation::truthMaterial(kWorld.segments[0]), rc::Material::kUnknown);
  EXPECT_EQ(evaluation::truthMaterial(kWorld.segments[1]), rc::Material::kMirror);
  EXPECT_EQ(evaluation::truthMaterial(kWorld.segments[2]), rc::Material::kGlass);
}

TEST(WorldTruth, OverlapsAndDistances) {
  EXPECT_NEAR(evaluation::overlapOnSegment(kWorld.segments[1], {1.5, 2.01}, {2.5, 2.01}), 0.5,
              1e-6);
  EXPECT_EQ(evaluation::overlapOnSegment(kWorld.segments[1], {1.5, 2.5}, {2.5, 2.5}), 0.0);
  const rc::emulator::Segment* under = evaluation::segmentUnder(kWorld, {3.1, 2.0}, {3.9, 2.0});
  ASSERT_NE(under, nullptr);
  EXPECT_EQ(under->material_name, "glass");
  EXPECT_EQ(evaluation::segmentUnder(kWorld, {0, 1}, {1, 1}), nullptr);
  // A free-standing mirror's two faces: the mirror, though the back overlaps 2 cm more.
  const rc::emulator::World faces = rc::emulator::parseWorld(
      "segments:\n"
      "  - {from: [0, 0], to: [1, 0], material: mirror}\n"
      "  - {from: [-0.02, -0.03], to: [1.0, -0.03], material: wall}\n"
      "trajectory: {waypoints: [[1, 1]]}\n",
      "faces.yaml");
  const rc::emulator::Segment* face =
      evaluation::segmentUnder(faces, {-0.05, -0.01}, {1.0, -0.01}, 0.1, 0.1);
  ASSERT_NE(face, nullptr);
  EXPECT_EQ(face->material_name, "mirror");
  EXPECT_NEAR(evaluation::distanceToWorld(kWorld, {2.0, 0.3}), 0.3, 1e-9);
}

TEST(WorldTruth, MapScoreCountsOffWorldCells) {
  rc::OccupancyMap map;
  map.resolution = 0.1;
  map.width = 40;
  map.height = 30;
  map.cells.assign(map.width * map.height, 0);
  map.cells[0 * map.width + 20] = 100;   // on the wall y = 0
  map.cells[10 * map.width + 20] = 100;  // (2.05, 1.05): 0.95 m from everything
  const evaluation::MapScore score = evaluation::scoreMap(map, kWorld, 0.1);
  EXPECT_EQ(score.occupied, 2u);
  EXPECT_EQ(score.off_world, 1u);
  evaluation::TruthShare share;
  EXPECT_EQ(share.value(), 1.0);
  share.add(true);
  share.add(false);
  EXPECT_EQ(share.value(), 0.5);
}
