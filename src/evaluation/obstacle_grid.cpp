#include "reflection_classifier/evaluation/obstacle_grid.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace reflection_classifier {
namespace evaluation {

ObstacleGrid::ObstacleGrid(double resolution, const Eigen::Vector2d& min,
                           const Eigen::Vector2d& max)
    : resolution_(resolution),
      min_(min),
      width_(static_cast<int>(std::ceil((max.x() - min.x()) / resolution))),
      height_(static_cast<int>(std::ceil((max.y() - min.y()) / resolution))),
      cells_(static_cast<size_t>(width_) * height_, 0) {}

bool ObstacleGrid::cellOf(const Eigen::Vector2d& p, int& x, int& y) const {
  x = static_cast<int>(std::floor((p.x() - min_.x()) / resolution_));
  y = static_cast<int>(std::floor((p.y() - min_.y()) / resolution_));
  return x >= 0 && y >= 0 && x < width_ && y < height_;
}

// Bresenham's line, both end cells included, as costmap_2d's raytraceLine walks it: one cell
// per step along the major axis, so a cell the line only grazes at a corner stays as it is.
void ObstacleGrid::clearLine(int x0, int y0, int x1, int y1) {
  const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
  const int sx = x1 > x0 ? 1 : -1, sy = y1 > y0 ? 1 : -1;
  const bool x_major = dx >= dy;
  const int steps = x_major ? dx : dy;
  int error = 0, x = x0, y = y0;
  for (int i = 0; i <= steps; ++i) {
    if (x >= 0 && y >= 0 && x < width_ && y < height_)
      cells_[static_cast<size_t>(y) * width_ + x] &= ~kOccupied;
    if (x_major) {
      x += sx;
      error += dy;
      if (2 * error >= dx) y += sy, error -= dx;
    } else {
      y += sy;
      error += dx;
      if (2 * error >= dy) x += sx, error -= dy;
    }
  }
}

void ObstacleGrid::addScan(const Pose2D& sensor, double angle_min, double angle_increment,
                           const std::vector<float>& ranges, double range_min, double range_max,
                           const ObstacleRanges& limits) {
  // costmap_2d's inf_is_valid turns +inf into range_max less a tenth of a millimetre, so that
  // laser_geometry keeps it; NaN, -inf and whatever lies outside the limits it drops.
  constexpr double kEpsilon = 1e-4;
  const Eigen::Vector2d origin = sensor.translation();
  int ox, oy;
  cellOf(origin, ox, oy);
  std::vector<Eigen::Vector2d> marks;
  for (size_t i = 0; i < ranges.size(); ++i) {
    double r = ranges[i];
    if (r == std::numeric_limits<double>::infinity()) r = range_max - kEpsilon;
    if (!(r >= range_min && r < range_max)) continue;
    const double angle = sensor.yaw + angle_min + angle_increment * i;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    int x, y;
    cellOf(origin + std::min(r, limits.raytrace_range) * direction, x, y);
    clearLine(ox, oy, x, y);
    if (r < limits.obstacle_range) marks.push_back(origin + r * direction);
  }
  // All clearing first, then all marking, as the obstacle layer updates: a beam never clears
  // what its neighbour in the same scan marks.
  for (const Eigen::Vector2d& p : marks) {
    int x, y;
    if (cellOf(p, x, y)) cells_[static_cast<size_t>(y) * width_ + x] = kOccupied | kMarked;
  }
}

bool ObstacleGrid::occupied(const Eigen::Vector2d& p) const {
  int x, y;
  return cellOf(p, x, y) && (cells_[static_cast<size_t>(y) * width_ + x] & kOccupied);
}

bool ObstacleGrid::occupiedNear(const Eigen::Vector2d& p, int cells) const {
  // Neighbours by index: p + resolution may round into p's own cell on a cell boundary.
  int cx, cy;
  cellOf(p, cx, cy);
  for (int y = cy - cells; y <= cy + cells; ++y)
    for (int x = cx - cells; x <= cx + cells; ++x)
      if (x >= 0 && y >= 0 && x < width_ && y < height_ &&
          (cells_[static_cast<size_t>(y) * width_ + x] & kOccupied))
        return true;
  return false;
}

std::vector<Eigen::Vector2d> ObstacleGrid::cellsWith(uint8_t bit) const {
  std::vector<Eigen::Vector2d> centres;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      if (cells_[static_cast<size_t>(y) * width_ + x] & bit)
        centres.emplace_back(min_.x() + (x + 0.5) * resolution_,
                             min_.y() + (y + 0.5) * resolution_);
  return centres;
}

std::vector<Eigen::Vector2d> ObstacleGrid::occupiedCells() const { return cellsWith(kOccupied); }
std::vector<Eigen::Vector2d> ObstacleGrid::markedCells() const { return cellsWith(kMarked); }

}  // namespace evaluation
}  // namespace reflection_classifier
