// An occupancy grid built from LaserScans the way costmap_2d's obstacle layer builds one with
// inf_is_valid: per scan every beam first clears the cells it passes (its end cell included,
// +inf up to the raytrace range), then the ends within the obstacle range are marked; NaN beams
// do neither. What a navigation stack would make of a scan, to test the scan against a world.
// ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {
namespace evaluation {

struct ObstacleRanges {
  double obstacle_range = 20.0;  // m, ends farther than this are not marked
  double raytrace_range = 20.0;  // m, no cell farther than this is cleared
};

class ObstacleGrid {
 public:
  // Cells of `resolution` m covering [min, max]; beams leaving it are clipped.
  ObstacleGrid(double resolution, const Eigen::Vector2d& min, const Eigen::Vector2d& max);

  // One scan from the sensor at `sensor` (in the grid's frame), REP-117 ranges.
  void addScan(const Pose2D& sensor, double angle_min, double angle_increment,
               const std::vector<float>& ranges, double range_min, double range_max,
               const ObstacleRanges& limits);

  bool occupied(const Eigen::Vector2d& p) const;
  // Whether a cell within `cells` cells of p's (a square) is occupied.
  bool occupiedNear(const Eigen::Vector2d& p, int cells) const;
  // Centres of the occupied cells, and of those ever marked (cleared again or not).
  std::vector<Eigen::Vector2d> occupiedCells() const;
  std::vector<Eigen::Vector2d> markedCells() const;
  double resolution() const { return resolution_; }

 private:
  static constexpr uint8_t kOccupied = 1, kMarked = 2;
  bool cellOf(const Eigen::Vector2d& p, int& x, int& y) const;
  std::vector<Eigen::Vector2d> cellsWith(uint8_t bit) const;
  void clearLine(int x0, int y0, int x1, int y1);

  double resolution_;
  Eigen::Vector2d min_;
  int width_, height_;
  std::vector<uint8_t> cells_;  // bit 0 occupied, bit 1 marked once
};

}  // namespace evaluation
}  // namespace reflection_classifier
