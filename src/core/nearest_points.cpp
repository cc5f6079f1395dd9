#include "reflection_classifier/nearest_points.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace reflection_classifier {

NearestPoints::NearestPoints(const std::vector<Eigen::Vector2f>& points, float cell) : cell_(cell) {
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(0.0f), hi = lo;
  bool any = false;
  for (const Eigen::Vector2f& p : points) {
    if (!p.allFinite()) continue;
    lo = any ? lo.cwiseMin(p) : p;
    hi = any ? hi.cwiseMax(p) : p;
    any = true;
  }
  if (!any) return;
  // Columns and rows counted in double: a set 1e9 m long but 1 mm wide has a small area and
  // more columns than any grid can hold.
  const auto cells = [&](float size) {
    return (std::floor((static_cast<double>(hi.x()) - lo.x()) / size) + 1.0) *
           (std::floor((static_cast<double>(hi.y()) - lo.y()) / size) + 1.0);
  };
  if (!(cell_ > 0.0f)) cell_ = 0.1f;
  while (cells(cell_) > static_cast<double>(kMaxCells)) cell_ *= 2.0f;
  origin_ = lo;
  columns_ = static_cast<int64_t>((hi.x() - lo.x()) / cell_) + 1;
  rows_ = static_cast<int64_t>((hi.y() - lo.y()) / cell_) + 1;
  std::vector<int64_t> cell_of(points.size(), -1);
  first_.assign(static_cast<size_t>(columns_ * rows_) + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const int64_t x =
        std::min<int64_t>(columns_ - 1, static_cast<int64_t>((points[i].x() - lo.x()) / cell_));
    const int64_t y =
        std::min<int64_t>(rows_ - 1, static_cast<int64_t>((points[i].y() - lo.y()) / cell_));
    cell_of[i] = y * columns_ + x;
    ++first_[static_cast<size_t>(cell_of[i]) + 1];
  }
  std::partial_sum(first_.begin(), first_.end(), first_.begin());
  points_.resize(first_.back());
  order_.resize(first_.back());
  std::vector<uint32_t> next(first_.begin(), first_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] < 0) continue;
    const uint32_t slot = next[static_cast<size_t>(cell_of[i])]++;
    points_[slot] = points[i];
    order_[slot] = static_cast<int>(i);
  }
}

NearestPoints::Hit NearestPoints::nearest(const Eigen::Vector2f& p, float max_distance) const {
  Hit hit;
  if (points_.empty() || !p.allFinite() || !(max_distance >= 0.0f)) return hit;
  const auto index = [&](float coordinate, float origin, int64_t count) {
    const double f = std::floor((static_cast<double>(coordinate) - origin) / cell_);
    return static_cast<int64_t>(std::clamp(f, -1.0, static_cast<double>(count)));
  };
  const int64_t x0 = std::max<int64_t>(0, index(p.x() - max_distance, origin_.x(), columns_));
  const int64_t x1 = std::min(columns_ - 1, index(p.x() + max_distance, origin_.x(), columns_));
  const int64_t y0 = std::max<int64_t>(0, index(p.y() - max_distance, origin_.y(), rows_));
  const int64_t y1 = std::min(rows_ - 1, index(p.y() + max_distance, origin_.y(), rows_));
  float best = max_distance * max_distance;
  for (int64_t y = y0; y <= y1; ++y) {
    // The cells x0..x1 of one row hold one contiguous range of points.
    const uint32_t begin = first_[static_cast<size_t>(y * columns_ + x0)];
    const uint32_t end = first_[static_cast<size_t>(y * columns_ + x1 + 1)];
    for (uint32_t k = begin; k < end; ++k) {
      const float d = (points_[k] - p).squaredNorm();
      if (d < best || (d == best && (hit.index < 0 || order_[k] < hit.index))) {
        best = d;
        hit.index = order_[k];
        hit.squared_distance = d;
      }
    }
  }
  return hit;
}

}  // namespace reflection_classifier
