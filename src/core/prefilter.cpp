#include "reflection_classifier/prefilter.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_line.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace reflection_classifier {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct LineFit {
  Eigen::Vector2d centroid;
  Eigen::Vector2d direction;
  Eigen::Vector2d normal;
  double offset;
};

// Total least squares through the points (PCA), normal pointing away from the sensor.
LineFit fitLine(const std::vector<Eigen::Vector2f>& points, const std::vector<uint32_t>& indices) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (uint32_t i : indices) centroid += points[i].cast<double>();
  centroid /= static_cast<double>(indices.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (uint32_t i : indices) {
    const Eigen::Vector2d d = points[i].cast<double>() - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  LineFit fit;
  fit.centroid = centroid;
  fit.direction = solver.eigenvectors().col(1);
  fit.normal = solver.eigenvectors().col(0);
  if (fit.normal.dot(centroid) < 0) fit.normal = -fit.normal;
  fit.offset = fit.normal.dot(centroid);
  return fit;
}

}  // namespace

bool validate(const PreFilterOptions& o, std::string& error) {
  const auto check = [&](bool ok, const char* what) {
    if (!ok && error.empty()) error = what;
  };
  error.clear();
  check(o.echo_difference > 0 && o.echo_difference <= 5, "echo_difference must be in (0, 5] m");
  check(o.sparse_threshold > 0 && o.sparse_threshold <= 1, "sparse_threshold must be in (0, 1] m");
  check(o.sparse_window >= 1 && o.sparse_window <= 10, "sparse_window must be in [1, 10]");
  check(o.ransac_threshold > 0 && o.ransac_threshold <= 1, "ransac_threshold must be in (0, 1] m");
  check(o.ransac_iterations >= 1 && o.ransac_iterations <= 100000,
        "ransac_iterations must be in [1, 100000]");
  check(o.ransac_min_points >= 2, "ransac_min_points must be >= 2");
  check(o.min_surface_points >= 2, "min_surface_points must be >= 2");
  check(o.surface_band > 0 && o.surface_band <= 1, "surface_band must be in (0, 1] m");
  check(o.segment_gap > 0, "segment_gap must be > 0");
  check(o.specular_lobe >= 0 && o.specular_lobe < M_PI / 2, "specular_lobe must be in [0, pi/2)");
  check(o.max_surfaces >= 0 && o.max_surfaces <= 100, "max_surfaces must be in [0, 100]");
  return error.empty();
}

void BeamDirections::update(const EchoScan& scan) {
  if (directions_.size() == scan.beams() && angle_min_ == scan.angle_min &&
      angle_increment_ == scan.angle_increment)
    return;
  angle_min_ = scan.angle_min;
  angle_increment_ = scan.angle_increment;
  directions_.resize(scan.beams());
  for (size_t i = 0; i < scan.beams(); ++i) {
    const double a = scan.angle(i);
    directions_[i] = {std::cos(a), std::sin(a)};
  }
}

void computePoints(const EchoScan& scan, const BeamDirections& directions,
                   std::vector<Eigen::Vector2f>& points) {
  points.resize(scan.returns());
  for (size_t i = 0; i < scan.beams(); ++i) {
    const float c = static_cast<float>(directions[i].x()),
                s = static_cast<float>(directions[i].y());
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      points[k] = scan.measured(k) ? Eigen::Vector2f(scan.ranges[k] * c, scan.ranges[k] * s)
                                   : Eigen::Vector2f(kNaN, kNaN);
    }
  }
}

size_t markIsolated(const EchoScan& scan, const std::vector<Eigen::Vector2f>& points,
                    const PreFilterOptions& options, std::vector<uint8_t>& labels) {
  labels.assign(scan.returns(), kValid);
  const int beams = static_cast<int>(scan.beams());
  const float threshold = static_cast<float>(options.sparse_threshold);
  // Neighbouring beams on a surface lie r * increment apart, more at oblique incidence: the
  // allowed distance grows with beam distance so far walls are not mistaken for noise.
  const float spread = 1.5f * static_cast<float>(std::abs(scan.angle_increment));
  size_t noise = 0;
  for (int i = 0; i < beams; ++i) {
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (std::isnan(scan.ranges[k])) {
        labels[k] = kNoise;
        ++noise;
        continue;
      }
      if (!scan.measured(k)) continue;
      const Eigen::Vector2f& p = points[k];
      const float range = scan.ranges[k];
      bool has_neighbour = false;
      for (int distance = 1; distance <= options.sparse_window && !has_neighbour; ++distance) {
        const float allowed = threshold + distance * range * spread;
        const float allowed_sq = allowed * allowed;
        for (int j : {i - distance, i + distance}) {
          if (j < 0 || j >= beams) continue;
          for (uint32_t q = scan.offsets[j]; q < scan.offsets[j + 1]; ++q) {
            if ((points[q] - p).squaredNorm() <= allowed_sq) {  // false for NaN points
              has_neighbour = true;
              break;
            }
          }
          if (has_neighbour) break;
        }
      }
      if (!has_neighbour) {
        labels[k] = kNoise;
        ++noise;
      }
    }
  }
  return noise;
}

void findCandidates(const EchoScan& scan, const std::vector<uint8_t>& labels,
                    const PreFilterOptions& options, std::vector<uint32_t>& candidates) {
  candidates.clear();
  for (size_t i = 0; i < scan.beams(); ++i) {
    int64_t first = -1, last = -1;
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k) || labels[k] == kNoise) continue;
      if (first < 0 || scan.ranges[k] < scan.ranges[first]) first = k;
      if (last < 0 || scan.ranges[k] > scan.ranges[last]) last = k;
    }
    if (first >= 0 && scan.ranges[last] - scan.ranges[first] > options.echo_difference)
      candidates.push_back(static_cast<uint32_t>(first));
  }
}

bool sectorOf(const EchoScan& scan, const SurfaceLine& surface, int64_t& begin, int64_t& end) {
  if (scan.beams() == 0 || scan.angle_increment == 0.0) return false;
  const double half_beam = 0.5 * std::abs(scan.angle_increment);
  double lo = std::atan2(surface.start.y(), surface.start.x());
  double hi = std::atan2(surface.end.y(), surface.end.x());
  if (lo > hi) std::swap(lo, hi);
  double first = (lo - half_beam - scan.angle_min) / scan.angle_increment;
  double last = (hi + half_beam - scan.angle_min) / scan.angle_increment;
  if (first > last) std::swap(first, last);
  begin = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(first)));
  end = std::min<int64_t>(static_cast<int64_t>(scan.beams()) - 1,
                          static_cast<int64_t>(std::floor(last)));
  return begin <= end;
}

namespace {

// Range along beam `i` at which it crosses the surface line; NaN when it never does.
double crossingRange(const BeamDirections& directions, const SurfaceLine& surface, size_t i) {
  const double facing = surface.normal.dot(directions[i]);
  return facing > 1e-6 ? surface.offset / facing : std::numeric_limits<double>::quiet_NaN();
}

// Beams of the sector that reach the surface: they end on it or pass it.
int countSupport(const EchoScan& scan, const BeamDirections& directions, const SurfaceLine& surface,
                 double band) {
  int64_t begin, end;
  if (!sectorOf(scan, surface, begin, end)) return 0;
  int support = 0;
  for (int64_t i = begin; i <= end; ++i) {
    const double crossing = crossingRange(directions, surface, i);
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (scan.measured(k) && scan.ranges[k] >= crossing - band) {
        ++support;
        break;
      }
    }
  }
  return support;
}

}  // namespace

std::vector<SurfaceLine> fitSurfaces(const EchoScan& scan, const BeamDirections& directions,
                                     const std::vector<Eigen::Vector2f>& points,
                                     const std::vector<uint32_t>& candidates,
                                     const PreFilterOptions& options) {
  std::vector<SurfaceLine> surfaces;
  if (static_cast<int>(candidates.size()) < options.ransac_min_points) return surfaces;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(candidates.size());
  for (uint32_t k : candidates) cloud->push_back(pcl::PointXYZ(points[k].x(), points[k].y(), 0.0f));

  std::vector<int> remaining(candidates.size());
  for (size_t i = 0; i < remaining.size(); ++i) remaining[i] = static_cast<int>(i);
  const double threshold = options.ransac_threshold;
  for (int attempt = 0; attempt < 2 * options.max_surfaces + 2; ++attempt) {
    if (static_cast<int>(remaining.size()) < options.ransac_min_points ||
        static_cast<int>(surfaces.size()) >= options.max_surfaces)
      break;
    // PCL seeds its sampler with a fixed value: the same scan gives the same surfaces.
    pcl::SampleConsensusModelLine<pcl::PointXYZ>::Ptr model(
        new pcl::SampleConsensusModelLine<pcl::PointXYZ>(cloud, remaining));
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, threshold);
    ransac.setMaxIterations(options.ransac_iterations);
    std::vector<int> inliers;
    if (!ransac.computeModel()) break;
    ransac.getInliers(inliers);
    if (static_cast<int>(inliers.size()) < options.ransac_min_points) break;

    // Refine by least squares on the inliers, then collect the inliers of the refined line.
    std::vector<uint32_t> members;
    for (int i : inliers) members.push_back(candidates[i]);
    LineFit fit = fitLine(points, members);
    std::vector<std::pair<double, int>> along;  // position on the line, cloud index
    std::vector<int> rest;
    for (int i : remaining) {
      const Eigen::Vector2d p = points[candidates[i]].cast<double>();
      if (std::abs(fit.normal.dot(p) - fit.offset) <= threshold) {
        along.emplace_back(fit.direction.dot(p - fit.centroid), i);
      } else {
        rest.push_back(i);
      }
    }
    remaining.swap(rest);
    std::sort(along.begin(), along.end());

    // Split at gaps: two mirrors on one wall are two surfaces. A gap splits when it is wider
    // than segment_gap and solid: more of its beams end on the line, as on a wall, than pass
    // it, as through glass drop-outs. A specular surface seen near normal
    // incidence returns one strong echo there and no candidates: a gap around the foot of the
    // perpendicular, narrower than the specular lobe, is bridged.
    SurfaceLine line;
    line.normal = fit.normal;
    line.offset = fit.offset;
    const double foot = fit.direction.dot(fit.normal * fit.offset - fit.centroid);
    const auto beamOf = [&](int cloud_index) {
      const uint32_t k = candidates[cloud_index];
      return static_cast<size_t>(std::upper_bound(scan.offsets.begin(), scan.offsets.end(), k) -
                                 scan.offsets.begin() - 1);
    };
    const auto splits = [&](size_t i) {
      if (along[i].first - along[i - 1].first <= options.segment_gap) return false;
      size_t a = beamOf(along[i - 1].second), b = beamOf(along[i].second);
      if (a > b) std::swap(a, b);
      if (foot > along[i - 1].first && foot < along[i].first &&
          (b - a) * std::abs(scan.angle_increment) <= 2.0 * options.specular_lobe)
        return false;
      // Beams ending in front of the line (an occluder) say nothing about the surface.
      size_t solid = 0, passing = 0;
      for (size_t beam = a + 1; beam < b; ++beam) {
        const double crossing = crossingRange(directions, line, beam);
        float last = -1.0f;
        for (uint32_t k = scan.offsets[beam]; k < scan.offsets[beam + 1]; ++k) {
          if (scan.measured(k)) last = std::max(last, scan.ranges[k]);
        }
        if (last < 0) continue;
        solid += std::abs(last - crossing) <= options.surface_band;
        passing += last > crossing + options.surface_band;
      }
      return solid > passing;
    };
    size_t begin = 0;
    for (size_t i = 1; i <= along.size(); ++i) {
      if (i < along.size() && !splits(i)) continue;
      if (static_cast<int>(i - begin) >= options.ransac_min_points) {
        std::vector<uint32_t> piece;
        for (size_t j = begin; j < i; ++j) piece.push_back(candidates[along[j].second]);
        const LineFit local = fitLine(points, piece);
        SurfaceLine surface;
        surface.normal = local.normal;
        surface.offset = local.offset;
        surface.inliers = static_cast<int>(piece.size());
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (uint32_t k : piece) {
          const double s = local.direction.dot(points[k].cast<double>() - local.centroid);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        surface.start = local.centroid + lo * local.direction;
        surface.end = local.centroid + hi * local.direction;
        if (std::atan2(surface.start.y(), surface.start.x()) >
            std::atan2(surface.end.y(), surface.end.x()))
          std::swap(surface.start, surface.end);
        surface.support = countSupport(scan, directions, surface, options.surface_band);
        if (surface.support >= options.min_surface_points) surfaces.push_back(surface);
      }
      begin = i;
    }
  }
  return surfaces;
}

void labelAgainstSurfaces(const EchoScan& scan, const BeamDirections& directions,
                          const std::vector<SurfaceLine>& surfaces, double band,
                          std::vector<uint8_t>& labels) {
  for (const SurfaceLine& surface : surfaces) {
    int64_t begin, end;
    if (!sectorOf(scan, surface, begin, end)) continue;
    for (int64_t i = begin; i <= end; ++i) {
      const double crossing = crossingRange(directions, surface, i);
      if (std::isnan(crossing)) continue;  // the beam runs parallel to or away from the surface
      for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
        if (!scan.measured(k)) continue;
        const double r = scan.ranges[k];
        uint8_t verdict;
        if (r < crossing - band) {
          continue;  // in front: stays what it is
        } else if (r <= crossing + band) {
          verdict = surface.on_label;
        } else {
          verdict = surface.behind_label;
        }
        if (labels[k] == kNoise || verdictRank(verdict) > verdictRank(labels[k]))
          labels[k] = verdict;
      }
    }
  }
}

void mappingRanges(const EchoScan& scan, const std::vector<uint8_t>& labels,
                   std::vector<float>& ranges) {
  ranges.assign(scan.beams(), std::numeric_limits<float>::infinity());
  for (size_t i = 0; i < scan.beams(); ++i) {
    bool dropped = false;
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k)) {
        dropped |=
            !keptForMapping(labels[k]) && labels[k] != kNoise;  // e.g. no return from a mirror
        continue;
      }
      if (keptForMapping(labels[k])) {
        ranges[i] = std::min(ranges[i], scan.ranges[k]);
      } else {
        dropped = true;
      }
    }
    if (dropped && std::isinf(ranges[i])) ranges[i] = std::numeric_limits<float>::quiet_NaN();
  }
}

void PreFilter::process(const EchoScan& scan, PreFilterResult& result) {
  directions_.update(scan);
  computePoints(scan, directions_, points_);
  result.noise = markIsolated(scan, points_, options_, result.labels);
  findCandidates(scan, result.labels, options_, candidates_);
  result.candidates = candidates_.size();
  result.surfaces = fitSurfaces(scan, directions_, points_, candidates_, options_);
  labelAgainstSurfaces(scan, directions_, result.surfaces, options_.surface_band, result.labels);
  labelAgainstSurfaces(scan, directions_, known_, options_.surface_band, result.labels);
}

}  // namespace reflection_classifier
