#include "reflection_classifier/ransac_lines.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_line.h>

#include <algorithm>
#include <cmath>

#include "reflection_classifier/planar_line_model.h"

namespace reflection_classifier {

struct RansacLines::Cloud {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points{new pcl::PointCloud<pcl::PointXYZ>};
};

RansacLines::RansacLines(const std::vector<Eigen::Vector2d>& points,
                         const RansacLineOptions& options)
    : points_(points), options_(options), cloud_(std::make_unique<Cloud>()) {
  cloud_->points->reserve(points.size());
  for (const Eigen::Vector2d& p : points)
    cloud_->points->push_back(
        pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  remaining_.resize(points.size());
  for (size_t i = 0; i < remaining_.size(); ++i) remaining_[i] = static_cast<int>(i);
}

RansacLines::~RansacLines() = default;

bool RansacLines::next(LineGroup& group) {
  if (static_cast<int>(remaining_.size()) < std::max(2, options_.min_inliers)) return false;
  const size_t cap = static_cast<size_t>(std::max(0, options_.max_scored_points));
  const size_t stride = cap > 0 ? (remaining_.size() + cap - 1) / cap : 1;
  std::vector<int> scored;
  for (size_t i = 0; stride > 1 && i < remaining_.size(); i += stride)
    scored.push_back(remaining_[i]);
  pcl::SampleConsensusModelLine<pcl::PointXYZ>::Ptr model(
      new PlanarLineModel(cloud_->points, stride > 1 ? scored : remaining_));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options_.threshold);
  ransac.setMaxIterations(options_.iterations);
  std::vector<int> inliers;
  if (!ransac.computeModel()) return false;
  ransac.getInliers(inliers);
  // Scored on a sample, the line's size is known only once every point has been tested.
  if (inliers.size() < 2 ||
      (stride == 1 && static_cast<int>(inliers.size()) < options_.min_inliers))
    return false;
  group.fit = fitLine(points_, inliers);
  group.along.clear();
  std::vector<int> rest;
  for (int i : remaining_) {
    const Eigen::Vector2d& p = points_[i];
    if (std::abs(group.fit.normal.dot(p) - group.fit.offset) <= options_.threshold) {
      group.along.emplace_back(group.fit.direction.dot(p - group.fit.centroid), i);
    } else {
      rest.push_back(i);
    }
  }
  if (stride > 1 && static_cast<int>(group.along.size()) < options_.min_inliers) return false;
  remaining_.swap(rest);
  std::sort(group.along.begin(), group.along.end());
  return true;
}

}  // namespace reflection_classifier
