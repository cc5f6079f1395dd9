// map_server's files (PGM + YAML) and a PNG picture of an occupancy map. ROS-free (OpenCV and
// yaml-cpp in the .cpp).
#pragma once

#include <string>

#include "reflection_classifier/occupancy_map.h"

namespace reflection_classifier {

// map_server files: PREFIX.pgm and PREFIX.yaml (occupied 0, free 254, unknown 205); PREFIX.png
// as a picture. False with `error` when a file cannot be written.
bool saveMapFiles(const OccupancyMap& map, const std::string& prefix, std::string& error);
// Reads map_server files back (trinary interpretation).
bool loadMapFiles(const std::string& yaml_path, OccupancyMap& map, std::string& error);

}  // namespace reflection_classifier
