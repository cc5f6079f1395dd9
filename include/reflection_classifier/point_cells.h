// Points binned into square cells: thinning to one point per cell, and counts around a
// position. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reflection_classifier/cell_table.h"

namespace reflection_classifier {

// Key of the cell of `p`; cells of one key are `cell` wide.
uint64_t cellKey(const Eigen::Vector2d& p, double cell);

// Points thinned to the centroid of each occupied cell, sorted (deterministic across
// platforms).
std::vector<Eigen::Vector2d> thin(const std::vector<Eigen::Vector2d>& points, double cell);
// The points of both sets thinned together, as if `second` followed `first` in one set, without
// the copy of both that such a set would take.
std::vector<Eigen::Vector2d> thin(const std::vector<Eigen::Vector2d>& first,
                                  const std::vector<Eigen::Vector2d>& second, double cell);

// thin() point by point, without a vector of all points: a layer of a 10 000-scan history holds
// ten million returns, 160 MB as points. Centroids of the points added in that order.
class CellCentroids {
 public:
  // `expected_points`: how many will be added, if known (sizes the table once).
  explicit CellCentroids(double cell, size_t expected_points = 0);
  void add(const Eigen::Vector2d& p) { add(p, p); }
  // Adds `value` to the cell of `at`: the centroid of what belongs to a place, such as the
  // sensors that saw it.
  void add(const Eigen::Vector2d& at, const Eigen::Vector2d& value) {
    Cell& c = cells_[cellKey(at, cell_)];
    c.sum += value;
    ++c.count;
  }
  // One per occupied cell, sorted as thin()'s.
  std::vector<Eigen::Vector2d> centroids() const;
  // The centroid of the cell of `p`; false when nothing was added there.
  bool centroidAt(const Eigen::Vector2d& p, Eigen::Vector2d& centroid) const;

 private:
  struct Cell {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
  };
  double cell_;
  CellTable<Cell> cells_;
};

// How many points fell into the 3 x 3 cells around a position: tells a surface seen again and
// again from a few stray returns. A second set (the returns seen behind a surface) counts only
// where asked for.
class PointDensity {
 public:
  PointDensity(const std::vector<Eigen::Vector2d>& points, double cell,
               const std::vector<Eigen::Vector2d>& second = {});
  int around(const Eigen::Vector2d& p) const;
  // around() with the second set's points.
  int aroundWithSecond(const Eigen::Vector2d& p) const;

 private:
  int sumAround(const CellTable<int>& counts, const Eigen::Vector2d& p) const;
  double cell_;
  CellTable<int> counts_, second_counts_;
};

}  // namespace reflection_classifier
