#include <gtest/gtest.h>

#include <Eigen/Core>
#include <map>
#include <random>

#include "reflection_classifier/cell_table.h"
#include "reflection_classifier/point_cells.h"

namespace rc = reflection_classifier;

TEST(CellTable, HoldsWhatAMapHoldsThroughGrowth) {
  // Keys of neighbouring cells and of cells far apart, negative indices included, as cellKey
  // makes them; the table starts at its smallest and grows many times.
  rc::CellTable<int> table;
  std::map<uint64_t, int> expected;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-50.0, 50.0);
  for (int i = 0; i < 200000; ++i) {
    const Eigen::Vector2d p(coordinate(random), coordinate(random) * (i % 2 ? 1.0 : 0.01));
    const uint64_t key = rc::cellKey(p, 0.05);
    ++table[key];
    ++expected[key];
  }
  EXPECT_EQ(table.size(), expected.size());
  for (const auto& [key, count] : expected) {
    const int* found = table.find(key);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(*found, count);
  }
  size_t visited = 0;
  long total = 0;
  table.forEach([&](uint64_t key, int count) {
    ++visited;
    total += count;
    EXPECT_EQ(expected.at(key), count);
  });
  EXPECT_EQ(visited, expected.size());
  EXPECT_EQ(total, 200000);
}

TEST(CellTable, FindsNothingThatWasNotInserted) {
  rc::CellTable<int> table(10);
  EXPECT_TRUE(table.empty());
  EXPECT_EQ(table.find(rc::cellKey({0.0, 0.0}, 0.05)), nullptr);
  table[rc::cellKey({0.0, 0.0}, 0.05)] = 3;
  EXPECT_EQ(*table.find(rc::cellKey({0.01, 0.01}, 0.05)), 3);
  EXPECT_EQ(table.find(rc::cellKey({0.06, 0.0}, 0.05)), nullptr);
  EXPECT_EQ(table.find(rc::cellKey({-0.01, 0.0}, 0.05)), nullptr);
  // The cell at index (-1, -1) has the all-ones key.
  table[rc::cellKey({-0.01, -0.01}, 0.05)] = 5;
  EXPECT_EQ(*table.find(~uint64_t{0}), 5);
  EXPECT_EQ(table.size(), 2u);
}
