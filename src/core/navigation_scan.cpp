#include "reflection_classifier/navigation_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reflection_classifier/chain.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Per beam the nearest crossing of a surface within the scanner's range; +inf for none. Only
// the beams of each surface's sector are tried: a scan has a thousand beams, a surface a few
// dozen of them.
std::vector<double> nearestCrossings(const EchoScan& scan,
                                     const std::vector<SurfaceLine>& surfaces) {
  std::vector<double> nearest(scan.beams(), std::numeric_limits<double>::infinity());
  for (const SurfaceLine& surface : surfaces) {
    int64_t begin, end;
    if (!beamSector(scan.angle_min, scan.angle_increment, scan.beams(), surface.start, surface.end,
                    begin, end))
      continue;
    for (int64_t i = begin; i <= end; ++i) {
      const double angle = scan.angle(static_cast<size_t>(i));
      const double r = crossingRange({std::cos(angle), std::sin(angle)}, surface);
      // A crossing the scanner could not have measured says nothing REP-117 can carry: closer
      // than range_min the sensor stands on the pane, beyond range_max "nothing within range"
      // is what the beam reports anyway.
      if (r >= scan.range_min && r <= scan.range_max) nearest[i] = std::min(nearest[i], r);
    }
  }
  return nearest;
}

// Surfaces closer to parallel than this meet nowhere near their ends (sine, 20 deg).
constexpr double kMinCornerSine = 0.34;
// m the closed ends reach past their corner.
constexpr double kCornerOverlap = 0.01;

}  // namespace

NavigationScanOptions navigationScanOptions(const PostFilterOptions& options) {
  NavigationScanOptions navigation;
  navigation.band = options.surface_band;
  navigation.corner = options.corner_margin;
  return navigation;
}

std::vector<SurfaceLine> closeCorners(std::vector<SurfaceLine> surfaces, double corner) {
  for (size_t a = 0; a < surfaces.size(); ++a) {
    for (size_t b = a + 1; b < surfaces.size(); ++b) {
      SurfaceLine& p = surfaces[a];
      SurfaceLine& q = surfaces[b];
      const Eigen::Vector2d dp = p.end - p.start, dq = q.end - q.start;
      const double denominator = cross(dp, dq);
      if (!(std::abs(denominator) > kMinCornerSine * dp.norm() * dq.norm())) continue;
      // Where the two lines meet; the ends move along their own lines, so each stays on it.
      const Eigen::Vector2d meet = p.start + cross(q.start - p.start, dq) / denominator * dp;
      Eigen::Vector2d& pe = (p.start - meet).norm() < (p.end - meet).norm() ? p.start : p.end;
      Eigen::Vector2d& qe = (q.start - meet).norm() < (q.end - meet).norm() ? q.start : q.end;
      if ((pe - meet).norm() > corner || (qe - meet).norm() > corner) continue;
      // A little past the corner, as its frame is: ending exactly at it, the two would leave a
      // beam through the corner point a way out between them.
      pe = meet + kCornerOverlap * (&pe == &p.start ? -dp : dp).normalized();
      qe = meet + kCornerOverlap * (&qe == &q.start ? -dq : dq).normalized();
    }
  }
  return surfaces;
}

double crossingRange(const Eigen::Vector2d& direction, const SurfaceLine& surface) {
  const Eigen::Vector2d along = surface.end - surface.start;
  const double denominator = cross(direction, along);
  // Parallel to the surface the beam never crosses it (at most runs along it).
  if (std::abs(denominator) < 1e-12) return std::numeric_limits<double>::infinity();
  const double range = cross(surface.start, along) / denominator;
  const double u = cross(surface.start, direction) / denominator;
  return range > 0.0 && u >= 0.0 && u <= 1.0 ? range : std::numeric_limits<double>::infinity();
}

void navigationScan(const EchoScan& scan, const std::vector<uint8_t>& labels,
                    const std::vector<SurfaceLine>& surfaces, const NavigationScanOptions& options,
                    NavigationScan& out) {
  const size_t beams = scan.beams();
  const double band = options.band;
  out.ranges.assign(beams, kInf);
  out.intensities.assign(scan.hasIntensities() ? beams : 0, 0.0f);
  out.at_surfaces = 0;
  // Labels that are not the scan's say nothing about its beams.
  if (labels.size() != scan.returns()) {
    out.ranges.assign(beams, kNaN);
    return;
  }
  const std::vector<double> crossings =
      nearestCrossings(scan, closeCorners(surfaces, options.corner));
  for (size_t i = 0; i < beams; ++i) {
    float real = kInf;
    int64_t taken = -1;      // the return the range comes from
    bool untrusted = false;  // a return that is no obstacle, yet says the beam was not free
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      const float r = scan.ranges[k];
      if (scan.measured(k)) {
        if (!keptAsReal(labels[k])) {
          untrusted = true;
        } else if (r < real) {
          real = r;
          taken = k;
        }
      } else if (!(r == kInf || r > scan.range_max) || !keptAsReal(labels[k])) {
        // An error code, a return closer than range_min, or a "no object" that went into a
        // mirror: not the sensor's word that nothing lies within range.
        untrusted = true;
      }
    }
    const double crossing = crossings[i];
    if (std::isfinite(crossing) && !(real <= crossing + band)) {
      out.ranges[i] = static_cast<float>(crossing);
      ++out.at_surfaces;
    } else if (taken >= 0) {
      out.ranges[i] = real;
      if (!out.intensities.empty()) out.intensities[i] = scan.intensities[taken];
    } else if (untrusted) {
      out.ranges[i] = kNaN;
    }
  }
}

void navigationScan(const EchoScan& scan, const std::vector<uint8_t>& labels,
                    const std::vector<GlobalSurface>& surfaces, const Pose2D& sensor_pose,
                    const NavigationScanOptions& options, NavigationScan& out) {
  navigationScan(scan, labels, surfacesInSensorFrame(surfaces, sensor_pose), options, out);
}

}  // namespace reflection_classifier
