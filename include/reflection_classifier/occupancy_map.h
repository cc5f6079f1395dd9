// The TSD grid as an occupancy map: zero crossings occupied, the observed band in front free.
// ROS-free.
#pragma once

#include <cstdint>
#include <vector>

#include "reflection_classifier/tsd_grid.h"

namespace reflection_classifier {

// Occupancy (-1 unknown, 0 free, 100 occupied) row-major from the origin cell.
struct OccupancyMap {
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0;
  int width = 0, height = 0;
  std::vector<int8_t> cells;
};
OccupancyMap toOccupancy(const TsdGrid& grid);

}  // namespace reflection_classifier
