#include "reflection_classifier/ros/map_messages.h"

#include <cmath>

namespace reflection_classifier {

nav_msgs::OccupancyGrid toOccupancyGridMsg(const OccupancyMap& map, const std::string& frame_id,
                                           const ros::Time& stamp) {
  nav_msgs::OccupancyGrid grid;
  grid.header.stamp = stamp;
  grid.header.frame_id = frame_id;
  grid.info.map_load_time = stamp;
  grid.info.resolution = static_cast<float>(map.resolution);
  grid.info.width = map.width;
  grid.info.height = map.height;
  grid.info.origin.position.x = map.origin_x;
  grid.info.origin.position.y = map.origin_y;
  grid.info.origin.orientation.w = 1.0;
  grid.data = map.cells;
  return grid;
}

sensor_msgs::Image tsdImage(const TsdGrid& grid, const nav_msgs::MapMetaData& info,
                            const std_msgs::Header& header) {
  sensor_msgs::Image image;
  image.header = header;
  image.width = info.width;
  image.height = info.height;
  image.encoding = "mono8";
  image.step = image.width;
  image.data.assign(static_cast<size_t>(image.width) * image.height, 0);
  if (!(info.resolution > 0.0f)) return image;
  const int64_t x0 = static_cast<int64_t>(std::lround(info.origin.position.x / info.resolution));
  const int64_t y0 = static_cast<int64_t>(std::lround(info.origin.position.y / info.resolution));
  for (uint32_t y = 0; y < image.height; ++y) {
    for (uint32_t x = 0; x < image.width; ++x) {
      const TsdCell* c = grid.cell(x0 + x, y0 + y);
      if (c && c->weight > 0)
        image.data[(image.height - 1 - y) * image.step + x] =
            static_cast<uint8_t>(127.5 + 127 * c->distance);
    }
  }
  return image;
}

}  // namespace reflection_classifier
