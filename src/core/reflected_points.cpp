#include "reflection_classifier/reflected_points.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/nearest_points.h"
#include "reflection_classifier/point_cells.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

// Cells of the target's nearest-point grid: a tenth of the ICP's correspondence distance.
constexpr float kTargetCell = 0.1f;

Eigen::Vector2f planar(const pcl::PointXYZ& p) { return {p.x, p.y}; }

std::vector<Eigen::Vector2f> planarPoints(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(p.cast<float>());
  return out;
}

// PCL's ICP with correspondences from the target's cells instead of its k-d tree: the same
// nearest points (the search is exact), without FLANN's per-query OpenMP region, which took a
// third of a classification run.
class CellCorrespondences
    : public pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  explicit CellCorrespondences(const NearestPoints& target) : target_points_(target) {
    corr_name_ = "CellCorrespondences";
  }
  void determineCorrespondences(pcl::Correspondences& correspondences,
                                double max_distance) override {
    correspondences.clear();
    if (!input_) return;
    const float reach = static_cast<float>(std::min(max_distance, 1e3));
    for (size_t i = 0; i < input_->size(); ++i) {
      const NearestPoints::Hit hit = target_points_.nearest(planar((*input_)[i]), reach);
      if (hit.index >= 0)
        correspondences.emplace_back(static_cast<int>(i), hit.index, hit.squared_distance);
    }
  }
  // Not used by IterativeClosestPoint unless asked for; one-way correspondences stand in.
  void determineReciprocalCorrespondences(pcl::Correspondences& correspondences,
                                          double max_distance) override {
    determineCorrespondences(correspondences, max_distance);
  }
  Ptr clone() const override { return Ptr(new CellCorrespondences(*this)); }

 private:
  const NearestPoints& target_points_;
};

}  // namespace

struct ReflectionTest::Target {
  explicit Target(const std::vector<Eigen::Vector2d>& real) : Target(real, thin(real, 0.05)) {}
  Target(const std::vector<Eigen::Vector2d>& real, const std::vector<Eigen::Vector2d>& thinned)
      : density(std::make_shared<const PointDensity>(real, 0.05)),
        points(planarPoints(thinned), kTargetCell) {
    for (const auto& p : thinned) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0f));
  }
  // Whether a real return lies within `distance` of p.
  bool near(const Eigen::Vector2f& p, float distance) const {
    return points.nearest(p, distance).index >= 0;
  }
  Cloud::Ptr cloud{new Cloud};
  std::shared_ptr<const PointDensity> density;
  NearestPoints points;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr unused_tree{new pcl::search::KdTree<pcl::PointXYZ>};
};

ReflectionTest::ReflectionTest(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                               const std::vector<std::vector<uint8_t>>& labels) {
  // The target needs coverage, not every scan: at most kTargetScans, evenly spread.
  constexpr size_t kTargetScans = 1000;
  std::vector<Eigen::Vector2d> real;
  const size_t stride = std::max<size_t>(1, scans.size() / kTargetScans);
  for (size_t i = 0; i < scans.size() && i < labels.size(); i += stride) {
    const StoredScan& scan = *scans[i];
    const BeamDirections& directions = directionsOf(scan);
    uint32_t k = 0;
    for (size_t b = 0; b < scan.beams(); k += scan.echoes[b++]) {
      // Only beams with one return: a phantom beyond the end of a found surface (or moved there
      // by a pose error) keeps its VALID label but comes after the surface's own return.
      if (scan.echoes[b] == 1 && scan.measured(k) && labels[i][k] == kValid)
        real.push_back(scan.sensor_pose.apply(scan.range(k) * directions[b]));
    }
  }
  target_ = std::make_unique<Target>(real);
}

ReflectionTest::~ReflectionTest() = default;

bool ReflectionTest::empty() const { return target_->cloud->empty(); }

std::shared_ptr<const PointDensity> ReflectionTest::realReturns() const { return target_->density; }

ReflectionFit ReflectionTest::test(
    const GlobalSurface& surface,
    const std::vector<std::pair<size_t, std::vector<Eigen::Vector2d>>>& behind,
    const PostFilterOptions& o) const {
  ReflectionFit fit;
  if (empty() || behind.empty() || o.max_icp_scans <= 0) return fit;
  int& tested = fit.tested;
  int& good = fit.good;
  const Cloud::Ptr& target = target_->cloud;
  const PointDensity& real_density = *target_->density;
  const size_t step = std::max<size_t>(1, behind.size() / o.max_icp_scans);
  for (size_t j = 0; j < behind.size() && tested < o.max_icp_scans; j += step) {
    Cloud::Ptr source(new Cloud);
    // Behind points that lie on real returns as they are were seen through the surface:
    // a wall at right angles to a pane mirrors onto itself, so its mirror image fits too
    // and made glass look specular. A scan is evidence of a reflection only where the
    // mirrored points land on real returns clearly more often than the points as they are
    // land on solidly real ones: returns seen again and again (kSolidReturns within 7.5 cm),
    // not the few phantoms that a pose error let escape the labels.
    constexpr int kSolidReturns = 10;
    int on_real = 0;
    for (const auto& p : thin(behind[j].second, 0.05)) {
      on_real += real_density.around(p) >= kSolidReturns;
      const Eigen::Vector2d q = surface.reflect(p);
      source->push_back(pcl::PointXYZ(q.x(), q.y(), 0.0f));
    }
    if (static_cast<int>(source->size()) < o.min_reflected_points / 2) continue;
    ++tested;
    // Mirrored points far from every real return cannot fit: no ICP needed.
    int near = 0;
    for (const auto& p : *source) near += target_->near(planar(p), 0.3f);
    if (near < 0.6 * source->size()) continue;
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setInputSource(source);
    icp.setInputTarget(target);
    icp.setCorrespondenceEstimation(pcl::make_shared<CellCorrespondences>(target_->points));
    // Unbuilt and never searched: without a tree of its own ICP would build one per align.
    icp.setSearchMethodTarget(target_->unused_tree, true);
    icp.setMaxCorrespondenceDistance(0.3);
    icp.setMaximumIterations(15);
    icp.setTransformationEpsilon(1e-8);
    Cloud aligned;
    icp.align(aligned);
    if (!icp.hasConverged()) continue;
    const Eigen::Matrix4f t = icp.getFinalTransformation();
    // The correction is judged where the points are, at their centroid: taken at the map
    // origin, a rotation of 0.3 degrees 25 m away looked like a jump of 13 cm.
    Eigen::Vector2f centroid = Eigen::Vector2f::Zero();
    for (const auto& p : *source) centroid += Eigen::Vector2f(p.x, p.y);
    centroid /= static_cast<float>(source->size());
    const double translation =
        (t.topLeftCorner<2, 2>() * centroid + t.topRightCorner<2, 1>() - centroid).norm();
    const double rotation = std::abs(std::atan2(t(1, 0), t(0, 0)));
    // A good fit: most mirrored points land on real returns, after a small correction.
    int inliers = 0;
    double sq = 0.0;
    for (const auto& p : aligned) {
      const NearestPoints::Hit hit = target_->points.nearest(planar(p), 0.1f);
      if (hit.index >= 0) {
        ++inliers;
        sq += hit.squared_distance;
      }
    }
    const bool fits = inliers >= 0.6 * aligned.size() &&
                      inliers >= on_real + 0.2 * aligned.size() &&
                      std::sqrt(sq / std::max(1, inliers)) <= o.icp_max_rms;
    good += fits && translation <= o.icp_max_translation && rotation <= o.icp_max_rotation;
  }
  return fit;
}

void ReflectionTest::extendSpecular(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                                    double band, double min_facing, GlobalSurface& surface) const {
  if (empty()) return;
  constexpr double kStep = 0.05;
  constexpr double kMaxExtension = 2.0;
  constexpr double kBehindMargin = 0.3;
  std::vector<Eigen::Vector2d> behind;
  for (int side = 0; side < 2; ++side) {
    for (double grown = 0.0; grown < kMaxExtension; grown += kStep) {
      const Eigen::Vector2d outward = side == 0 ? -surface.direction() : surface.direction();
      Eigen::Vector2d& end = side == 0 ? surface.start : surface.end;
      crossingReturns(scans, end, end + kStep * outward, band, min_facing, behind);
      // Only returns well behind the line: range noise puts wall returns just behind it, and
      // those mirror onto the wall itself. Returns on the line say nothing here: metal's weak
      // diffuse ones lie there as well.
      const Eigen::Vector2d normal = surface.normal();
      behind.erase(std::remove_if(behind.begin(), behind.end(),
                                  [&](const Eigen::Vector2d& p) {
                                    return std::abs(normal.dot(p - surface.start)) < kBehindMargin;
                                  }),
                   behind.end());
      if (behind.size() < 10) break;
      size_t reflections = 0;
      for (const Eigen::Vector2d& p : behind) {
        const Eigen::Vector2d q = surface.reflect(p);
        reflections += target_->near(q.cast<float>(), 0.1f);
      }
      if (reflections < 0.7 * behind.size()) break;
      end += kStep * outward;
    }
  }
}

}  // namespace reflection_classifier
