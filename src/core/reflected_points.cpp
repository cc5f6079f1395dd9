#include "reflection_classifier/reflected_points.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/nearest_points.h"
#include "reflection_classifier/point_cells.h"
#include "reflection_classifier/scan_blocks.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

// Cells of the thinned points, the real returns' density and the sensors' centroids (5 cm).
constexpr double kCell = 0.05;
// Cells of the target's nearest-point grid: a tenth of the ICP's correspondence distance.
constexpr float kTargetCell = 0.1f;
// A fitted line ends a few centimetres short of its surface (corner_margin trims the labels, the
// fit its ends): a beam into a display case at its corner crossed the pane's line 4 cm past the
// fitted end.
constexpr float kSightLineMargin = 0.1f;

Eigen::Vector2f planar(const pcl::PointXYZ& p) { return {p.x, p.y}; }

std::vector<Eigen::Vector2f> planarPoints(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(p.cast<float>());
  return out;
}

// Whether segments p0-p1 and q0-q1 cross.
bool segmentsCross(const Eigen::Vector2f& p0, const Eigen::Vector2f& p1, const Eigen::Vector2f& q0,
                   const Eigen::Vector2f& q1) {
  const auto side = [](const Eigen::Vector2f& a, const Eigen::Vector2f& b,
                       const Eigen::Vector2f& c) {
    const Eigen::Vector2f ab = b - a, ac = c - a;
    return ab.x() * ac.y() - ab.y() * ac.x();
  };
  return side(p0, p1, q0) * side(p0, p1, q1) < 0.0f && side(q0, q1, p0) * side(q0, q1, p1) < 0.0f;
}

// The side of a surface's line that a scan's mirrored points lie on, beyond `band`: a
// reflection shows what is in front of the surface, so only target points there may take
// the mirrored points. Behind it lie what the surface's own scans saw through it, and its
// own returns seen from elsewhere through something else.
// Nor may a target point seen through the surface itself from its far side: glass reflects
// inside a display case as well, at grazing incidence, and the phantoms of the exhibit that it
// shows there lie in front of the pane, where the exhibit seen steeply through the pane lands
// when mirrored (held-out physics seed 1001: three panes of a case were typed MIRROR). A mirror
// or metal lets no beam through, so their test is the same either way.
struct FrontSide {
  Eigen::Vector2f origin, normal;  // normal points to the mirrored points' side
  float band;
  Eigen::Vector2f start, end;  // the surface, lengthened by kSightLineMargin at each end
  const std::vector<Eigen::Vector2f>* seen_from;  // per target point (Target::fit_seen_from)
  bool contains(const pcl::PointXYZ& p) const { return normal.dot(planar(p) - origin) > band; }
  bool admits(const pcl::PointXYZ& p, int index) const {
    if (!contains(p)) return false;
    const Eigen::Vector2f& from = (*seen_from)[index];
    return std::isnan(from.x()) || !segmentsCross(from, planar(p), start, end);
  }
};

// The nearest of `points` (whose cloud is `cloud`) within `distance` of p, if `front` admits it.
NearestPoints::Hit nearestInFront(const NearestPoints& points, const Cloud& cloud,
                                  const FrontSide& front, const pcl::PointXYZ& p, float distance) {
  const NearestPoints::Hit hit = points.nearest(planar(p), distance);
  return hit.index >= 0 && front.admits(cloud[hit.index], hit.index) ? hit : NearestPoints::Hit();
}

// PCL's ICP with correspondences from the target's cells instead of its k-d tree: the same
// nearest points (the search is exact), without FLANN's per-query OpenMP region, which took a
// third of a classification run. A nearest point outside `front` gives no correspondence.
class CellCorrespondences
    : public pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  CellCorrespondences(const NearestPoints& target, const Cloud& target_cloud,
                      const FrontSide& front)
      : target_points_(target), target_cloud_(target_cloud), front_(front) {
    corr_name_ = "CellCorrespondences";
  }
  void determineCorrespondences(pcl::Correspondences& correspondences,
                                double max_distance) override {
    correspondences.clear();
    if (!input_) return;
    const float reach = static_cast<float>(std::min(max_distance, 1e3));
    for (size_t i = 0; i < input_->size(); ++i) {
      const NearestPoints::Hit hit =
          nearestInFront(target_points_, target_cloud_, front_, (*input_)[i], reach);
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
  const Cloud& target_cloud_;
  FrontSide front_;
};

}  // namespace

struct ReflectionTest::Target {
  // `counted`: the real returns in 5 cm cells, the returns seen behind a surface as its second
  // set; `fitted`: the thinned points mirrored points are fitted to.
  // `real_thinned`: the real returns thinned to 5 cm cells.
  // `seen_from`: per fitted point, where its cell's returns seen behind a surface were seen
  // from (their sensors' centroid), NaN where real returns lie around it.
  Target(std::shared_ptr<const PointDensity> counted,
         const std::vector<Eigen::Vector2d>& real_thinned,
         const std::vector<Eigen::Vector2d>& fitted, std::vector<Eigen::Vector2f> seen_from)
      : density(std::move(counted)),
        real_points(planarPoints(real_thinned), kTargetCell),
        fit_points(planarPoints(fitted), kTargetCell),
        fit_seen_from(std::move(seen_from)) {
    for (const auto& p : fitted) fit_cloud->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0f));
  }
  // Whether a real return lies within `distance` of p.
  bool nearReal(const Eigen::Vector2f& p, float distance) const {
    return real_points.nearest(p, distance).index >= 0;
  }
  std::shared_ptr<const PointDensity> density;
  NearestPoints real_points;
  // What mirrored points are fitted to: the real returns and those behind a surface.
  NearestPoints fit_points;
  std::vector<Eigen::Vector2f> fit_seen_from;
  Cloud::Ptr fit_cloud{new Cloud};
  pcl::search::KdTree<pcl::PointXYZ>::Ptr unused_tree{new pcl::search::KdTree<pcl::PointXYZ>};
};

std::vector<Eigen::Vector2d> BehindPoints::points(const StoredScan& stored, size_t count) const {
  const ScanPoints placed(stored);
  std::vector<Eigen::Vector2d> out;
  out.reserve(std::min(count, returns.size()));
  for (size_t i = 0; i < returns.size() && i < count; ++i)
    out.push_back(placed(returns[i].beam, returns[i].k));
  return out;
}

ReflectionTest::ReflectionTest(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                               const std::vector<std::vector<uint8_t>>& labels, int threads)
    : scans_(scans) {
  // The target needs coverage, not every scan: at most kTargetScans, evenly spread.
  constexpr size_t kTargetScans = 1000;
  const size_t stride = std::max<size_t>(1, scans.size() / kTargetScans);
  const size_t sampled = (std::min(scans.size(), labels.size()) + stride - 1) / stride;
  // Real: VALID returns of beams with one return. A phantom beyond the end of a found surface
  // (or moved there by a pose error) keeps its VALID label but comes after the surface's own
  // return. A surface's reflection also shows what is seen only through another one: a panel
  // facing a glass case reflects what stands inside, whose returns lie behind the case's panes
  // (fitted to the real returns alone, development seed 41's aluminium panel fitted 1 scan in
  // 21 and was taken for glass). The phantoms among them lie behind their own surface, where no
  // mirror image of that surface falls. Not the returns on surfaces: a pane's own behind points
  // mirror onto them (seed 12's glass partition fitted 1 in 5).
  // visit(its scan's points, the scan's place among those sampled, beam, return, real, seen
  // behind) for each measured return of the sampled scans [begin, end).
  const auto forEachReturn = [&](size_t begin, size_t end, const auto& visit) {
    for (size_t j = begin; j < end; ++j) {
      const size_t i = j * stride;
      const StoredScan& scan = *scans[i];
      const ScanPoints points(scan);
      uint32_t k = 0;
      for (size_t b = 0; b < scan.beams(); k += scan.echoes(b++))
        for (uint32_t e = k; e < k + scan.echoes(b); ++e)
          if (scan.measured(e))
            visit(points, j, b, e, scan.echoes(b) == 1 && labels[i][e] == kValid,
                  labels[i][e] == kAffected);
    }
  };
  // Counted first, then written in place by each block: the real returns of 1000 scans are
  // 14 MB, which a join would hold twice. The returns seen behind a surface are counted per
  // sampled scan as well: they follow in scan order, so each one's sensor is known from its place
  // without a table of them.
  const size_t blocks = blockCount(sampled, threads);
  std::vector<size_t> real_start(blocks + 1, 0), behind_start(blocks + 1, 0);
  std::vector<size_t> behind_of_scan(sampled + 1, 0);
  forEachBlock(sampled, threads, [&](size_t block, size_t begin, size_t end) {
    forEachReturn(begin, end,
                  [&](const ScanPoints&, size_t j, size_t, uint32_t, bool real, bool seen_behind) {
                    real_start[block + 1] += real;
                    behind_start[block + 1] += seen_behind;
                    behind_of_scan[j + 1] += seen_behind;
                  });
  });
  for (size_t b = 0; b < blocks; ++b) {
    real_start[b + 1] += real_start[b];
    behind_start[b + 1] += behind_start[b];
  }
  for (size_t j = 0; j < sampled; ++j) behind_of_scan[j + 1] += behind_of_scan[j];
  std::vector<Eigen::Vector2d> real(real_start.back()), seen_behind(behind_start.back());
  forEachBlock(sampled, threads, [&](size_t block, size_t begin, size_t end) {
    Eigen::Vector2d* next_real = real.data() + real_start[block];
    Eigen::Vector2d* next_behind = seen_behind.data() + behind_start[block];
    forEachReturn(
        begin, end,
        [&](const ScanPoints& points, size_t, size_t b, uint32_t e, bool is_real, bool behind) {
          if (is_real) *next_real++ = points(b, e);
          if (behind) *next_behind++ = points(b, e);
        });
  });
  // Four tables of the same points, each built on its own.
  std::shared_ptr<const PointDensity> density;
  std::vector<Eigen::Vector2d> real_thinned, fitted;
  CellCentroids sensors_by_cell(kCell, seen_behind.size() / 2);
  runTasks(
      {[&] { density = std::make_shared<const PointDensity>(real, kCell, seen_behind); },
       [&] { fitted = thin(seen_behind, real, kCell); }, [&] { real_thinned = thin(real, kCell); },
       [&] {
         for (size_t j = 0; j < sampled; ++j) {
           const Eigen::Vector2d sensor = scans[j * stride]->sensor_pose.translation();
           for (size_t n = behind_of_scan[j]; n < behind_of_scan[j + 1]; ++n)
             sensors_by_cell.add(seen_behind[n], sensor);
         }
       }},
      threads);
  // A cell's centroid lies in the cell, so its key finds the cell's sensors.
  std::vector<Eigen::Vector2f> seen_from(fitted.size(), Eigen::Vector2f::Constant(std::nanf("")));
  for (size_t j = 0; j < fitted.size(); ++j) {
    Eigen::Vector2d sensor;
    if (density->around(fitted[j]) == 0 && sensors_by_cell.centroidAt(fitted[j], sensor))
      seen_from[j] = sensor.cast<float>();
  }
  target_ =
      std::make_unique<Target>(std::move(density), real_thinned, fitted, std::move(seen_from));
}

ReflectionTest::~ReflectionTest() = default;

bool ReflectionTest::empty() const { return target_->fit_cloud->empty(); }

std::shared_ptr<const PointDensity> ReflectionTest::realReturns() const { return target_->density; }

GlobalSurface ReflectionTest::reflectingLine(const GlobalSurface& fitted,
                                             const std::vector<Eigen::Vector2d>& behind,
                                             double reach) const {
  const auto landing = [&](const GlobalSurface& line) {
    int on_real = 0;
    for (const Eigen::Vector2d& p : behind)
      on_real += target_->nearReal(line.reflect(p).cast<float>(), 0.1f);
    return on_real;
  };
  if (behind.empty() || !(fitted.length() > 0.0)) return fitted;
  const int as_fitted = landing(fitted);
  // Only a line that already shows a reflection: behind glass, objects mirrored across a line
  // turned by a few centimetres can land on real returns too (in a corridor, an office's back
  // wall landed on the corridor's far wall).
  if (as_fitted < 0.2 * behind.size()) return fitted;
  constexpr int kSteps = 4;  // of the ends' shift, per side
  const Eigen::Vector2d middle = 0.5 * (fitted.start + fitted.end);
  const Eigen::Vector2d half = 0.5 * (fitted.end - fitted.start);
  const Eigen::Vector2d normal = fitted.normal();
  const double step = reach / kSteps;
  GlobalSurface best = fitted;
  int most = as_fitted + static_cast<int>(behind.size() / 10);
  for (int turn = -kSteps; turn <= kSteps; ++turn)
    for (int shift = -kSteps; shift <= kSteps; ++shift) {
      if (turn == 0 && shift == 0) continue;  // the fitted line
      GlobalSurface line = fitted;
      const Eigen::Vector2d centre = middle + shift * step * normal;
      line.start = centre - half - turn * step * normal;
      line.end = centre + half + turn * step * normal;
      const int on_real = landing(line);
      if (on_real > most) most = on_real, best = line;
    }
  return best;
}

// Each tested scan's behind points (its steep ones, with steep_only) thinned to 5 cm, once, when
// first asked for: both lines and the line search use them.
class ReflectionTest::ThinnedBehind {
 public:
  ThinnedBehind(const std::vector<std::shared_ptr<const StoredScan>>& stored,
                std::vector<const BehindPoints*> scans, bool steep_only)
      : stored_(stored),
        scans_(std::move(scans)),
        steep_only_(steep_only),
        thinned_(scans_.size()) {}
  size_t size() const { return scans_.size(); }
  const std::vector<Eigen::Vector2d>& operator[](size_t j) {
    if (!thinned_[j]) {
      const BehindPoints& behind = *scans_[j];
      const size_t used = steep_only_ ? behind.steep : behind.returns.size();
      thinned_[j] = thin(behind.points(*stored_[behind.scan], used), kCell);
    }
    return *thinned_[j];
  }

 private:
  const std::vector<std::shared_ptr<const StoredScan>>& stored_;
  std::vector<const BehindPoints*> scans_;
  bool steep_only_;
  std::vector<std::optional<std::vector<Eigen::Vector2d>>> thinned_;
};

ReflectionFit ReflectionTest::test(const GlobalSurface& fitted,
                                   const std::vector<BehindPoints>& behind,
                                   const PostFilterOptions& o, bool steep_only) const {
  if (empty() || behind.empty() || o.max_icp_scans <= 0) return ReflectionFit();
  std::vector<const BehindPoints*> scans;
  for (const BehindPoints& b : behind)
    if (static_cast<int>(steep_only ? b.steep : b.returns.size()) >= o.min_reflected_points)
      scans.push_back(&b);
  ThinnedBehind thinned(scans_, std::move(scans), steep_only);
  // The surface is tested along its fitted line and along the one it reflects along best
  // (reflectingLine, judged on a few scans spread over those tested); the better fit counts.
  constexpr size_t kLineScans = 10;
  std::vector<Eigen::Vector2d> sample;
  for (size_t j = 0; j < thinned.size(); j += std::max<size_t>(1, thinned.size() / kLineScans)) {
    const std::vector<Eigen::Vector2d>& points = thinned[j];
    sample.insert(sample.end(), points.begin(), points.end());
  }
  const GlobalSurface refined = reflectingLine(fitted, sample, o.ransac_threshold);
  // The refined line is one more hypothesis, not a verdict: where the landing count is flat
  // (an aluminium panel's, within 4 cm) it may lie further off than the fitted one.
  const ReflectionFit as_fitted = fitAcross(fitted, thinned, o);
  if (refined.start == fitted.start && refined.end == fitted.end) return as_fitted;
  const ReflectionFit along_refined = fitAcross(refined, thinned, o);
  return along_refined.good * std::max(1, as_fitted.tested) >
                 as_fitted.good * std::max(1, along_refined.tested)
             ? along_refined
             : as_fitted;
}

ReflectionFit ReflectionTest::fitAcross(const GlobalSurface& surface, ThinnedBehind& thinned,
                                        const PostFilterOptions& o) const {
  ReflectionFit fit;
  const size_t step = std::max<size_t>(1, thinned.size() / o.max_icp_scans);
  for (size_t j = 0; j < thinned.size() && fit.tested < o.max_icp_scans; j += step) {
    const std::optional<bool> fits = scanFits(surface, thinned[j], o);
    fit.tested += fits.has_value();
    fit.good += fits.value_or(false);
  }
  return fit;
}

std::optional<bool> ReflectionTest::scanFits(const GlobalSurface& surface,
                                             const std::vector<Eigen::Vector2d>& behind,
                                             const PostFilterOptions& o) const {
  const Cloud::Ptr& target = target_->fit_cloud;
  const PointDensity& real_density = *target_->density;
  Cloud::Ptr source(new Cloud);
  // Behind points that lie on real returns as they are were seen through the surface: a wall
  // at right angles to a pane mirrors onto itself, so its mirror image fits too and made glass
  // look specular. A scan is evidence of a reflection only where the mirrored points land on
  // real returns clearly more often than the points as they are land on solidly real ones:
  // returns seen again and again (kSolidReturns within 7.5 cm), not the few phantoms that a
  // pose error let escape the labels.
  constexpr int kSolidReturns = 10;
  int on_real = 0;
  for (const auto& p : behind) {
    on_real += real_density.around(p) >= kSolidReturns;
    const Eigen::Vector2d q = surface.reflect(p);
    source->push_back(pcl::PointXYZ(q.x(), q.y(), 0.0f));
  }
  if (static_cast<int>(source->size()) < o.min_reflected_points / 2) return std::nullopt;
  Eigen::Vector2f centroid = Eigen::Vector2f::Zero();
  for (const auto& p : *source) centroid += planar(p);
  centroid /= static_cast<float>(source->size());
  const Eigen::Vector2f along = surface.direction().cast<float>() * kSightLineMargin;
  FrontSide front{surface.start.cast<float>(),        surface.normal().cast<float>(),
                  static_cast<float>(o.surface_band), surface.start.cast<float>() - along,
                  surface.end.cast<float>() + along,  &target_->fit_seen_from};
  if (front.normal.dot(centroid - front.origin) < 0) front.normal = -front.normal;
  const auto hitInFront = [&](const pcl::PointXYZ& p, float distance) {
    return nearestInFront(target_->fit_points, *target, front, p, distance);
  };
  // Mirrored points far from every target point in front cannot fit: no ICP needed.
  int near = 0;
  for (const auto& p : *source) near += hitInFront(p, 0.3f).index >= 0;
  if (near < 0.6 * source->size()) return false;
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setCorrespondenceEstimation(
      pcl::make_shared<CellCorrespondences>(target_->fit_points, *target, front));
  // Unbuilt and never searched: without a tree of its own ICP would build one per align.
  icp.setSearchMethodTarget(target_->unused_tree, true);
  icp.setMaxCorrespondenceDistance(0.3);
  icp.setMaximumIterations(15);
  icp.setTransformationEpsilon(1e-8);
  Cloud aligned;
  icp.align(aligned);
  if (!icp.hasConverged()) return false;
  const Eigen::Matrix4f t = icp.getFinalTransformation();
  // The correction is judged where the points are, at their centroid: taken at the map origin,
  // a rotation of 0.3 degrees 25 m away looked like a jump of 13 cm.
  const double translation =
      (t.topLeftCorner<2, 2>() * centroid + t.topRightCorner<2, 1>() - centroid).norm();
  const double rotation = std::abs(std::atan2(t(1, 0), t(0, 0)));
  // A good fit: most mirrored points land on real returns, after a small correction.
  int inliers = 0;
  double sq = 0.0;
  for (const auto& p : aligned) {
    const NearestPoints::Hit hit = hitInFront(p, 0.1f);
    if (hit.index >= 0) {
      ++inliers;
      sq += hit.squared_distance;
    }
  }
  const bool fits = inliers >= 0.6 * aligned.size() && inliers >= on_real + 0.2 * aligned.size() &&
                    std::sqrt(sq / std::max(1, inliers)) <= o.icp_max_rms;
  return fits && translation <= o.icp_max_translation && rotation <= o.icp_max_rotation;
}

std::vector<ReflectionTest::Landing> ReflectionTest::landings(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, const Eigen::Vector2d& a,
    const Eigen::Vector2d& b, double band, double min_facing, double bin) const {
  constexpr double kBehindMargin = 0.3;
  const double length = (b - a).norm();
  if (empty() || !(bin > 0.0) || !(length > 0.0)) return {};
  std::vector<Landing> out(static_cast<size_t>(std::ceil(length / bin)));
  GlobalSurface line;
  line.start = a;
  line.end = b;
  const Eigen::Vector2d normal = line.normal();
  for (const auto& scan : scans) {
    SegmentView view;
    if (!viewSegment(*scan, a, b, view)) continue;
    const PoseTransform to_fixed(scan->sensor_pose);
    forEachCrossing(*scan, view, min_facing,
                    [&](size_t, uint32_t first, uint32_t next, const Eigen::Vector2d& d, double,
                        double crossing, double u) {
                      // A beam that crosses the line beside the piece says nothing about it.
                      if (u < 0.0 || u >= length) return;
                      Landing& at = out[std::min(out.size() - 1, static_cast<size_t>(u / bin))];
                      for (uint32_t k = first; k < next; ++k) {
                        if (!scan->measured(k) || scan->range(k) <= crossing + band) continue;
                        const Eigen::Vector2d p = to_fixed.apply(scan->range(k) * d);
                        if (std::abs(normal.dot(p - a)) < kBehindMargin) continue;
                        ++at.behind;
                        // Real returns only: with those seen behind surfaces as well, training
                        // seed 19's free-standing mirror grew by 1 m.
                        at.reflections += target_->nearReal(line.reflect(p).cast<float>(), 0.1f);
                      }
                    });
  }
  return out;
}

void ReflectionTest::extendSpecular(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                                    double band, double min_facing, GlobalSurface& surface) const {
  if (empty()) return;
  refitLine(scans, band, min_facing, surface);
  constexpr double kStep = 0.05;
  constexpr double kMaxExtension = 2.0;
  constexpr size_t kMinBehind = 10;
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector2d outward = side == 0 ? -surface.direction() : surface.direction();
    Eigen::Vector2d& end = side == 0 ? surface.start : surface.end;
    const std::vector<Landing> pieces =
        landings(scans, end, end + kMaxExtension * outward, band, min_facing, kStep);
    size_t grown = 0;
    while (grown < pieces.size() && pieces[grown].behind >= kMinBehind &&
           pieces[grown].reflections >= 0.7 * pieces[grown].behind)
      ++grown;
    end += static_cast<double>(grown) * kStep * outward;
  }
}

}  // namespace reflection_classifier
