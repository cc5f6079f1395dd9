// The mapper's messages: the occupancy grid carries the map's cells and geometry, and the TSD
// image shows a wall grey with its front bright and the unseen space behind it black.
#include "reflection_classifier/ros/map_messages.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rc = reflection_classifier;

namespace {

// A wall 2 m ahead of a sensor at the origin, seen over +-0.5 rad.
rc::TsdGrid gridWithAWall() {
  rc::TsdGrid grid{rc::TsdOptions()};
  rc::RangeScan scan;
  for (float a = -0.5f; a <= 0.5f; a += 0.005f) {
    scan.angles.push_back(a);
    scan.ranges.push_back(2.0f / std::cos(a));
  }
  for (int i = 0; i < 5; ++i) grid.integrate(scan, rc::Pose2D());
  return grid;
}

// The image pixel of the cell around the point (x, y).
int pixelAt(const sensor_msgs::Image& image, const nav_msgs::MapMetaData& info, double x,
            double y) {
  const int column = static_cast<int>(std::floor((x - info.origin.position.x) / info.resolution));
  const int row = static_cast<int>(std::floor((y - info.origin.position.y) / info.resolution));
  return image.data[(image.height - 1 - row) * image.step + column];
}

}  // namespace

TEST(MapMessages, TheOccupancyGridCarriesTheMap) {
  const rc::OccupancyMap map = rc::toOccupancy(gridWithAWall());
  ASSERT_GT(map.width, 0);
  const nav_msgs::OccupancyGrid msg = rc::toOccupancyGridMsg(map, "map", ros::Time(12.5));
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.header.stamp, ros::Time(12.5));
  EXPECT_EQ(msg.info.map_load_time, ros::Time(12.5));
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.025f);
  EXPECT_EQ(static_cast<int>(msg.info.width), map.width);
  EXPECT_EQ(static_cast<int>(msg.info.height), map.height);
  EXPECT_EQ(msg.info.origin.position.x, map.origin_x);
  EXPECT_EQ(msg.info.origin.orientation.w, 1.0);
  EXPECT_EQ(msg.data, map.cells);
}

TEST(MapMessages, TheTsdImageShowsTheField) {
  const rc::TsdGrid grid = gridWithAWall();
  const nav_msgs::OccupancyGrid msg =
      rc::toOccupancyGridMsg(rc::toOccupancy(grid), "map", ros::Time(1.0));
  const sensor_msgs::Image image = rc::tsdImage(grid, msg.info, msg.header);
  EXPECT_EQ(image.encoding, "mono8");
  ASSERT_EQ(image.width, msg.info.width);
  ASSERT_EQ(image.data.size(), static_cast<size_t>(image.width) * image.height);
  const int wall = pixelAt(image, msg.info, 2.0 + 0.0125, 0.0125);
  const int front = pixelAt(image, msg.info, 2.0 - 0.0625, 0.0125);
  const int behind = pixelAt(image, msg.info, 2.0 + 0.0625, 0.0125);
  std::printf("tsd image: behind %d, wall %d, front %d\n", behind, wall, front);
  EXPECT_GT(front, wall);
  EXPECT_GT(wall, behind);
  EXPECT_GT(behind, 0);  // observed, in the band behind the wall
  EXPECT_NEAR(wall, 127, 70);
}
