#include "reflection_classifier/beam_directions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

namespace rc = reflection_classifier;

TEST(BeamDirections, UnitVectorsAtTheBeamAngles) {
  rc::BeamDirections directions;
  directions.update(-M_PI / 2, M_PI / 4, 5);
  ASSERT_EQ(directions.size(), 5u);
  EXPECT_NEAR(directions[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(directions[0].y(), -1.0, 1e-12);
  EXPECT_NEAR(directions[1].x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(directions[1].y(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(directions[2].x(), 1.0, 1e-12);
  EXPECT_NEAR(directions[4].y(), 1.0, 1e-12);
}

TEST(BeamDirections, FollowAChangedGeometry) {
  rc::BeamDirections directions;
  directions.update(0.0, 0.1, 3);
  directions.update(1.0, 0.1, 3);
  EXPECT_NEAR(directions[0].x(), std::cos(1.0), 1e-12);
  directions.update(1.0, 0.2, 4);
  ASSERT_EQ(directions.size(), 4u);
  EXPECT_NEAR(directions[3].y(), std::sin(1.6), 1e-12);
}

TEST(SharedDirections, OnePerThreadAndGeometry) {
  const rc::BeamDirections& first = rc::sharedDirections(0.0, 0.25, 10);
  EXPECT_NEAR(first[4].x(), std::cos(1.0), 1e-12);
  // Another thread's table is its own: this thread's stays as it was.
  std::thread other(
      [] { EXPECT_NEAR(rc::sharedDirections(0.5, 0.25, 10)[0].x(), std::cos(0.5), 1e-12); });
  other.join();
  EXPECT_NEAR(first[4].x(), std::cos(1.0), 1e-12);
  const rc::BeamDirections& second = rc::sharedDirections(-1.0, 0.5, 3);
  EXPECT_NEAR(second[2].x(), 1.0, 1e-12);
}
