#include "reflection_classifier/surface_labelling.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {

void SurfaceEvidence::join(SurfaceEvidence&& later) {
  phong.merge(later.phong);
  first_returns.merge(later.first_returns);
  factors.insert(factors.end(), later.factors.begin(), later.factors.end());
  behind.insert(behind.end(), std::make_move_iterator(later.behind.begin()),
                std::make_move_iterator(later.behind.end()));
  observations += later.observations;
  later = SurfaceEvidence();
}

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
  if (!(view.offset >= 1e-3)) return false;
  return beamSector(scan.angle_min, scan.angle_increment, scan.beams(), view.a, b, view.begin,
                    view.end);
}

// Whether a return behind glass is the pane's reflection of something the same scan sees
// directly: its mirror image across the surface line (sensor frame, normal . x = offset) lies
// on the first return of a beam pointing there. Glass reflects from about 62 degrees of
// incidence on, before angle_threshold; those reflections were kept as objects seen through
// it. A wall at right angles to the pane mirrors onto itself (below).
bool mirrorImageSeen(const StoredScan& scan, const Eigen::Vector2d& point,
                     const Eigen::Vector2d& normal, double offset, double tolerance) {
  if (scan.angle_increment == 0.0f) return false;
  const Eigen::Vector2d image = point - 2.0 * (normal.dot(point) - offset) * normal;
  const long beams = static_cast<long>(scan.beams());
  // The beam just below the direction of p: false outside the scan (or not a number), where
  // the cast is not defined.
  const auto beamBelow = [&](const Eigen::Vector2d& p, long& beam) {
    const double turn = 2.0 * M_PI;
    double angle = std::atan2(p.y(), p.x()) - scan.angle_min;
    if (scan.angle_increment > 0) angle = std::fmod(std::fmod(angle, turn) + turn, turn);
    const double at = std::floor(angle / scan.angle_increment);
    if (!(at >= -1.0 && at <= static_cast<double>(beams))) return false;
    beam = static_cast<long>(at);
    return true;
  };
  long below;
  if (!beamBelow(image, below)) return false;
  const BeamDirections& directions = scan.directions();
  // The first return of beam b as a point.
  const auto firstReturn = [&](long b, Eigen::Vector2d& p) {
    if (b < 0 || b >= beams) return false;
    const uint32_t k = scan.firstReturn(static_cast<size_t>(b));
    if (scan.echoes(b) == 0 || !scan.measured(k)) return false;
    p = scan.range(k) * directions[b];
    return true;
  };
  // The surface the two beams either side of the image see, where the image's ray meets it:
  // at grazing incidence one beam's step moves the return along a wall by tens of centimetres.
  Eigen::Vector2d p0, p1;
  if (!firstReturn(below, p0) || !firstReturn(below + 1, p1) || (p1 - p0).norm() > 0.5)
    return false;
  const Eigen::Vector2d ray = image.normalized(), edge = p1 - p0;
  const double denominator = ray.x() * edge.y() - ray.y() * edge.x();
  if (std::abs(denominator) < 1e-9) return false;
  const double seen_range = (p0.x() * edge.y() - p0.y() * edge.x()) / denominator;
  if (std::abs(seen_range - image.norm()) >= tolerance) return false;
  // That surface running on through the point: a wall at right angles to the pane mirrors onto
  // itself. Its direction from returns a few beams apart (two neighbours 2 cm apart with 1 cm of
  // noise point anywhere); when it runs along the pane's normal (within 25 degrees) and the scan
  // also sees it past the pane's line on the point's side, the point is that wall seen through
  // the pane. A pane's reflection in the next pane of a case lies on that pane's line too, but
  // beyond the corner where it ends.
  constexpr long kSideBeams = 4;
  Eigen::Vector2d left, right;
  const bool wide = firstReturn(below - kSideBeams, left) &&
                    firstReturn(below + 1 + kSideBeams, right) && (left - p0).norm() < 1.0 &&
                    (right - p1).norm() < 1.0;
  const Eigen::Vector2d along = wide ? (right - left).normalized() : edge.normalized();
  if (std::abs(along.dot(normal)) < 0.9) return true;
  const Eigen::Vector2d foot = image - (normal.dot(image) - offset) * normal;
  const Eigen::Vector2d past =
      foot + std::min(0.3, 0.5 * (point - foot).norm()) * (point - foot).normalized();
  long past_beam;
  if (!beamBelow(past, past_beam)) return true;
  for (long b = past_beam - 1; b <= past_beam + 2; ++b) {
    if (b < 0 || b >= beams) continue;
    const uint32_t first = scan.firstReturn(static_cast<size_t>(b));
    for (uint32_t k = first; k < first + scan.echoes(b); ++k)
      if (scan.measured(k) && std::abs(scan.range(k) - past.norm()) < 3.0 * tolerance) return false;
  }
  return true;
}

// Whether the mirror image of `point` (sensor frame) across the surface line lands on the real
// returns of the history while the point itself does not: a reflection of something seen
// elsewhere, also where this scan does not see it (behind the sensor, occluded, between two
// beams' returns). On the training scenes 96 % of the reflections behind glass within 30
// degrees of the plane have their image there, 3 % of the objects seen through it. The image
// may also land on returns seen behind another surface: a plastic screen reflects the room
// behind a glass partition (development seed 91). A point on solidly real returns is a wall seen
// through the pane that also runs on in front of it, where it is its own mirror image (the
// museum's glass cases against walls).
bool imageOnRealReturns(const PoseTransform& to_fixed, const Eigen::Vector2d& point,
                        const Eigen::Vector2d& normal, double offset, const PointDensity& real) {
  constexpr int kImageReturns = 3;   // within 7.5 cm
  constexpr int kSolidReturns = 10;  // as in the reflected-points test
  if (real.around(to_fixed.apply(point)) >= kSolidReturns) return false;
  const Eigen::Vector2d image = point - 2.0 * (normal.dot(point) - offset) * normal;
  return real.aroundWithSecond(to_fixed.apply(image)) >= kImageReturns;
}

void labelScan(const StoredScan& scan, size_t scan_index,
               const std::vector<GlobalSurface>& surfaces, const PostFilterOptions& o,
               const PointDensity* real_returns, PrefilterVerdicts verdicts,
               std::vector<uint8_t>& labels, std::vector<SurfaceEvidence>* evidence) {
  labels.resize(scan.returns());
  for (size_t k = 0; k < labels.size(); ++k) {
    const uint8_t prefilter = scan.prefilterLabel(k);
    const bool kept = prefilter == kNoise || verdicts == PrefilterVerdicts::kKept ||
                      (verdicts == PrefilterVerdicts::kScanOwn && untyped(prefilter) == prefilter);
    labels[k] = kept ? untyped(prefilter) : uint8_t{kValid};
  }
  const double min_facing = std::sin(o.angle_threshold);
  const double test_facing = std::sin(o.reflection_test_angle);
  const PoseTransform to_fixed(scan.sensor_pose);
  for (size_t s = 0; s < surfaces.size(); ++s) {
    const GlobalSurface& surface = surfaces[s];
    const double length = surface.length();
    SegmentView view;
    if (!viewSegment(scan, surface.start, surface.end, view)) continue;
    const double check_facing =
        std::sin(std::max(o.glass_reflection_angle, surface.reflection_angle));
    const Eigen::Vector2d& normal = view.normal;
    const double offset = view.offset;
    // Named fields, not a structured binding: the crossing lambda below captures them.
    const MaterialLabels typed = labelsOf(surface.material);
    const uint8_t on_label = typed.on, behind_label = typed.behind;
    double sum_first = 0.0, sum_second = 0.0;
    int factor_beams = 0;
    bool observed = false;
    std::vector<BehindPoints::Return> steep_points, other_points;
    forEachCrossing(
        scan, view, 0.0,
        [&](size_t beam, uint32_t first, uint32_t next, const Eigen::Vector2d& d, double facing,
            double crossing, double u) {
          // Within angle_threshold of the surface plane even glass reflects: what lies behind
          // is a reflection, whatever the surface is made of (untyped too).
          const bool grazing = facing < min_facing;
          const uint8_t behind_here = grazing ? uint8_t{kMirrorAffected} : behind_label;
          // A beam whose centre passes beside an end still met the surface with part of its
          // angular cell: behind verdicts only, and no evidence. Without them a mirror with exact
          // ends left the phantoms of its edge beams.
          const bool beside = u < 0.0 || u > length;
          // Near the ends the band may hold the adjoining wall: no "on" verdicts there.
          const bool in_corner = u < o.corner_margin || u > length - o.corner_margin;
          int on_return = -1;
          int strongest_behind = -1;
          // Whether the next return behind the surface goes to the reflected-points test: while the
          // beam has met nothing in front of the surface and given no return behind it yet.
          bool takes_next_behind = true;
          for (uint32_t k = first; k < next; ++k) {
            if (!scan.measured(k)) {
              // No return through a specular surface: the beam went into the reflection and never
              // came back; it says nothing about the space behind the surface.
              if (scan.range_mm[k] == StoredScan::kNoObject && behind_here == kMirrorAffected)
                labels[k] = kMirrorAffected;
              continue;
            }
            const double r = scan.range(k);
            const Side side = sideOf(r, crossing, o.surface_band);
            if (side == Side::kInFront) {
              takes_next_behind = false;
              continue;
            }
            const bool on = side == Side::kOn;
            if (on && (beside || (in_corner && !isSurfaceLabel(labels[k])))) continue;
            const bool reflected =
                !on && behind_here == kTransparentAffected && facing < check_facing &&
                ((real_returns &&
                  imageOnRealReturns(to_fixed, r * d, normal, offset, *real_returns)) ||
                 mirrorImageSeen(scan, r * d, normal, offset, o.surface_band));
            applyVerdict(on          ? on_label
                         : reflected ? uint8_t{kMirrorAffected}
                                     : behind_here,
                         labels[k]);
            if (!evidence || beside) continue;
            if (on && on_return < 0) {
              on_return = static_cast<int>(k);
              observed = true;
              if (scan.intensity[k] > 0) {
                const double s_eff = std::max(r, 0.7);
                (*evidence)[s].phong.add(std::log(facing), 0.0,
                                         std::log(scan.intensity[k] * s_eff * s_eff));
              }
            } else if (!on) {
              strongest_behind = std::max<int>(strongest_behind, scan.intensity[k]);
              // The reflected-points test takes the first return behind the surface of beams that
              // met it first and not at grazing incidence. Grazing beams see a reflection behind
              // any surface, glass too; through another pane, before or after this one, a beam may
              // bring back a reflection from beyond both (a pane facing a metal panel across a
              // glass case: mirrored twice, the room's walls line up again). Each made glass look
              // specular. Beams steeper than reflection_test_angle are kept apart as well: glass
              // reflects up to 35 degrees from its plane in the widest physics drawn, where
              // display cases fitted in 3 scans of 10 and were typed metal.
              if (!grazing && takes_next_behind) {
                (facing >= test_facing ? steep_points : other_points)
                    .push_back({static_cast<uint16_t>(beam), static_cast<uint16_t>(k)});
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
            if (scan.intensity[on_return] > 0) {
              SurfaceEvidence& e = (*evidence)[s];
              e.first_returns.add(std::log(facing), std::log(std::max(scan.range(on_return), 0.1)),
                                  std::log(scan.intensity[on_return]));
            }
          }
        });
    if (!evidence) continue;
    SurfaceEvidence& e = (*evidence)[s];
    e.observations += observed;
    if (factor_beams >= o.min_factor_beams && sum_first > 0)
      e.factors.push_back(sum_second / sum_first);
    if (static_cast<int>(steep_points.size() + other_points.size()) >= o.min_reflected_points) {
      BehindPoints behind{scan_index, std::move(steep_points), 0};
      behind.steep = behind.returns.size();
      behind.returns.insert(behind.returns.end(), other_points.begin(), other_points.end());
      e.behind.push_back(std::move(behind));
    }
  }
}

double reflectionAngleOf(const GlobalSurface& surface, const std::vector<BehindPoints>& behind,
                         const std::vector<std::shared_ptr<const StoredScan>>& scans,
                         const PointDensity& real, const PostFilterOptions& o) {
  constexpr double kStep = M_PI / 180.0;
  constexpr int kMinStepReturns = 20;
  constexpr size_t kMaxScans = 300;  // evenly spread: thousands of returns behind a pane
  const double from = o.glass_reflection_angle;
  std::vector<int> returns, images;
  const size_t stride = std::max<size_t>(1, behind.size() / kMaxScans);
  for (size_t i = 0; i < behind.size(); i += stride) {
    const BehindPoints& points = behind[i];
    const StoredScan& scan = *scans[points.scan];
    SegmentView view;
    if (!viewSegment(scan, surface.start, surface.end, view)) continue;
    const PoseTransform to_fixed(scan.sensor_pose);
    const BeamDirections& directions = scan.directions();
    for (const BehindPoints::Return& r : points.returns) {
      const Eigen::Vector2d& d = directions[r.beam];
      const double angle = std::asin(std::clamp(std::abs(view.normal.dot(d)), 0.0, 1.0));
      if (angle < from) continue;
      const size_t step = static_cast<size_t>((angle - from) / kStep);
      if (step >= returns.size()) {
        returns.resize(step + 1, 0);
        images.resize(step + 1, 0);
      }
      const Eigen::Vector2d point = scan.range(r.k) * d;
      ++returns[step];
      images[step] += imageOnRealReturns(to_fixed, point, view.normal, view.offset, real) ||
                      mirrorImageSeen(scan, point, view.normal, view.offset, o.surface_band);
    }
  }
  size_t reflecting = 0;
  while (reflecting < returns.size() && returns[reflecting] >= kMinStepReturns &&
         2 * images[reflecting] >= returns[reflecting])
    ++reflecting;
  return from + static_cast<double>(reflecting) * kStep;
}

void labelAgainstGlobalSurfaces(const StoredScan& scan, const std::vector<GlobalSurface>& surfaces,
                                const PostFilterOptions& options, const PointDensity* real_returns,
                                PrefilterVerdicts verdicts, std::vector<uint8_t>& labels) {
  labelScan(scan, 0, surfaces, options, real_returns, verdicts, labels, nullptr);
}

void refitLine(const std::vector<std::shared_ptr<const StoredScan>>& scans, double band,
               double min_facing, GlobalSurface& surface) {
  constexpr double kReach = 1.0;
  constexpr size_t kMinPoints = 20;
  constexpr size_t kMaxScans = 1000;
  const size_t stride = std::max<size_t>(1, scans.size() / kMaxScans);
  for (int pass = 0; pass < 2; ++pass) {  // the second takes what the first line brought in
    const Eigen::Vector2d a = surface.start - kReach * surface.direction();
    const Eigen::Vector2d b = surface.end + kReach * surface.direction();
    std::vector<Eigen::Vector2d> on;
    for (size_t i = 0; i < scans.size(); i += stride) {
      const auto& scan = scans[i];
      SegmentView view;
      if (!viewSegment(*scan, a, b, view)) continue;
      const PoseTransform to_fixed(scan->sensor_pose);
      forEachCrossing(*scan, view, min_facing,
                      [&](size_t, uint32_t first, uint32_t next, const Eigen::Vector2d& d, double,
                          double crossing, double) {
                        for (uint32_t k = first; k < next; ++k) {
                          if (!scan->measured(k)) continue;
                          const double r = scan->range(k);
                          if (sideOf(r, crossing, band) == Side::kOn)
                            on.push_back(to_fixed.apply(r * d));
                          return;  // the first return only: one in front hides the line
                        }
                      });
    }
    if (on.size() < kMinPoints) return;
    std::vector<int> all(on.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    const LineFit line = fitLine(on, all);
    const auto project = [&](const Eigen::Vector2d& p) {
      return Eigen::Vector2d(p - (line.normal.dot(p) - line.offset) * line.normal);
    };
    const Eigen::Vector2d start = project(surface.start), end = project(surface.end);
    if ((start - surface.start).norm() >= band || (end - surface.end).norm() >= band) return;
    surface.start = start;
    surface.end = end;
  }
}

LineCrossings countCrossings(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                             const Eigen::Vector2d& a, const Eigen::Vector2d& b, double band,
                             double min_facing, double bin, size_t max_scans) {
  LineCrossings counts;
  const double length = (b - a).norm();
  if (!(bin > 0.0) || !(length > 0.0)) return counts;
  const size_t bins = static_cast<size_t>(std::ceil(length / bin));
  counts.on.assign(bins, 0);
  counts.open.assign(bins, 0);
  const size_t stride = std::max<size_t>(1, scans.size() / std::max<size_t>(1, max_scans));
  for (size_t i = 0; i < scans.size(); i += stride) {
    const StoredScan& scan = *scans[i];
    SegmentView view;
    if (!viewSegment(scan, a, b, view)) continue;
    forEachCrossing(scan, view, min_facing,
                    [&](size_t, uint32_t first, uint32_t next, const Eigen::Vector2d&, double,
                        double crossing, double u) {
                      if (u < 0.0 || u >= length) return;
                      const size_t at = std::min(bins - 1, static_cast<size_t>(u / bin));
                      for (uint32_t k = first; k < next; ++k) {
                        if (!scan.measured(k)) continue;
                        const Side side = sideOf(scan.range(k), crossing, band);
                        if (side == Side::kOn) ++counts.on[at];
                        if (side == Side::kBehind) ++counts.open[at];
                        return;  // the first return decides; one in front hides the line
                      }
                      ++counts.open[at];
                    });
  }
  return counts;
}

}  // namespace reflection_classifier
