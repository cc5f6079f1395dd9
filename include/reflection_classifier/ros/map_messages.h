// The mapper's map as ROS messages: the occupancy grid (map, static_map) and the TSD field as a
// mono8 image of the same cells (tsd).
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/Image.h>

#include <string>

#include "reflection_classifier/occupancy_map.h"

namespace reflection_classifier {

nav_msgs::OccupancyGrid toOccupancyGridMsg(const OccupancyMap& map, const std::string& frame_id,
                                           const ros::Time& stamp);

// The field over the cells of `info` (row 0 of the image at the top, as images go): unobserved
// cells black, the band from dark (behind a surface) through grey (on it) to bright (in front).
sensor_msgs::Image tsdImage(const TsdGrid& grid, const nav_msgs::MapMetaData& info,
                            const std_msgs::Header& header);

}  // namespace reflection_classifier
