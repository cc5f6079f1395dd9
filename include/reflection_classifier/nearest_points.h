// Exact nearest-neighbour queries within a bounded distance over a fixed 2D point set, by a
// dense grid of cells. ROS-free and without PCL.
//
// The reflected-points test asks hundreds of thousands of single-point questions per
// classification run ("is there a real return within 10 cm of this mirrored point?").
// FLANN answers each through an OpenMP region and a few allocations, which cost far more than
// the search; these cells answer with one contiguous range of points per row.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace reflection_classifier {

class NearestPoints {
 public:
  // `cell` is the grid's cell size in m; a point set spread over so large an area that the grid
  // would pass kMaxCells takes larger cells (still exact, only slower).
  NearestPoints(const std::vector<Eigen::Vector2f>& points, float cell);

  struct Hit {
    int index = -1;  // into the points given, -1 when none lies within the distance
    float squared_distance = 0;
  };
  // The nearest point within `max_distance` of `p` (ties: the lower index).
  Hit nearest(const Eigen::Vector2f& p, float max_distance) const;
  size_t size() const { return points_.size(); }

  static constexpr int64_t kMaxCells = int64_t{1} << 22;

 private:
  float cell_;
  Eigen::Vector2f origin_ = Eigen::Vector2f::Zero();
  int64_t columns_ = 0, rows_ = 0;
  std::vector<uint32_t> first_;          // per cell (row-major), plus one: start into order_
  std::vector<Eigen::Vector2f> points_;  // sorted by cell
  std::vector<int> order_;               // original index of points_[i]
};

}  // namespace reflection_classifier
