#include "reflection_classifier/point_cells.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reflection_classifier {

namespace {

// Cell index along one axis, clamped so that a coordinate far beyond any building lands in an
// edge cell instead of overflowing the cast; NaN lands in cell 0.
int64_t cellIndex(double coordinate, double cell) {
  constexpr double kLimit = 1e9;
  const double f = std::floor(coordinate / cell);
  return std::isnan(f) ? 0 : static_cast<int64_t>(std::clamp(f, -kLimit, kLimit));
}

uint64_t keyOf(int64_t x, int64_t y) {
  return (static_cast<uint64_t>(x) << 32) ^ (static_cast<uint64_t>(y) & 0xFFFFFFFFu);
}

}  // namespace

uint64_t cellKey(const Eigen::Vector2d& p, double cell) {
  return keyOf(cellIndex(p.x(), cell), cellIndex(p.y(), cell));
}

std::vector<Eigen::Vector2d> thin(const std::vector<Eigen::Vector2d>& points, double cell) {
  return thin(points, {}, cell);
}

std::vector<Eigen::Vector2d> thin(const std::vector<Eigen::Vector2d>& first,
                                  const std::vector<Eigen::Vector2d>& second, double cell) {
  CellCentroids cells(cell, first.size() + second.size());
  for (const auto* points : {&first, &second})
    for (const Eigen::Vector2d& p : *points) cells.add(p);
  return cells.centroids();
}

// Sized for far fewer cells than points: thinned points fall many to a cell, and the table
// grows when they do not.
CellCentroids::CellCentroids(double cell, size_t expected_points)
    : cell_(cell), cells_(expected_points / 64) {}

std::vector<Eigen::Vector2d> CellCentroids::centroids() const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(cells_.size());
  cells_.forEach([&](uint64_t, const Cell& c) { out.push_back(c.sum / c.count); });
  // Cells come out in hash order; sort so that runs are deterministic across platforms.
  std::sort(out.begin(), out.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  return out;
}

bool CellCentroids::centroidAt(const Eigen::Vector2d& p, Eigen::Vector2d& centroid) const {
  const Cell* c = cells_.find(cellKey(p, cell_));
  if (!c) return false;
  centroid = c->sum / c->count;
  return true;
}

PointDensity::PointDensity(const std::vector<Eigen::Vector2d>& points, double cell,
                           const std::vector<Eigen::Vector2d>& second)
    : cell_(cell), counts_(points.size() / 64), second_counts_(second.size() / 64) {
  for (const Eigen::Vector2d& p : points) ++counts_[cellKey(p, cell_)];
  for (const Eigen::Vector2d& p : second) ++second_counts_[cellKey(p, cell_)];
}

int PointDensity::around(const Eigen::Vector2d& p) const { return sumAround(counts_, p); }

int PointDensity::aroundWithSecond(const Eigen::Vector2d& p) const {
  return sumAround(counts_, p) + sumAround(second_counts_, p);
}

int PointDensity::sumAround(const CellTable<int>& counts, const Eigen::Vector2d& p) const {
  if (counts.empty()) return 0;
  // By cell index: probing at p +- one cell counted a cell twice where p lies on a border.
  const int64_t x = cellIndex(p.x(), cell_), y = cellIndex(p.y(), cell_);
  int sum = 0;
  for (int64_t dx = -1; dx <= 1; ++dx)
    for (int64_t dy = -1; dy <= 1; ++dy) {
      if (const int* count = counts.find(keyOf(x + dx, y + dy))) sum += *count;
    }
  return sum;
}

}  // namespace reflection_classifier
