// RANSAC lines: two walls at right angles come out as two lines with their points, the same on
// every run; runs split at gaps and short runs dropped.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reflection_classifier/ransac_lines.h"

namespace rc = reflection_classifier;

namespace {

std::vector<Eigen::Vector2d> twoWalls() {
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 100; ++i) points.emplace_back(0.02 * i, 2.0 + noise(random));  // y = 2
  for (int i = 0; i < 60; ++i) points.emplace_back(3.0 + noise(random), 0.03 * i);   // x = 3
  points.emplace_back(10.0, -5.0);                                                   // an outlier
  return points;
}

}  // namespace

TEST(RansacLines, TwoWallsAreTwoLines) {
  const std::vector<Eigen::Vector2d> points = twoWalls();
  rc::RansacLines lines(points, {0.03, 100, 20});
  rc::LineGroup first, second, third;
  ASSERT_TRUE(lines.next(first));
  ASSERT_TRUE(lines.next(second));
  EXPECT_FALSE(lines.next(third));
  EXPECT_EQ(first.along.size(), 100u);
  EXPECT_NEAR(std::abs(first.fit.normal.y()), 1.0, 1e-3);
  EXPECT_NEAR(first.fit.offset, 2.0, 0.01);
  EXPECT_EQ(second.along.size(), 60u);
  EXPECT_NEAR(second.fit.offset, 3.0, 0.01);
  for (size_t i = 1; i < first.along.size(); ++i)
    EXPECT_LE(first.along[i - 1].first, first.along[i].first);
  // Deterministic: the same points give the same first line.
  rc::RansacLines again(points, {0.03, 100, 20});
  rc::LineGroup repeat;
  ASSERT_TRUE(again.next(repeat));
  EXPECT_EQ(repeat.along, first.along);
}

TEST(RansacLines, SplitRunsAtGapsAndDropsShortOnes) {
  std::vector<std::pair<double, int>> along;
  for (int i = 0; i < 30; ++i) along.emplace_back(0.01 * i, i);
  for (int i = 0; i < 5; ++i) along.emplace_back(1.0 + 0.01 * i, 30 + i);
  for (int i = 0; i < 25; ++i) along.emplace_back(2.0 + 0.01 * i, 35 + i);
  const auto runs = rc::splitRuns(
      along, 10, [&](size_t i) { return along[i].first - along[i - 1].first > 0.25; });
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].size(), 30u);
  EXPECT_EQ(runs[1].size(), 25u);
  EXPECT_EQ(runs[1].front(), 35);
}

// Scored on a sample of a crowded set, the same walls come out whole: the sample picks the
// line, every remaining point within the threshold joins it, and a line that the sample
// overrates but the full set does not hold ends the search.
TEST(RansacLines, ScoredOnASampleTheWallsComeOutWhole) {
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::uniform_real_distribution<double> anywhere(-5.0, 5.0);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 600; ++i) points.emplace_back(0.005 * i, 2.0 + noise(random));  // y = 2
  for (int i = 0; i < 400; ++i) points.emplace_back(3.5 + noise(random), 0.003 * i);  // x = 3.5
  for (int i = 0; i < 100; ++i) points.emplace_back(anywhere(random), anywhere(random));
  rc::RansacLines lines(points, {0.03, 100, 20, 128});
  rc::LineGroup first, second, third;
  ASSERT_TRUE(lines.next(first));
  ASSERT_TRUE(lines.next(second));
  EXPECT_FALSE(lines.next(third));
  EXPECT_NEAR(first.fit.offset, 2.0, 0.01);
  EXPECT_GE(first.along.size(), 600u);  // and the scattered points that fall within 3 cm
  EXPECT_LE(first.along.size(), 610u);
  EXPECT_NEAR(second.fit.offset, 3.5, 0.01);
  EXPECT_GE(second.along.size(), 400u);
  EXPECT_LE(second.along.size(), 410u);
}
