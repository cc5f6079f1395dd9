#include "reflection_classifier/postfilter.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_line.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/prefilter.h"

namespace reflection_classifier {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

uint64_t cellKey(const Eigen::Vector2d& p, double cell) {
  const int64_t x = static_cast<int64_t>(std::floor(p.x() / cell));
  const int64_t y = static_cast<int64_t>(std::floor(p.y() / cell));
  return (static_cast<uint64_t>(x) << 32) ^ (static_cast<uint64_t>(y) & 0xFFFFFFFFu);
}

// Points thinned to the centroid of each occupied cell.
std::vector<Eigen::Vector2d> thin(const std::vector<Eigen::Vector2d>& points, double cell) {
  std::unordered_map<uint64_t, std::pair<Eigen::Vector2d, int>> cells;
  cells.reserve(points.size() / 2 + 1);
  for (const Eigen::Vector2d& p : points) {
    auto& c = cells.try_emplace(cellKey(p, cell), Eigen::Vector2d::Zero(), 0).first->second;
    c.first += p;
    ++c.second;
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(cells.size());
  for (const auto& c : cells) out.push_back(c.second.first / c.second.second);
  // Cells come out in hash order; sort so that runs are deterministic across platforms.
  std::sort(out.begin(), out.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  return out;
}

// How many points fell into the 3 x 3 cells around a position: tells a surface seen again and
// again from a few stray returns.
class PointDensity {
 public:
  PointDensity(const std::vector<Eigen::Vector2d>& points, double cell) : cell_(cell) {
    counts_.reserve(points.size() / 4 + 1);
    for (const Eigen::Vector2d& p : points) ++counts_[cellKey(p, cell_)];
  }
  int around(const Eigen::Vector2d& p) const {
    int sum = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = counts_.find(cellKey(p + cell_ * Eigen::Vector2d(dx, dy), cell_));
        if (it != counts_.end()) sum += it->second;
      }
    return sum;
  }

 private:
  double cell_;
  std::unordered_map<uint64_t, int> counts_;
};

struct Line {
  Eigen::Vector2d centroid, direction, normal;
};

Line fitLine(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& indices) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i : indices) centroid += points[i];
  centroid /= static_cast<double>(indices.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int i : indices) scatter += (points[i] - centroid) * (points[i] - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  return {centroid, solver.eigenvectors().col(1), solver.eigenvectors().col(0)};
}

std::pair<uint8_t, uint8_t> labelsOf(Material material) {
  switch (material) {
    case Material::kMirror:
    case Material::kMetal:
      return {kMirror, kMirrorAffected};
    case Material::kGlass:
      return {kTransparent, kTransparentAffected};
    case Material::kUnknown:
      break;
  }
  return {kReflective, kAffected};
}

// What one labelling pass learns about a surface.
struct Evidence {
  std::vector<double> log_cos, log_intensity;                           // Phong samples
  std::vector<double> factors;                                          // per scan I2/I1
  std::vector<std::pair<size_t, std::vector<Eigen::Vector2d>>> behind;  // scan, points behind
  int observations = 0;
};

// A segment [start, end] of the fixed frame as one scan sees it: its line in the sensor frame
// (normal away from the sensor) and the beams that may cross it. False when the sensor stands
// on the line or the segment lies behind it.
struct SegmentView {
  Eigen::Vector2d a, along, normal;
  double offset = 0.0;
  int64_t begin = 0, end = -1;
};

bool viewSegment(const StoredScan& scan, const Eigen::Vector2d& start, const Eigen::Vector2d& end,
                 SegmentView& view) {
  const Pose2D to_sensor = scan.sensor_pose.inverse();
  view.a = to_sensor.apply(start);
  const Eigen::Vector2d b = to_sensor.apply(end);
  view.along = (b - view.a).normalized();
  view.normal = {-view.along.y(), view.along.x()};
  view.offset = view.normal.dot(view.a);
  if (view.offset < 0) {
    view.normal = -view.normal;
    view.offset = -view.offset;
  }
  if (view.offset < 1e-3 || scan.angle_increment == 0.0f) return false;
  double lo = std::atan2(view.a.y(), view.a.x()), hi = std::atan2(b.y(), b.x());
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo > M_PI) return false;
  double first = (lo - scan.angle_min) / scan.angle_increment;
  double last = (hi - scan.angle_min) / scan.angle_increment;
  if (first > last) std::swap(first, last);
  view.begin = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(first)));
  view.end = std::min<int64_t>(static_cast<int64_t>(scan.beams()) - 1,
                               static_cast<int64_t>(std::floor(last)));
  return view.begin <= view.end;
}

// Labels one scan against the surfaces; with `evidence` also collects the material evidence.
// Beam directions of the scan; scans of one sensor share them, so they are computed once.
const BeamDirections& directionsOf(const StoredScan& scan) {
  thread_local BeamDirections directions;
  EchoScan geometry;
  geometry.angle_min = scan.angle_min;
  geometry.angle_increment = scan.angle_increment;
  geometry.offsets.resize(scan.beams() + 1);
  directions.update(geometry);
  return directions;
}

void labelScan(const StoredScan& scan, size_t scan_index,
               const std::vector<GlobalSurface>& surfaces, const PostFilterOptions& o,
               std::vector<uint8_t>& labels, std::vector<Evidence>* evidence) {
  labels = scan.prefilter_labels;
  const BeamDirections& directions = directionsOf(scan);
  const double min_facing = std::sin(o.angle_threshold);
  for (size_t s = 0; s < surfaces.size(); ++s) {
    const GlobalSurface& surface = surfaces[s];
    const double length = surface.length();
    SegmentView view;
    if (!viewSegment(scan, surface.start, surface.end, view)) continue;
    const Eigen::Vector2d& a = view.a;
    const Eigen::Vector2d& along = view.along;
    const Eigen::Vector2d& normal = view.normal;
    const double offset = view.offset;
    const int64_t begin = view.begin, end = view.end;
    const auto [on_label, behind_label] = labelsOf(surface.material);
    double sum_first = 0.0, sum_second = 0.0;
    int factor_beams = 0;
    bool observed = false;
    std::vector<Eigen::Vector2d> behind_points;
    for (int64_t i = begin; i <= end; ++i) {
      const Eigen::Vector2d& d = directions[i];
      const double facing = normal.dot(d);
      if (facing < 1e-3) continue;
      const double crossing = offset / facing;
      // Within angle_threshold of the surface plane even glass reflects: what lies behind
      // is a reflection.
      const bool grazing = facing < min_facing;
      const uint8_t behind_here =
          grazing && surface.material == Material::kGlass ? uint8_t{kMirrorAffected} : behind_label;
      const double u = along.dot(crossing * d - a);
      if (u < 0.0 || u > length) continue;
      // Near the ends the band may hold the adjoining wall: no "on" verdicts there.
      const bool in_corner = u < o.corner_margin || u > length - o.corner_margin;
      int on_return = -1;
      int strongest_behind = -1;
      // Whether the next return behind the surface goes to the reflected-points test: while the
      // beam has met nothing in front of the surface and given no return behind it yet.
      bool takes_next_behind = true;
      for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
        if (!scan.measured(k)) {
          // No return through a specular surface: the beam went into the reflection and never
          // came back; it says nothing about the space behind the surface.
          if (scan.range_mm[k] == StoredScan::kNoObject && behind_here == kMirrorAffected)
            labels[k] = kMirrorAffected;
          continue;
        }
        const double r = scan.range(k);
        if (r < crossing - o.surface_band) {
          takes_next_behind = false;
          continue;
        }
        const bool on = r <= crossing + o.surface_band;
        if (on && in_corner && !isSurfaceLabel(labels[k])) continue;
        const uint8_t verdict = on ? on_label : behind_here;
        if (labels[k] == kNoise || verdictRank(verdict) > verdictRank(labels[k]))
          labels[k] = verdict;
        if (!evidence) continue;
        if (on && on_return < 0) {
          on_return = static_cast<int>(k);
          observed = true;
          if (scan.intensity[k] > 0) {
            const double s_eff = std::max(r, 0.7);
            (*evidence)[s].log_cos.push_back(std::log(facing));
            (*evidence)[s].log_intensity.push_back(std::log(scan.intensity[k] * s_eff * s_eff));
          }
        } else if (!on) {
          strongest_behind = std::max<int>(strongest_behind, scan.intensity[k]);
          // The reflected-points test takes the first return behind the surface of beams that
          // met it first and not at grazing incidence. Grazing beams see a reflection behind
          // any surface, glass too; through another pane, before or after this one, a beam may
          // bring back a reflection from beyond both (a pane facing a metal panel across a
          // glass case: mirrored twice, the room's walls line up again). Each made glass look
          // specular.
          if (!grazing && takes_next_behind) {
            behind_points.push_back(scan.sensor_pose.apply(r * d));
            takes_next_behind = false;
          }
        }
      }
      // I2 is the strongest return behind the surface: behind a glass pane the next echo may
      // be another pane, the object comes after it.
      if (evidence && on_return >= 0 && strongest_behind >= 0 && !grazing) {
        sum_first += scan.intensity[on_return];
        sum_second += strongest_behind;
        ++factor_beams;
      }
    }
    if (!evidence) continue;
    Evidence& e = (*evidence)[s];
    e.observations += observed;
    if (factor_beams >= o.min_factor_beams && sum_first > 0)
      e.factors.push_back(sum_second / sum_first);
    if (static_cast<int>(behind_points.size()) >= o.min_reflected_points)
      e.behind.emplace_back(scan_index, std::move(behind_points));
  }
}

// Global lines through the pooled candidates, as segments split at gaps.
std::vector<GlobalSurface> findSurfaces(const std::vector<Eigen::Vector2d>& cells,
                                        const PostFilterOptions& o) {
  std::vector<GlobalSurface> found;
  if (static_cast<int>(cells.size()) < o.min_surface_cells) return found;
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(cells.size());
  for (const Eigen::Vector2d& c : cells) cloud->push_back(pcl::PointXYZ(c.x(), c.y(), 0.0f));
  std::vector<int> remaining(cells.size());
  for (size_t i = 0; i < remaining.size(); ++i) remaining[i] = static_cast<int>(i);
  for (int attempt = 0; attempt < 3 * o.max_surfaces; ++attempt) {
    if (static_cast<int>(remaining.size()) < o.min_surface_cells ||
        static_cast<int>(found.size()) >= o.max_surfaces)
      break;
    pcl::SampleConsensusModelLine<pcl::PointXYZ>::Ptr model(
        new pcl::SampleConsensusModelLine<pcl::PointXYZ>(cloud, remaining));
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, o.ransac_threshold);
    ransac.setMaxIterations(o.ransac_iterations);
    std::vector<int> inliers;
    if (!ransac.computeModel()) break;
    ransac.getInliers(inliers);
    if (static_cast<int>(inliers.size()) < o.min_surface_cells) break;
    const Line line = fitLine(cells, inliers);
    std::vector<std::pair<double, int>> along;
    std::vector<int> rest;
    for (int i : remaining) {
      if (std::abs(line.normal.dot(cells[i] - line.centroid)) <= o.ransac_threshold) {
        along.emplace_back(line.direction.dot(cells[i] - line.centroid), i);
      } else {
        rest.push_back(i);
      }
    }
    remaining.swap(rest);
    std::sort(along.begin(), along.end());
    size_t begin = 0;
    for (size_t i = 1; i <= along.size(); ++i) {
      if (i < along.size() && along[i].first - along[i - 1].first <= o.segment_gap) continue;
      if (static_cast<int>(i - begin) >= o.min_surface_cells) {
        std::vector<int> piece;
        for (size_t j = begin; j < i; ++j) piece.push_back(along[j].second);
        const Line local = fitLine(cells, piece);
        double lo = 1e18, hi = -1e18;
        for (int j : piece) {
          const double s = local.direction.dot(cells[j] - local.centroid);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        GlobalSurface surface;
        surface.start = local.centroid + lo * local.direction;
        surface.end = local.centroid + hi * local.direction;
        found.push_back(surface);
      }
      begin = i;
    }
  }
  return found;
}

// Extends `into` by `other` when both lie on one line and their extents overlap or nearly
// touch; false when they are different surfaces.
bool absorb(GlobalSurface& into, const GlobalSurface& other, const PostFilterOptions& o) {
  const Eigen::Vector2d d = into.direction();
  const Eigen::Vector2d od = other.direction();
  if (std::abs(d.x() * od.y() - d.y() * od.x()) > std::sin(o.merge_angle)) return false;
  if (std::abs(into.normal().dot(0.5 * (other.start + other.end) - into.start)) > o.merge_distance)
    return false;
  const double a = d.dot(other.start - into.start), b = d.dot(other.end - into.start);
  const double lo = std::min(a, b), hi = std::max(a, b);
  if (hi < -o.segment_gap || lo > into.length() + o.segment_gap) return false;
  const Eigen::Vector2d origin = into.start;
  const double length = into.length();
  into.start = origin + std::min(0.0, lo) * d;
  into.end = origin + std::max(length, hi) * d;
  return true;
}

// Refines known surfaces with the newly found ones (ids stay), then joins known surfaces that
// have grown into each other (the lower id stays).
std::vector<GlobalSurface> mergeSurfaces(const std::vector<GlobalSurface>& previous,
                                         const std::vector<GlobalSurface>& found,
                                         const PostFilterOptions& o) {
  std::vector<GlobalSurface> merged = previous;
  uint32_t next_id = 1;
  for (const GlobalSurface& s : previous) next_id = std::max(next_id, s.id + 1);
  for (const GlobalSurface& f : found) {
    bool absorbed = false;
    for (GlobalSurface& m : merged) {
      if ((absorbed = absorb(m, f, o))) break;
    }
    if (!absorbed) {
      GlobalSurface added = f;
      added.id = next_id++;
      merged.push_back(added);
    }
  }
  for (size_t i = 0; i < merged.size(); ++i) {
    for (size_t j = i + 1; j < merged.size();) {
      if (absorb(merged[i], merged[j], o)) {
        merged[i].id = std::min(merged[i].id, merged[j].id);
        merged.erase(merged.begin() + static_cast<std::ptrdiff_t>(j));
      } else {
        ++j;
      }
    }
  }
  return merged;
}

// The returns of all scans whose beams cross the piece [a, b] of a surface line and that lie
// behind it.
void crossingReturns(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                     const Eigen::Vector2d& a, const Eigen::Vector2d& b, double band,
                     std::vector<Eigen::Vector2d>& behind) {
  behind.clear();
  for (const auto& scan : scans) {
    SegmentView view;
    if (!viewSegment(*scan, a, b, view)) continue;
    const Eigen::Vector2d& normal = view.normal;
    const double offset = view.offset;
    const int64_t begin = view.begin, end = view.end;
    const BeamDirections& directions = directionsOf(*scan);
    for (int64_t i = begin; i <= end; ++i) {
      const double facing = normal.dot(directions[i]);
      if (facing < 1e-3) continue;
      const double crossing = offset / facing;
      for (uint32_t k = scan->offsets[i]; k < scan->offsets[i + 1]; ++k) {
        if (!scan->measured(k)) continue;
        const double r = scan->range(k);
        if (r > crossing + band) behind.push_back(scan->sensor_pose.apply(r * directions[i]));
      }
    }
  }
}

// A specular surface goes on where no candidate showed it (metal far from what it reflects
// gives no weak first echo): grow it along its line while the returns behind the next piece,
// mirrored across the line, land on real returns, i.e. are reflections too.
void extendSpecular(const std::vector<std::shared_ptr<const StoredScan>>& scans, double band,
                    const pcl::KdTreeFLANN<pcl::PointXYZ>& real, GlobalSurface& surface) {
  constexpr double kStep = 0.05;
  constexpr double kMaxExtension = 2.0;
  constexpr double kBehindMargin = 0.3;
  std::vector<Eigen::Vector2d> behind;
  std::vector<int> index(1);
  std::vector<float> distance(1);
  for (int side = 0; side < 2; ++side) {
    for (double grown = 0.0; grown < kMaxExtension; grown += kStep) {
      const Eigen::Vector2d outward = side == 0 ? -surface.direction() : surface.direction();
      Eigen::Vector2d& end = side == 0 ? surface.start : surface.end;
      crossingReturns(scans, end, end + kStep * outward, band, behind);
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
        reflections +=
            real.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), 0.0f), 1, index, distance) == 1 &&
            distance[0] <= 0.01f;
      }
      if (reflections < 0.7 * behind.size()) break;
      end += kStep * outward;
    }
  }
}

MaterialEvidence summarise(const Evidence& e, double reflection_fit, int tested) {
  MaterialEvidence m;
  m.observations = e.observations;
  m.reflection_fit = reflection_fit;
  m.reflection_tested = tested;
  const size_t n = e.log_cos.size();
  m.phong_samples = static_cast<int>(n);
  if (n >= 5) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; ++i) {
      sx += e.log_cos[i];
      sy += e.log_intensity[i];
      sxx += e.log_cos[i] * e.log_cos[i];
      sxy += e.log_cos[i] * e.log_intensity[i];
    }
    const double denom = n * sxx - sx * sx;
    if (denom > 1e-12) {
      m.phong_exponent = (n * sxy - sx * sy) / denom;
      const double intercept = (sy - m.phong_exponent * sx) / n;
      double sq = 0;
      for (size_t i = 0; i < n; ++i) {
        const double r = e.log_intensity[i] - intercept - m.phong_exponent * e.log_cos[i];
        sq += r * r;
      }
      m.phong_residual = std::sqrt(sq / n);
    }
  }
  if (!e.factors.empty()) {
    std::vector<double> f = e.factors;
    std::sort(f.begin(), f.end());
    m.intensity_factor = f[f.size() / 2];
    m.intensity_factor_spread = f[f.size() * 3 / 4] - f[f.size() / 4];
    m.factor_scans = static_cast<int>(f.size());
  }
  return m;
}

}  // namespace

const char* materialName(Material material) {
  switch (material) {
    case Material::kMirror:
      return "MIRROR";
    case Material::kGlass:
      return "GLASS";
    case Material::kMetal:
      return "METAL";
    case Material::kUnknown:
      break;
  }
  return "UNKNOWN";
}

bool validate(const PostFilterOptions& o, std::string& error) {
  error.clear();
  const auto check = [&](bool ok, const char* what) {
    if (!ok && error.empty()) error = what;
  };
  check(o.cell_size > 0 && o.cell_size <= 1, "cell_size must be in (0, 1] m");
  check(o.echo_difference > 0, "echo_difference must be > 0");
  check(o.ransac_threshold > 0 && o.ransac_threshold <= 1, "ransac_threshold must be in (0, 1] m");
  check(o.ransac_iterations >= 1, "ransac_iterations must be >= 1");
  check(o.min_surface_cells >= 2, "min_surface_cells must be >= 2");
  check(o.segment_gap > 0, "segment_gap must be > 0");
  check(o.corner_margin >= 0, "corner_margin must be >= 0");
  check(o.surface_band > 0 && o.surface_band <= 1, "surface_band must be in (0, 1] m");
  check(o.angle_threshold >= 0 && o.angle_threshold < M_PI / 2,
        "angle_threshold must be in [0, pi/2)");
  check(o.max_surfaces >= 0, "max_surfaces must be >= 0");
  check(o.max_icp_scans >= 0, "max_icp_scans must be >= 0");
  check(o.icp_max_rms > 0, "icp_max_rms must be > 0");
  return error.empty();
}

Eigen::Vector2d GlobalSurface::reflect(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d n = normal();
  return p - 2.0 * n.dot(p - start) * n;
}

void decideMaterial(const PostFilterOptions& o, GlobalSurface& s) {
  const MaterialEvidence& e = s.evidence;
  const auto clamp01 = [](double v) { return std::clamp(v, 0.0, 1.0); };
  const bool has_factor = e.factor_scans > 0;
  // How clearly the reflected-points test decided, 0 at the threshold, 1 at 0 or 1.
  const double fit_margin =
      e.reflection_fit >= o.reflection_fit_specular
          ? (e.reflection_fit - o.reflection_fit_specular) / (1.0 - o.reflection_fit_specular)
          : (o.reflection_fit_specular - e.reflection_fit) / o.reflection_fit_specular;
  if (e.reflection_tested >= 3) {
    if (e.reflection_fit >= o.reflection_fit_specular) {
      // Specular: what lies behind is the room in the surface. Metal's weak diffuse return
      // comes first and is the stronger one; a mirror's front returns about as much.
      if (has_factor && e.intensity_factor < o.metal_factor) {
        s.material = Material::kMetal;
        s.confidence =
            0.5 + 0.25 * fit_margin + 0.25 * clamp01((o.metal_factor - e.intensity_factor) / 0.3);
      } else {
        s.material = Material::kMirror;
        s.confidence =
            0.5 + 0.25 * fit_margin +
            0.25 * (has_factor ? clamp01(1.0 - std::abs(e.intensity_factor - 1.0) / 0.3) : 0.0);
      }
    } else {
      // Returns behind that are no reflections are real objects seen through the surface.
      s.material = Material::kGlass;
      s.confidence = 0.5 + 0.25 * fit_margin +
                     0.25 * (has_factor ? clamp01((e.intensity_factor - 1.0) / 0.5) : 0.0);
    }
  } else if (has_factor && e.intensity_factor > o.glass_factor) {
    s.material = Material::kGlass;
    s.confidence = 0.25 + 0.25 * clamp01((e.intensity_factor - o.glass_factor) / 0.5);
  } else if (e.phong_samples >= 10 && e.phong_exponent > o.metal_phong_exponent) {
    s.material = Material::kMetal;
    s.confidence = 0.25 + 0.25 * clamp01(e.phong_exponent / (4.0 * o.metal_phong_exponent));
  } else {
    s.material = Material::kUnknown;
    s.confidence = 0.0;
  }
}

void labelAgainstGlobalSurfaces(const StoredScan& scan, const std::vector<GlobalSurface>& surfaces,
                                const PostFilterOptions& options, std::vector<uint8_t>& labels) {
  labelScan(scan, 0, surfaces, options, labels, nullptr);
}

ClassificationRun classify(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                           const std::vector<GlobalSurface>& previous, const PostFilterOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  ClassificationRun run;

  // 1. Global surfaces from the pooled candidates of every stored scan.
  // Pooled: the returns the pre-filter put on a surface, and every first echo with a later
  // one more than echo_difference behind, also where one scan had too few for a surface.
  std::vector<Eigen::Vector2d> candidates;
  for (const auto& scan : scans) {
    for (size_t i = 0; i < scan->beams(); ++i) {
      int first = -1, last = -1;
      for (uint32_t k = scan->offsets[i]; k < scan->offsets[i + 1]; ++k) {
        if (!scan->measured(k) || scan->prefilter_labels[k] == kNoise) continue;
        if (isSurfaceLabel(scan->prefilter_labels[k])) {
          candidates.push_back(scan->point(i, k));
          continue;
        }
        if (first < 0) first = static_cast<int>(k);
        last = static_cast<int>(k);
      }
      if (first >= 0 && scan->range(last) - scan->range(first) > o.echo_difference)
        candidates.push_back(scan->point(i, first));
    }
  }
  run.surfaces = mergeSurfaces(previous, findSurfaces(thin(candidates, o.cell_size), o), o);
  for (GlobalSurface& s : run.surfaces) s.material = Material::kUnknown;

  // 2. Every stored return against the untyped surfaces, collecting the evidence.
  std::vector<Evidence> evidence(run.surfaces.size());
  run.labels.resize(scans.size());
  for (size_t i = 0; i < scans.size(); ++i)
    labelScan(*scans[i], i, run.surfaces, o, run.labels[i], &evidence);

  // 3. Reflected points: behind-surface returns mirrored across the surface and registered
  //    with ICP against the real returns of the history.
  // The target needs coverage, not every scan: at most kTargetScans, evenly spread.
  constexpr size_t kTargetScans = 1000;
  std::vector<Eigen::Vector2d> real;
  const size_t target_stride = std::max<size_t>(1, scans.size() / kTargetScans);
  for (size_t i = 0; i < scans.size(); i += target_stride) {
    const StoredScan& scan = *scans[i];
    const BeamDirections& directions = directionsOf(scan);
    for (size_t b = 0; b < scan.beams(); ++b) {
      // Only beams with one return: a phantom beyond the end of a found surface (or moved there
      // by a pose error) keeps its VALID label but comes after the surface's own return.
      const uint32_t k = scan.offsets[b];
      if (scan.offsets[b + 1] == k + 1 && scan.measured(k) && run.labels[i][k] == kValid)
        real.push_back(scan.sensor_pose.apply(scan.range(k) * directions[b]));
    }
  }
  const std::vector<Eigen::Vector2d> target_points = thin(real, 0.05);
  const PointDensity real_density(real, 0.05);
  Cloud::Ptr target(new Cloud);
  for (const auto& p : target_points) target->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0f));
  pcl::KdTreeFLANN<pcl::PointXYZ>::Ptr tree(new pcl::KdTreeFLANN<pcl::PointXYZ>);
  if (!target->empty()) tree->setInputCloud(target);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr search(new pcl::search::KdTree<pcl::PointXYZ>);
  if (!target->empty()) search->setInputCloud(target);

  for (size_t s = 0; s < run.surfaces.size(); ++s) {
    GlobalSurface& surface = run.surfaces[s];
    const auto& behind = evidence[s].behind;
    int tested = 0, good = 0;
    if (!target->empty() && !behind.empty() && o.max_icp_scans > 0) {
      const size_t step = std::max<size_t>(1, behind.size() / o.max_icp_scans);
      for (size_t j = 0; j < behind.size() && tested < o.max_icp_scans; j += step) {
        Cloud::Ptr source(new Cloud);
        std::vector<int> nearest(1);
        std::vector<float> nearest_sq(1);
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
        for (const auto& p : *source)
          near += tree->nearestKSearch(p, 1, nearest, nearest_sq) == 1 && nearest_sq[0] <= 0.09f;
        if (near < 0.6 * source->size()) continue;
        pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
        icp.setInputSource(source);
        icp.setInputTarget(target);
        icp.setSearchMethodTarget(search, true);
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
        std::vector<int> index(1);
        std::vector<float> distance(1);
        for (const auto& p : aligned) {
          if (tree->nearestKSearch(p, 1, index, distance) == 1 && distance[0] <= 0.01f) {
            ++inliers;
            sq += distance[0];
          }
        }
        const bool fits = inliers >= 0.6 * aligned.size() &&
                          inliers >= on_real + 0.2 * aligned.size() &&
                          std::sqrt(sq / std::max(1, inliers)) <= o.icp_max_rms;
        good += fits && translation <= o.icp_max_translation && rotation <= o.icp_max_rotation;
      }
    }
    surface.evidence =
        summarise(evidence[s], tested > 0 ? static_cast<double>(good) / tested : 0.0, tested);
    decideMaterial(o, surface);
    if (!target->empty() &&
        (surface.material == Material::kMirror || surface.material == Material::kMetal))
      extendSpecular(scans, o.surface_band, *tree, surface);
  }

  // 4. Final labels with the typed surfaces; reflections mapped back to the real object.
  std::vector<Eigen::Vector2d> recovered;
  for (size_t i = 0; i < scans.size(); ++i) {
    labelScan(*scans[i], i, run.surfaces, o, run.labels[i], nullptr);
  }
  for (size_t s = 0; s < run.surfaces.size(); ++s) {
    const GlobalSurface& surface = run.surfaces[s];
    if (surface.material != Material::kMirror && surface.material != Material::kMetal) continue;
    for (const auto& scan_points : evidence[s].behind) {
      for (const auto& p : scan_points.second) recovered.push_back(surface.reflect(p));
    }
  }
  run.recovered = thin(recovered, 0.03);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return run;
}

std::vector<Eigen::Vector2d> layerPoints(
    const std::vector<std::shared_ptr<const StoredScan>>& scans,
    const std::vector<std::vector<uint8_t>>& labels, const std::vector<uint8_t>& wanted,
    double cell) {
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < scans.size() && i < labels.size(); ++i) {
    for (size_t b = 0; b < scans[i]->beams(); ++b) {
      for (uint32_t k = scans[i]->offsets[b]; k < scans[i]->offsets[b + 1]; ++k) {
        if (!scans[i]->measured(k)) continue;
        if (std::find(wanted.begin(), wanted.end(), labels[i][k]) != wanted.end())
          points.push_back(scans[i]->point(b, k));
      }
    }
  }
  return thin(points, cell);
}

bool PassByTrigger::update(const StoredScan& scan) {
  const Eigen::Vector2d position = scan.sensor_pose.translation();
  if (candidates_ > 0) travelled_ += (position - last_position_).norm();
  last_position_ = position;
  int seen = 0;
  for (size_t i = 0; i < scan.beams(); ++i) {
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k) || !isSurfaceLabel(scan.prefilter_labels[k])) continue;
      const Eigen::Vector2d view = scan.point(i, k) - position;
      const double direction = std::atan2(view.y(), view.x());
      if (candidates_ == 0 && seen == 0) {
        first_position_ = position;
        view_min_ = view_max_ = direction;
        travelled_ = 0.0;
      }
      // Viewing directions relative to the first one, so the span never wraps.
      const double relative = view_min_ + normalizeAngle(direction - view_min_);
      view_min_ = std::min(view_min_, relative);
      view_max_ = std::max(view_max_, relative);
      ++seen;
    }
  }
  if (seen > 0) {
    candidates_ += seen;
    quiet_ = 0;
    return false;
  }
  if (candidates_ == 0) return false;
  ++quiet_;
  const bool due = candidates_ >= options_.min_candidates &&
                   view_max_ - view_min_ >= options_.min_view_span &&
                   quiet_ >= options_.quiet_scans && travelled_ >= options_.min_travel;
  if (due) reset();
  return due;
}

void PassByTrigger::reset() {
  candidates_ = 0;
  quiet_ = 0;
  travelled_ = 0.0;
}

}  // namespace reflection_classifier
