// Surfaces of another robot merged into the own set: the same surface found twice is one (own
// id), a new one joins with an own id and keeps it when sent again, the verdict of more
// observations stands.
#include "reflection_classifier/surface_sharing.h"

#include <gtest/gtest.h>

namespace rc = reflection_classifier;

namespace {

rc::GlobalSurface surface(uint32_t id, rc::Material material, Eigen::Vector2d start,
                          Eigen::Vector2d end, int observations) {
  rc::GlobalSurface s;
  s.id = id;
  s.material = material;
  s.start = start;
  s.end = end;
  s.evidence.observations = observations;
  s.confidence = 0.8;
  return s;
}

}  // namespace

TEST(SurfaceSharing, ANewSurfaceJoinsAndKeepsItsOwnIdWhenSentAgain) {
  rc::SharedSurfaces shared;
  const rc::PostFilterOptions o;
  std::vector<rc::GlobalSurface> own = {surface(2, rc::Material::kGlass, {0, 0}, {0, 3}, 50)};
  own = shared.merge("robot1", {surface(7, rc::Material::kMirror, {8, 12}, {12, 12}, 300)}, own, o);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_EQ(own[1].id, 3u);  // the next of the own numbering, not robot1's 7
  EXPECT_EQ(own[1].material, rc::Material::kMirror);
  // robot1 refines it: still one surface, id 3, grown to the new end.
  own = shared.merge("robot1", {surface(7, rc::Material::kMirror, {8, 12}, {13, 12}, 400)}, own, o);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_EQ(own[1].id, 3u);
  EXPECT_NEAR(own[1].end.x(), 13.0, 1e-9);
  EXPECT_EQ(own[1].evidence.observations, 400);
}

TEST(SurfaceSharing, TheSameSurfaceFoundTwiceIsOne) {
  rc::SharedSurfaces shared;
  const rc::PostFilterOptions o;
  // Own: the mirror's first half, not typed yet, and a glass pane seen often.
  std::vector<rc::GlobalSurface> own = {
      surface(4, rc::Material::kUnknown, {8.02, 12.01}, {10.5, 12.0}, 3),
      surface(5, rc::Material::kGlass, {4, 4}, {7, 4}, 200)};
  own = shared.merge(
      "robot2",
      {surface(1, rc::Material::kMirror, {9.0, 12.0}, {13.0, 11.99}, 120),
       surface(2, rc::Material::kMirror, {4.01, 4.0}, {6.9, 4.01}, 20)},  // taken for a mirror
      own, o);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_EQ(own[0].id, 4u);
  EXPECT_EQ(own[0].material, rc::Material::kMirror);  // theirs rests on more observations
  EXPECT_NEAR(own[0].start.x(), 8.02, 1e-9);
  EXPECT_NEAR(own[0].end.x(), 13.0, 0.01);  // grown to cover both
  EXPECT_EQ(own[1].id, 5u);
  EXPECT_EQ(own[1].material, rc::Material::kGlass);  // 200 own observations against 20
}
