// What rviz shows of the post-filter: the surfaces as lines coloured by material with an
// "id MATERIAL confidence" label, and 2D points as clouds.
#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <vector>

#include "reflection_classifier/global_surface.h"

namespace reflection_classifier {

// Blue mirrors, cyan glass, pale violet metal, orange for surfaces not typed yet.
std_msgs::ColorRGBA materialColour(Material material);

// Two markers per surface: ns "surfaces" (LINE_LIST, the surface id as marker id) and
// "surface_labels" (TEXT_VIEW_FACING above its middle).
visualization_msgs::MarkerArray surfaceMarkers(const std::vector<GlobalSurface>& surfaces,
                                               const std_msgs::Header& header);

// Points in the plane as an xyz cloud (z = 0).
sensor_msgs::PointCloud2Ptr pointCloud(const std::vector<Eigen::Vector2d>& points,
                                       const std_msgs::Header& header);

}  // namespace reflection_classifier
