// The post-filter's rviz display: one line and one label per surface, coloured by material, and
// clouds that hold the points.
#include "reflection_classifier/ros/display.h"

#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

namespace rc = reflection_classifier;

TEST(Display, OneLineAndOneLabelPerSurface) {
  rc::GlobalSurface mirror;
  mirror.id = 4;
  mirror.material = rc::Material::kMirror;
  mirror.confidence = 0.9;
  mirror.start = {8.0, 12.0};
  mirror.end = {13.0, 12.0};
  rc::GlobalSurface untyped = mirror;
  untyped.id = 9;
  untyped.material = rc::Material::kUnknown;
  std_msgs::Header header;
  header.frame_id = "map";
  const visualization_msgs::MarkerArray markers = rc::surfaceMarkers({mirror, untyped}, header);
  ASSERT_EQ(markers.markers.size(), 4u);
  const visualization_msgs::Marker &line = markers.markers[0], &label = markers.markers[1];
  EXPECT_EQ(line.ns, "surfaces");
  EXPECT_EQ(line.id, 4);
  EXPECT_EQ(line.header.frame_id, "map");
  ASSERT_EQ(line.points.size(), 2u);
  EXPECT_EQ(line.points[1].x, 13.0);
  EXPECT_EQ(line.color.b, 1.0f);
  EXPECT_EQ(line.color.g, 0.0f);
  EXPECT_EQ(label.text, "4 MIRROR 90%");
  EXPECT_EQ(label.pose.position.x, 10.5);
  EXPECT_EQ(markers.markers[2].color.r, 1.0f);  // not typed yet: orange
  EXPECT_EQ(markers.markers[3].text, "9 UNKNOWN 90%");
}

TEST(Display, CloudsHoldThePoints) {
  std_msgs::Header header;
  const sensor_msgs::PointCloud2Ptr cloud = rc::pointCloud({{1.5, -2.0}, {3.0, 4.25}}, header);
  ASSERT_EQ(cloud->width * cloud->height, 2u);
  sensor_msgs::PointCloud2ConstIterator<float> x(*cloud, "x"), y(*cloud, "y");
  EXPECT_EQ(*x, 1.5f);
  EXPECT_EQ(*y, -2.0f);
  ++x, ++y;
  EXPECT_EQ(*x, 3.0f);
  EXPECT_EQ(*y, 4.25f);
}
