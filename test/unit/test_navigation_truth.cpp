// Scoring a navigation scan against an emulated world: which ranges are phantoms behind a mirror
// the post-filter knew, and which beams a surface cut short in open space.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reflection_classifier/evaluation/navigation_truth.h"

namespace rc = reflection_classifier;
namespace evaluation = reflection_classifier::evaluation;

namespace {

// A wall ahead at y = 4, a mirror above the sensor and a pane on the way to the wall.
const rc::emulator::World kWorld = rc::emulator::parseWorld(
    "segments:\n"
    "  - {from: [-10, 4], to: [10, 4], material: wall}\n"
    "  - {from: [-1, 2], to: [1, 2], material: mirror}\n"
    "  - {from: [0.5, 1], to: [2.5, 1], material: glass}\n"
    "trajectory: {waypoints: [[0, 0]]}\n",
    "navigation.yaml");

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kTolerance = 0.1;

// One beam from the origin at `angle`: its navigation range and its range without surfaces.
evaluation::NavigationScore scoreBeam(double angle, float range, float unshortened,
                                      const std::vector<rc::GlobalSurface>& known = {}) {
  evaluation::NavigationScore score;
  evaluation::scoreNavigationScan(kWorld, rc::Pose2D(), angle, 0.0, {range}, {unshortened}, known,
                                  kTolerance, score);
  return score;
}

rc::GlobalSurface knownMirror() {
  rc::GlobalSurface mirror;
  mirror.start = {-1.0, 2.0};
  mirror.end = {1.0, 2.0};
  mirror.material = rc::Material::kMirror;
  return mirror;
}

// Towards (5, 4) on the wall: 6.40 m away, through the pane 1.60 m away.
const double kToWall = std::atan2(4.0, 5.0);
const float kWallRange = static_cast<float>(std::hypot(5.0, 4.0));

}  // namespace

TEST(NavigationTruth, APhantomBehindAKnownMirrorIsTheScansOwn) {
  const auto unknown = scoreBeam(M_PI / 2, 3.0f, 3.0f);
  EXPECT_EQ(unknown.behind_specular.hits, 1u);
  EXPECT_EQ(unknown.behind_known_specular, 0u);  // the post-filter did not know the mirror yet
  const auto known = scoreBeam(M_PI / 2, 3.0f, 3.0f, {knownMirror()});
  EXPECT_EQ(known.behind_specular.hits, 1u);
  EXPECT_EQ(known.behind_known_specular, 1u);
  // Stopped at the mirror: no phantom at all.
  EXPECT_EQ(scoreBeam(M_PI / 2, 2.0f, 3.0f, {knownMirror()}).behind_specular.hits, 0u);
}

TEST(NavigationTruth, OnlyARangeShortOfTheWorldIsAnObstacleInOpenSpace) {
  // A drop-out given the range of the wall it missed.
  const auto at_wall = scoreBeam(kToWall, kWallRange, kInf);
  EXPECT_EQ(at_wall.shortened_off_surface, 1u);
  EXPECT_EQ(at_wall.shortened_into_open, 0u);
  // One given a range beyond the wall.
  const auto beyond = scoreBeam(kToWall, kWallRange + 1.5f, kInf);
  EXPECT_EQ(beyond.shortened_off_surface, 1u);
  EXPECT_EQ(beyond.shortened_into_open, 0u);
  // Cut between the pane and the wall: the pane lets the beam on, so this is open space.
  const auto open = scoreBeam(kToWall, 3.0f, kWallRange);
  EXPECT_EQ(open.shortened_off_surface, 1u);
  EXPECT_EQ(open.shortened_into_open, 1u);
  // Stopped at the pane: on a glass segment, not off every surface.
  const auto at_pane = scoreBeam(kToWall, 1.6f, kWallRange);
  EXPECT_EQ(at_pane.shortened, 1u);
  EXPECT_EQ(at_pane.shortened_off_surface, 0u);
}
