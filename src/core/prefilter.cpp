#include "reflection_classifier/prefilter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "reflection_classifier/postfilter_options.h"
#include "reflection_classifier/ransac_lines.h"
#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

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

// The line through two returns, tested against others: whether a point lies on it within
// `tolerance`, and whether it meets a beam at `sin_min` (the sine of the smallest angle) or more.
struct ReturnLine {
  Eigen::Vector2f origin, direction;
  bool valid = false;

  ReturnLine(const Eigen::Vector2f& a, const Eigen::Vector2f& b) : origin(a) {
    const Eigen::Vector2f d = b - a;
    const float length = d.norm();
    valid = length > 0.0f;  // also false for NaN points
    direction = valid ? Eigen::Vector2f(d / length) : Eigen::Vector2f::Zero();
  }
  bool holds(const Eigen::Vector2f& p, float tolerance) const {
    const Eigen::Vector2f ap = p - origin;
    return std::abs(direction.x() * ap.y() - direction.y() * ap.x()) <= tolerance;
  }
  bool meetsBeamSteeply(const Eigen::Vector2f& p, float sin_min) const {
    return std::abs(direction.x() * p.y() - direction.y() * p.x()) >= sin_min * p.norm();
  }
};

// A return far from every neighbour can still be a surface: a wall seen at grazing incidence
// spaces its returns r * increment / sin(angle) apart. It is one when it lies on the line
// through returns of two neighbouring beams (one on each side, or the two on one side), that
// line meets its beam at continuity_angle or more, and a third beam beyond them has a return
// on the line too. A mixed pixel between two depths lies on the steep line joining them, but
// the beams beyond lie on the one depth or the other, not on that line.
bool continuesSurface(const EchoScan& scan, const std::vector<Eigen::Vector2f>& points, int i,
                      const Eigen::Vector2f& p, const PreFilterOptions& options) {
  const int beams = static_cast<int>(scan.beams());
  // Half the spacing test's distance: three returns of one wall lie on a line within a few
  // range-noise sigmas; wider, returns beside a glass case's corner joined the pane's line.
  const float tolerance = 0.5f * static_cast<float>(options.sparse_threshold);
  const float sin_min = static_cast<float>(std::sin(options.continuity_angle));
  const auto inside = [&](int j) { return j >= 0 && j < beams; };
  const auto anyOn = [&](const ReturnLine& line, int j) {
    if (!inside(j)) return false;
    for (uint32_t c = scan.offsets[j]; c < scan.offsets[j + 1]; ++c)
      if (line.holds(points[c], tolerance)) return true;
    return false;
  };
  // Beams j and l define the line; `beyond` are the beams one of which must confirm it.
  const auto supported = [&](int j, int l, int beyond_a, int beyond_b) {
    if (!inside(j) || !inside(l)) return false;
    for (uint32_t a = scan.offsets[j]; a < scan.offsets[j + 1]; ++a)
      for (uint32_t b = scan.offsets[l]; b < scan.offsets[l + 1]; ++b) {
        const ReturnLine line(points[a], points[b]);
        if (line.valid && line.holds(p, tolerance) && line.meetsBeamSteeply(p, sin_min) &&
            (anyOn(line, beyond_a) || anyOn(line, beyond_b)))
          return true;
      }
    return false;
  };
  return supported(i - 1, i + 1, i - 2, i + 2) || supported(i - 2, i - 1, i - 3, i - 3) ||
         supported(i + 1, i + 2, i + 3, i + 3);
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

void throughGlassRanges(const EchoScan& scan, const std::vector<uint8_t>& labels,
                        std::vector<float>& through_glass, std::vector<float>& pane) {
  const size_t beams = scan.beams();
  through_glass.assign(beams, std::numeric_limits<float>::infinity());
  pane.assign(beams, kNaN);
  std::vector<float> seen(beams, std::numeric_limits<float>::infinity());
  for (size_t i = 0; i < beams; ++i) {
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k)) continue;
      if (labels[k] == kTransparentAffected)
        seen[i] = std::min(seen[i], scan.ranges[k]);
      else if (labels[k] == kTransparent && !(pane[i] <= scan.ranges[k]))
        pane[i] = scan.ranges[k];  // the first comparison is false for NaN
    }
    if (std::isfinite(pane[i]) && !(pane[i] < seen[i])) pane[i] = kNaN;
  }
  // Glass reflects what a beam meets at less than glass_reflection_angle to its plane: only
  // beams steeper than that show what lies behind it. The pane's angle comes from its echoes
  // in the nearest beams on either side (a pane drops out in some); without them it is unknown
  // and the return stays out.
  constexpr int kPaneReach = 4;
  const double min_sine = std::sin(PostFilterOptions().glass_reflection_angle);
  const auto paneEcho = [&](size_t i, int step) -> int64_t {
    for (int d = 0; d <= kPaneReach; ++d) {
      const int64_t j = static_cast<int64_t>(i) + step * d;
      if (j < 0 || j >= static_cast<int64_t>(beams)) return -1;
      if (std::isfinite(pane[j]) && (d > 0 || step > 0)) return j;
    }
    return -1;
  };
  for (size_t i = 0; i < beams; ++i) {
    if (!std::isfinite(seen[i])) continue;
    const int64_t a = paneEcho(i, -1), b = paneEcho(i, 1);
    if (a < 0 || b < 0 || a == b) continue;
    const Eigen::Vector2d pa =
        pane[a] * Eigen::Vector2d(std::cos(scan.angle(a)), std::sin(scan.angle(a)));
    const Eigen::Vector2d pb =
        pane[b] * Eigen::Vector2d(std::cos(scan.angle(b)), std::sin(scan.angle(b)));
    const Eigen::Vector2d along = (pb - pa).normalized();
    const Eigen::Vector2d beam(std::cos(scan.angle(i)), std::sin(scan.angle(i)));
    if (std::abs(along.x() * beam.y() - along.y() * beam.x()) >= min_sine)
      through_glass[i] = seen[i];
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
