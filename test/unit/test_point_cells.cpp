// Point cells: thinning to centroids, density around a point, keys of far points.
#include <gtest/gtest.h>

#include <limits>

#include "reflection_classifier/point_cells.h"

namespace rc = reflection_classifier;

namespace {

// Bit for bit: the same sums in the same order give the same centroids.
void expectSamePoints(const std::vector<Eigen::Vector2d>& a,
                      const std::vector<Eigen::Vector2d>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x(), b[i].x());
    EXPECT_EQ(a[i].y(), b[i].y());
  }
}

}  // namespace

TEST(PointCells, ThinKeepsOneCentroidPerCell) {
  const std::vector<Eigen::Vector2d> points = {{0.01, 0.01}, {0.03, 0.03}, {0.51, 0.01}};
  const std::vector<Eigen::Vector2d> thinned = rc::thin(points, 0.1);
  ASSERT_EQ(thinned.size(), 2u);
  EXPECT_NEAR(thinned[0].x(), 0.02, 1e-12);
  EXPECT_NEAR(thinned[1].x(), 0.51, 1e-12);
}

TEST(PointCells, TwoSetsThinAsTheirConcatenation) {
  const std::vector<Eigen::Vector2d> first = {{0.01, 0.01}, {0.51, 0.01}, {0.333, 0.777}};
  const std::vector<Eigen::Vector2d> second = {{0.07, 0.03}, {2.0, 2.0}, {0.301, 0.71}};
  std::vector<Eigen::Vector2d> both = first;
  both.insert(both.end(), second.begin(), second.end());
  const std::vector<Eigen::Vector2d> joined = rc::thin(first, second, 0.1);
  const std::vector<Eigen::Vector2d> expected = rc::thin(both, 0.1);
  ASSERT_EQ(joined.size(), 4u);
  expectSamePoints(joined, expected);
  EXPECT_NEAR(joined[0].x(), 0.04, 1e-12);  // a cell with a point of each set
}

TEST(PointCells, CentroidsAddedOneByOneAreThinnedPoints) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 500; ++i) points.emplace_back(0.013 * i, std::sin(0.1 * i));
  rc::CellCentroids centroids(0.05);
  for (const Eigen::Vector2d& p : points) centroids.add(p);
  const std::vector<Eigen::Vector2d> added = centroids.centroids();
  const std::vector<Eigen::Vector2d> thinned = rc::thin(points, 0.05);
  ASSERT_GT(thinned.size(), 100u);
  expectSamePoints(added, thinned);
}

TEST(PointCells, ACellKeepsTheCentroidOfWhatWasAddedToIt) {
  // Two sensors saw the same 5 cm cell, a third another one.
  rc::CellCentroids sensors(0.05);
  sensors.add({1.01, 2.01}, {0.0, 0.0});
  sensors.add({1.04, 2.03}, {4.0, 2.0});
  sensors.add({1.31, 2.01}, {-3.0, 1.0});
  Eigen::Vector2d centroid;
  ASSERT_TRUE(sensors.centroidAt({1.02, 2.02}, centroid));
  EXPECT_NEAR(centroid.x(), 2.0, 1e-12);
  EXPECT_NEAR(centroid.y(), 1.0, 1e-12);
  ASSERT_TRUE(sensors.centroidAt({1.33, 2.04}, centroid));
  EXPECT_NEAR(centroid.x(), -3.0, 1e-12);
  EXPECT_FALSE(sensors.centroidAt({1.11, 2.01}, centroid));
}

TEST(PointCells, DensityCountsTheNeighbouringCells) {
  std::vector<Eigen::Vector2d> points(12, Eigen::Vector2d(1.02, 1.02));
  points.emplace_back(5.0, 5.0);
  const rc::PointDensity density(points, 0.05);
  EXPECT_EQ(density.around({1.06, 1.02}), 12);  // the next cell
  EXPECT_EQ(density.around({1.2, 1.2}), 0);
  EXPECT_EQ(density.around({5.0, 5.0}), 1);
  EXPECT_EQ(density.aroundWithSecond({5.0, 5.0}), 1);
  // A second set counts only where asked for.
  const rc::PointDensity with_second(points, 0.05, {{5.01, 5.0}, {5.02, 5.0}, {7.0, 7.0}});
  EXPECT_EQ(with_second.around({5.0, 5.0}), 1);
  EXPECT_EQ(with_second.aroundWithSecond({5.0, 5.0}), 3);
  EXPECT_EQ(with_second.aroundWithSecond({7.0, 7.0}), 1);
  EXPECT_EQ(with_second.aroundWithSecond({1.06, 1.02}), 12);
}

TEST(PointCells, FarAndNonFinitePointsKeyWithoutOverflow) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rc::cellKey({1e30, 0}, 0.05), rc::cellKey({1e31, 0}, 0.05));
  EXPECT_NE(rc::cellKey({1.0, 0}, 0.05), rc::cellKey({2.0, 0}, 0.05));
  rc::cellKey({inf, -inf}, 0.05);  // defined: UBSan checks it in the sanitizer build
  rc::cellKey({std::numeric_limits<double>::quiet_NaN(), 0}, 0.05);
}
