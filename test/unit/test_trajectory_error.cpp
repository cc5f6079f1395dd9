// The trajectory error: RMS and largest of the position errors in the plane, the heading aside.
#include "reflection_classifier/evaluation/trajectory_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rc = reflection_classifier;

TEST(TrajectoryError, RmsAndLargestOfThePositionErrors) {
  rc::evaluation::TrajectoryError error;
  EXPECT_EQ(error.rms(), 0.0);
  EXPECT_EQ(error.poses(), 0u);
  EXPECT_DOUBLE_EQ(error.add({3.0, 4.0, 1.0}, {0.0, 0.0, 0.0}), 5.0);
  EXPECT_DOUBLE_EQ(error.add({1.0, 1.0, 0.0}, {1.0, 1.0, 2.0}), 0.0);
  EXPECT_EQ(error.poses(), 2u);
  EXPECT_DOUBLE_EQ(error.rms(), std::sqrt(25.0 / 2.0));
  EXPECT_DOUBLE_EQ(error.largest(), 5.0);
}
