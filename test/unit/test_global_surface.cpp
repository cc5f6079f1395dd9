// Where a point lies relative to global surfaces: on one (band and ends), or behind one as the
// sensor sees it.
#include <gtest/gtest.h>

#include "reflection_classifier/global_surface.h"
#include "surface_along.h"

namespace rc = reflection_classifier;

namespace {

using rc::testing::along;

}  // namespace

TEST(GlobalSurface, OnASurfaceMeansWithinTheBandAndBetweenTheEnds) {
  const std::vector<rc::GlobalSurface> surfaces = {along({1, 0}, {3, 0})};
  EXPECT_TRUE(rc::onASurface({2, 0.04}, surfaces, 0.05));
  EXPECT_TRUE(rc::onASurface({1, -0.05}, surfaces, 0.05));
  EXPECT_FALSE(rc::onASurface({2, 0.06}, surfaces, 0.05));
  EXPECT_FALSE(rc::onASurface({0.98, 0}, surfaces, 0.05));
  EXPECT_FALSE(rc::onASurface({3.02, 0}, surfaces, 0.05));
  EXPECT_FALSE(rc::onASurface({2, 0}, {}, 0.05));
  EXPECT_TRUE(rc::onSurface({2, 0.04}, surfaces.front(), 0.05));
  EXPECT_FALSE(rc::onSurface({2, 0.06}, surfaces.front(), 0.05));
}

TEST(GlobalSurface, BehindMeansTheBeamCrossesASurfaceFirst) {
  const std::vector<rc::GlobalSurface> surfaces = {along({1, -1}, {1, 1})};
  const Eigen::Vector2d sensor(0, 0);
  EXPECT_TRUE(rc::behindASurface({3, 0.5}, sensor, surfaces, 0.05));
  // On the surface (within the band), in front of it, or past its end: not behind.
  EXPECT_FALSE(rc::behindASurface({1.04, 0}, sensor, surfaces, 0.05));
  EXPECT_FALSE(rc::behindASurface({0.5, 0}, sensor, surfaces, 0.05));
  EXPECT_FALSE(rc::behindASurface({3, 3.5}, sensor, surfaces, 0.05));
  // Seen from the far side the surface lies behind the point.
  EXPECT_FALSE(rc::behindASurface({3, 0.5}, {5, 0.5}, surfaces, 0.05));
}
