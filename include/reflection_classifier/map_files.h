// The TSD grid as an occupancy map (zero crossings occupied, the observed band in front free),
// and map_server's files (PGM + YAML) and a PNG picture of it. ROS-free (OpenCV and yaml-cpp
// in the .cpp).
#pragma once

#include <cstdint>
#include <string>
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
// map_server files: PREFIX.pgm and PREFIX.yaml (occupied 0, free 254, unknown 205); PREFIX.png
// as a picture. False with `error` when a file cannot be written.
bool saveMapFiles(const OccupancyMap& map, const std::string& prefix, std::string& error);
// Reads map_server files back (trinary interpretation).
bool loadMapFiles(const std::string& yaml_path, OccupancyMap& map, std::string& error);

}  // namespace reflection_classifier
