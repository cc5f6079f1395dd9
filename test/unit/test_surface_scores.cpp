// Scoring reported surfaces against the world: found whole with the right material, reported
// but too long or of the wrong material, spurious on a wall or twice on one segment, and
// segments that do not count.
#include <gtest/gtest.h>

#include "reflection_classifier/evaluation/surface_scores.h"
#include "surface_along.h"

namespace rc = reflection_classifier;
namespace evaluation = reflection_classifier::evaluation;

namespace {

const rc::emulator::World kWorld = rc::emulator::parseWorld(
    "segments:\n"
    "  - {from: [0, 0], to: [4, 0], material: wall}\n"
    "  - {from: [1, 2], to: [2, 2], material: mirror}\n"
    "  - {from: [3, 2], to: [4, 2], material: glass}\n"
    "  - {from: [5, 2], to: [6, 2], material: aluminium}\n"
    "trajectory: {waypoints: [[1, 1]]}\n",
    "scores.yaml");

using rc::testing::along;

}  // namespace

TEST(SurfaceScores, FoundWholeWithTheRightMaterialEitherWayRound) {
  const evaluation::SurfaceScore score =
      evaluation::scoreSurfaces(kWorld, {true, true, true, false},
                                {along({2.05, 2.0}, {0.92, 2.0}, rc::Material::kMirror),
                                 along({3.0, 2.02}, {4.1, 2.02}, rc::Material::kGlass)});
  ASSERT_EQ(score.real.size(), 2u);  // the wall never counts, the aluminium is not counted
  EXPECT_EQ(score.found, 2u);
  EXPECT_EQ(score.spurious, 0u);
  EXPECT_EQ(score.real[0].segment, 1);
  EXPECT_NEAR(score.real[0].end_error, 0.08, 1e-9);
  EXPECT_NEAR(score.real[1].end_error, 0.102, 1e-3);
  EXPECT_EQ(score.real[1].report, 1);
}

TEST(SurfaceScores, TooLongOrWrongMaterialIsReportedButNotFound) {
  const evaluation::SurfaceScore score =
      evaluation::scoreSurfaces(kWorld, {true, true, true, true},
                                {along({1.0, 2.0}, {2.4, 2.0}, rc::Material::kMirror),
                                 along({3.0, 2.0}, {4.0, 2.0}, rc::Material::kMirror)});
  ASSERT_EQ(score.real.size(), 3u);
  EXPECT_EQ(score.found, 0u);
  EXPECT_TRUE(score.real[0].reported);
  EXPECT_NEAR(score.real[0].end_error, 0.4, 1e-9);
  EXPECT_TRUE(score.real[1].reported);
  EXPECT_EQ(score.real[1].material, rc::Material::kMirror);
  EXPECT_FALSE(score.real[2].reported);
  EXPECT_EQ(score.spurious, 0u);
}

TEST(SurfaceScores, OnAWallOrASecondTimeIsSpurious) {
  const evaluation::SurfaceScore score = evaluation::scoreSurfaces(
      kWorld, {true, true, true, true},
      {along({0.5, 0.0}, {1.5, 0.0}, rc::Material::kGlass),      // on the wall
       along({1.0, 2.0}, {1.4, 2.0}, rc::Material::kMirror),     // a fragment first
       along({1.0, 2.0}, {2.0, 2.0}, rc::Material::kMirror),     // then the whole
       along({2.0, 3.0}, {3.0, 3.5}, rc::Material::kUnknown)});  // on nothing
  EXPECT_EQ(score.reported, 4u);
  EXPECT_EQ(score.spurious, 3u);
  EXPECT_EQ(score.found, 1u);  // the whole second report replaces the fragment
  EXPECT_TRUE(score.real[0].found);
  EXPECT_NEAR(score.real[0].end_error, 0.0, 1e-9);
}

TEST(SurfaceScores, EndErrorIsTheWorseEndPairedEitherWayRound) {
  const rc::emulator::Segment& mirror = kWorld.segments[1];  // (1, 2) to (2, 2)
  const rc::GlobalSurface reversed = along({2.05, 2.0}, {0.98, 2.0}, rc::Material::kMirror);
  EXPECT_NEAR(evaluation::endError(reversed, mirror), 0.05, 1e-12);
  const rc::GlobalSurface straight = along({1.0, 2.03}, {2.0, 2.0}, rc::Material::kMirror);
  EXPECT_NEAR(evaluation::endError(straight, mirror), 0.03, 1e-12);
}
