#include "reflection_classifier/ros/display.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <boost/make_shared.hpp>

#include <cstdio>

namespace reflection_classifier {

std_msgs::ColorRGBA materialColour(Material material) {
  std_msgs::ColorRGBA c;
  c.a = 1.0;
  switch (material) {
    case Material::kMirror:
      c.b = 1.0;
      break;
    case Material::kGlass:
      c.g = c.b = 1.0;
      break;
    case Material::kMetal:
      c.r = c.g = 0.7, c.b = 1.0;
      break;
    case Material::kUnknown:
      c.r = 1.0, c.g = 0.6;
      break;
  }
  return c;
}

visualization_msgs::MarkerArray surfaceMarkers(const std::vector<GlobalSurface>& surfaces,
                                               const std_msgs::Header& header) {
  visualization_msgs::MarkerArray markers;
  for (const GlobalSurface& s : surfaces) {
    visualization_msgs::Marker line;
    line.header = header;
    line.ns = "surfaces";
    line.id = static_cast<int>(s.id);
    line.type = visualization_msgs::Marker::LINE_LIST;
    line.pose.orientation.w = 1.0;
    line.scale.x = 0.06;
    line.color = materialColour(s.material);
    line.points.resize(2);
    line.points[0].x = s.start.x();
    line.points[0].y = s.start.y();
    line.points[1].x = s.end.x();
    line.points[1].y = s.end.y();
    markers.markers.push_back(line);
    visualization_msgs::Marker text = line;
    text.ns = "surface_labels";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.points.clear();
    text.pose.position.x = 0.5 * (s.start.x() + s.end.x());
    text.pose.position.y = 0.5 * (s.start.y() + s.end.y());
    text.pose.position.z = 0.3;
    text.scale.z = 0.25;
    char label[96];
    std::snprintf(label, sizeof(label), "%u %s %.0f%%", s.id, materialName(s.material),
                  100.0 * s.confidence);
    text.text = label;
    markers.markers.push_back(text);
  }
  return markers;
}

sensor_msgs::PointCloud2Ptr pointCloud(const std::vector<Eigen::Vector2d>& points,
                                       const std_msgs::Header& header) {
  auto cloud = boost::make_shared<sensor_msgs::PointCloud2>();
  cloud->header = header;
  sensor_msgs::PointCloud2Modifier modifier(*cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(*cloud, "x"), y(*cloud, "y"), z(*cloud, "z");
  for (const Eigen::Vector2d& p : points) {
    *x = static_cast<float>(p.x());
    *y = static_cast<float>(p.y());
    *z = 0.0f;
    ++x, ++y, ++z;
  }
  return cloud;
}

}  // namespace reflection_classifier
