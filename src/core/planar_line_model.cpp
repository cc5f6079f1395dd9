#include "reflection_classifier/planar_line_model.h"

#include <cmath>
#include <limits>

namespace reflection_classifier {

PlanarLineModel::PlanarLineModel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                                 const std::vector<int>& indices)
    : pcl::SampleConsensusModelLine<pcl::PointXYZ>(cloud, indices) {
  x_.reserve(indices.size());
  y_.reserve(indices.size());
  for (int i : indices) {
    x_.push_back((*cloud)[i].x);
    y_.push_back((*cloud)[i].y);
  }
}

std::size_t PlanarLineModel::countWithinDistance(const Eigen::VectorXf& coefficients,
                                                 double threshold) const {
  if (!isModelValid(coefficients)) return 0;
  // PCL widens the float square to double and compares it with the threshold's square: for a
  // float that is being below the nearest float above that square (or the square itself when it
  // is a float), which keeps the loop in float.
  const double squared_threshold = threshold * threshold;
  float below = static_cast<float>(squared_threshold);
  if (static_cast<double>(below) < squared_threshold)
    below = std::nextafter(below, std::numeric_limits<float>::infinity());
  // The direction normalized again, in float, as PCL does.
  const float px = coefficients[0], py = coefficients[1];
  float dx = coefficients[3], dy = coefficients[4];
  const float norm_squared = dx * dx + dy * dy;
  if (norm_squared > 0.0f) {
    const float norm = std::sqrt(norm_squared);
    dx /= norm;
    dy /= norm;
  }
  std::size_t count = 0;
  const float* x = x_.data();
  const float* y = y_.data();
  for (size_t i = 0; i < x_.size(); ++i) {
    const float cross = (px - x[i]) * dy - (py - y[i]) * dx;
    count += cross * cross < below;
  }
  return count;
}

}  // namespace reflection_classifier
