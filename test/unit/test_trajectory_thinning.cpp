// A long trajectory halves to every second pose, keeping its first and its span.
#include "reflection_classifier/trajectory_thinning.h"

#include <gtest/gtest.h>

#include <string>

namespace rc = reflection_classifier;

TEST(TrajectoryThinning, KeepsEveryPoseUpToTheLimit) {
  std::vector<int> poses;
  for (int i = 0; i < 4; ++i) rc::appendThinned(poses, i, 4);
  EXPECT_EQ(poses, (std::vector<int>{0, 1, 2, 3}));
}

TEST(TrajectoryThinning, PastTheLimitEverySecondPoseGoes) {
  std::vector<int> poses;
  for (int i = 0; i < 5; ++i) rc::appendThinned(poses, i, 4);
  EXPECT_EQ(poses, (std::vector<int>{0, 2, 4}));
  // It fills up again, at twice the spacing for the old part.
  rc::appendThinned(poses, 5, 4);
  rc::appendThinned(poses, 6, 4);
  EXPECT_EQ(poses, (std::vector<int>{0, 4, 6}));
}

TEST(TrajectoryThinning, AnHourAt40HzStaysWithinTheLimit) {
  std::vector<int> poses;
  for (int i = 0; i < 144000; ++i) rc::appendThinned(poses, i, 20000);
  EXPECT_LE(poses.size(), 20000u);
  EXPECT_GT(poses.size(), 10000u);
  EXPECT_EQ(poses.front(), 0);
  EXPECT_EQ(poses.back(), 143999);  // thinned at an odd count, the newest always stays
}

TEST(TrajectoryThinning, PosesWithStringsSurviveThinning) {
  // A pose message carries its frame as a string: thinning must not empty the first one.
  std::vector<std::string> poses;
  for (int i = 0; i < 3; ++i) rc::appendThinned(poses, "map" + std::to_string(i), 2);
  EXPECT_EQ(poses, (std::vector<std::string>{"map0", "map2"}));
}
