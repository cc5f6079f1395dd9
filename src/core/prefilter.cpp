#include "reflection_classifier/prefilter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "reflection_classifier/ransac_lines.h"
#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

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

namespace {

// Whether `p` lies within `tolerance` of the line through `a` and `b`, and that line meets p's
// beam at `sin_min` (the sine of the smallest angle) or more: three returns of one surface, not
// a depth jump, which a beam sees at a far smaller angle.
bool continuesLine(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& p,
                   float tolerance, float sin_min) {
  const Eigen::Vector2f d = b - a;
  const float length = d.norm();
  if (!(length > 0.0f)) return false;  // also false for NaN points
  const Eigen::Vector2f u = d / length;
  const Eigen::Vector2f ap = p - a;
  if (std::abs(u.x() * ap.y() - u.y() * ap.x()) > tolerance) return false;
  const float p_range = p.norm();
  return std::abs(u.x() * p.y() - u.y() * p.x()) >= sin_min * p_range;
}

// A return far from every neighbour can still be a surface: a wall seen at grazing incidence
// spaces its returns r * increment / sin(angle) apart. It is, when it continues the line
// through returns of the beams on both sides, or of the two beams on one side.
bool continuesSurface(const EchoScan& scan, const std::vector<Eigen::Vector2f>& points, int i,
                      const Eigen::Vector2f& p, const PreFilterOptions& options) {
  const int beams = static_cast<int>(scan.beams());
  const float tolerance = static_cast<float>(options.sparse_threshold);
  const float sin_min = static_cast<float>(std::sin(options.continuity_angle));
  const auto anyPair = [&](int j, int l) {
    if (j < 0 || l < 0 || j >= beams || l >= beams) return false;
    for (uint32_t a = scan.offsets[j]; a < scan.offsets[j + 1]; ++a)
      for (uint32_t b = scan.offsets[l]; b < scan.offsets[l + 1]; ++b)
        if (continuesLine(points[a], points[b], p, tolerance, sin_min)) return true;
    return false;
  };
  return anyPair(i - 1, i + 1) || anyPair(i - 2, i - 1) || anyPair(i + 1, i + 2);
}

}  // namespace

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
      if (!has_neighbour && !continuesSurface(scan, points, i, p, options)) {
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
  return beamSector(scan.angle_min, scan.angle_increment, scan.beams(), surface.start, surface.end,
                    begin, end);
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
  std::vector<Eigen::Vector2d> candidate_points;
  candidate_points.reserve(candidates.size());
  for (uint32_t k : candidates) candidate_points.push_back(points[k].cast<double>());
  // A scan where nearly every beam is a candidate (three echoes far apart on each) took 0.96 ms
  // with every candidate scoring each hypothesis; scored on at most kScoredCandidates the
  // rounds stay bounded. Emulated scans of the worlds and scenes have at most about 350.
  constexpr int kScoredCandidates = 256;
  RansacLines lines(candidate_points, {options.ransac_threshold, options.ransac_iterations,
                                       options.ransac_min_points, kScoredCandidates});
  LineGroup group;
  const auto beamOf = [&](int index) {
    return static_cast<size_t>(
        std::upper_bound(scan.offsets.begin(), scan.offsets.end(), candidates[index]) -
        scan.offsets.begin() - 1);
  };
  for (int round = 0; round < 2 * options.max_surfaces + 2 &&
                      static_cast<int>(surfaces.size()) < options.max_surfaces && lines.next(group);
       ++round) {
    const LineFit& fit = group.fit;
    const auto& along = group.along;
    // Split at gaps: two mirrors on one wall are two surfaces. A gap splits when it is wider
    // than segment_gap and solid: more of its beams end on the line, as on a wall, than pass
    // it, as through glass drop-outs. A specular surface seen near normal incidence returns one
    // strong echo there and no candidates: a gap around the foot of the perpendicular, narrower
    // than the specular lobe, is bridged.
    SurfaceLine line;
    line.normal = fit.normal;
    line.offset = fit.offset;
    const double foot = fit.direction.dot(fit.normal * fit.offset - fit.centroid);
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
    for (const std::vector<int>& piece : splitRuns(along, options.ransac_min_points, splits)) {
      const LineFit local = fitLine(candidate_points, piece);
      SurfaceLine surface;
      surface.normal = local.normal;
      surface.offset = local.offset;
      surface.inliers = static_cast<int>(piece.size());
      segmentEnds(local, candidate_points, piece, surface.start, surface.end);
      if (std::atan2(surface.start.y(), surface.start.x()) >
          std::atan2(surface.end.y(), surface.end.x()))
        std::swap(surface.start, surface.end);
      surface.support = countSupport(scan, directions, surface, options.surface_band);
      if (surface.support >= options.min_surface_points) surfaces.push_back(surface);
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
        const Side side = sideOf(scan.ranges[k], crossing, band);
        if (side == Side::kInFront) continue;  // stays what it is
        applyVerdict(side == Side::kOn ? surface.on_label : surface.behind_label, labels[k]);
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
