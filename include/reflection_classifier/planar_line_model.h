// PCL's RANSAC line model for points in a plane (z = 0): the inlier count over the points'
// coordinates in two contiguous arrays. RANSAC counts every point for each of its samples, and
// PCL's count (a 3D cross product per point, reached through the index list) was a ninth of a
// classification run. The arithmetic is PCL's with z = 0 (the only non-zero component of its
// cross product, in float), so the counts, and with them the lines, are PCL's. Included only
// where PCL is: ransac_lines.cpp and its test.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_line.h>

#include <vector>

namespace reflection_classifier {

class PlanarLineModel : public pcl::SampleConsensusModelLine<pcl::PointXYZ> {
 public:
  // `cloud`'s points must lie in z = 0.
  PlanarLineModel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                  const std::vector<int>& indices);
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients,
                                  double threshold) const override;

 private:
  std::vector<float> x_, y_;
};

}  // namespace reflection_classifier
