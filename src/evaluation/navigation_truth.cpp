#include "reflection_classifier/evaluation/navigation_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reflection_classifier {
namespace evaluation {

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double distanceToSegment(const Eigen::Vector2d& p, const GlobalSurface& s) {
  const Eigen::Vector2d v = s.end - s.start;
  const double t = std::clamp(v.dot(p - s.start) / std::max(v.squaredNorm(), 1e-12), 0.0, 1.0);
  return (s.start + t * v - p).norm();
}

// The nearest segment the ray meets among those `counts` accepts.
template <typename Counts>
WorldHit firstHitOf(const emulator::World& world, const Eigen::Vector2d& origin,
                    const Eigen::Vector2d& direction, Counts counts) {
  WorldHit hit{-1, std::numeric_limits<double>::infinity()};
  for (size_t k = 0; k < world.segments.size(); ++k) {
    const emulator::Segment& s = world.segments[k];
    if (!counts(s)) continue;
    const Eigen::Vector2d along = s.to - s.from, w = s.from - origin;
    const double denominator = cross(direction, along);
    if (std::abs(denominator) < 1e-12) continue;
    const double range = cross(w, along) / denominator;
    const double u = cross(w, direction) / denominator;
    if (range > 1e-9 && u >= 0.0 && u <= 1.0 && range < hit.range)
      hit = {static_cast<int>(k), range};
  }
  return hit;
}

// Where the straight beam from `sensor` to `point` first crosses one of `surfaces` more than
// `band` short of the point: behindASurface's test, and where; false when it crosses none.
bool firstCrossingBefore(const Eigen::Vector2d& point, const Eigen::Vector2d& sensor,
                         const std::vector<GlobalSurface>& surfaces, double band,
                         Eigen::Vector2d& crossing, Eigen::Vector2d& along) {
  const Eigen::Vector2d beam = point - sensor;
  const double length = beam.norm();
  double nearest = std::numeric_limits<double>::infinity();
  for (const GlobalSurface& s : surfaces) {
    const Eigen::Vector2d e = s.end - s.start, w = s.start - sensor;
    const double denominator = cross(beam, e);
    if (std::abs(denominator) < 1e-12) continue;
    const double t = cross(w, e) / denominator, u = cross(w, beam) / denominator;
    if (u >= 0.0 && u <= 1.0 && t > 0.0 && t * length < length - band && t < nearest) {
      nearest = t;
      crossing = sensor + t * beam;
      along = s.direction();
    }
  }
  return std::isfinite(nearest);
}

// Whether a typed known surface lies on `point`, along the segment of direction `along`.
bool knownOn(const std::vector<GlobalSurface>& typed, const Eigen::Vector2d& point,
             const Eigen::Vector2d& along, double tolerance) {
  return std::any_of(typed.begin(), typed.end(), [&](const GlobalSurface& s) {
    return onSurface(point, s, tolerance) && std::abs(cross(s.direction(), along)) < 0.1;
  });
}

}  // namespace

WorldHit firstWorldHit(const emulator::World& world, const Eigen::Vector2d& origin,
                       const Eigen::Vector2d& direction) {
  return firstHitOf(world, origin, direction, [](const emulator::Segment&) { return true; });
}

WorldHit firstOpaqueHit(const emulator::World& world, const Eigen::Vector2d& origin,
                        const Eigen::Vector2d& direction) {
  return firstHitOf(world, origin, direction, [](const emulator::Segment& s) {
    return truthMaterial(s) != Material::kGlass;
  });
}

std::vector<GlobalSurface> worldSurfaces(const emulator::World& world, bool specular, bool glass) {
  std::vector<GlobalSurface> surfaces;
  for (const emulator::Segment& segment : world.segments) {
    const Material m = truthMaterial(segment);
    if ((specular && isSpecular(m)) || (glass && m == Material::kGlass)) {
      GlobalSurface s;
      s.start = segment.from;
      s.end = segment.to;
      s.material = m;
      surfaces.push_back(s);
    }
  }
  return surfaces;
}

void scoreNavigationScan(const emulator::World& world, const Pose2D& sensor, double angle_min,
                         double angle_increment, const std::vector<float>& ranges,
                         const std::vector<float>& unshortened,
                         const std::vector<GlobalSurface>& known, double tolerance,
                         NavigationScore& score) {
  const std::vector<GlobalSurface> specular = worldSurfaces(world, true, false);
  const std::vector<GlobalSurface> reflective = worldSurfaces(world, true, true);
  std::vector<GlobalSurface> typed;
  for (const GlobalSurface& s : known)
    if (s.material != Material::kUnknown && s.length() > 0.0) typed.push_back(s);
  const Eigen::Vector2d origin = sensor.translation();
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double angle = sensor.yaw + angle_min + angle_increment * i;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    const float r = ranges[i];
    const WorldHit hit = firstWorldHit(world, origin, direction);
    if (hit.segment >= 0 && truthMaterial(world.segments[hit.segment]) != Material::kUnknown) {
      const emulator::Segment& segment = world.segments[hit.segment];
      const Eigen::Vector2d on = origin + hit.range * direction;
      const Eigen::Vector2d along = (segment.to - segment.from).normalized();
      // A known surface on this segment: at a corner the next pane's surface is near the
      // point too, but a beam crossing this pane never crosses it.
      const bool is_known = knownOn(typed, on, along, tolerance);
      // Stopped where the surface is: the end within the tolerance of it. Along a beam near
      // grazing incidence a centimetre of placement error moves the crossing ten.
      if (is_known) {
        GlobalSurface as_surface;
        as_surface.start = segment.from;
        as_surface.end = segment.to;
        score.stopped_at_surface.add(
            std::isfinite(r) &&
            distanceToSegment(origin + double(r) * direction, as_surface) <= tolerance);
      }
    }
    if (!std::isfinite(r)) continue;
    const Eigen::Vector2d end = origin + static_cast<double>(r) * direction;
    Eigen::Vector2d crossing, crossed;
    const bool behind = firstCrossingBefore(end, origin, specular, tolerance, crossing, crossed);
    score.behind_specular.add(behind);
    score.behind_known_specular += behind && knownOn(typed, crossing, crossed, tolerance);
    // NaN or +inf without the surfaces count as longer: a surface gave this beam its range.
    if (r >= unshortened[i] - 1e-3f) continue;
    ++score.shortened;
    double nearest = std::numeric_limits<double>::infinity();
    for (const GlobalSurface& s : reflective)
      nearest = std::min(nearest, distanceToSegment(end, s));
    if (!(nearest > tolerance)) continue;
    ++score.shortened_off_surface;
    // Where the beam would have run on: a drop-out on a wall given the wall's range, or one
    // given a range beyond it, is no obstacle in open space.
    score.shortened_into_open += r < firstOpaqueHit(world, origin, direction).range - tolerance;
  }
}

void scoreChainScan(const emulator::World& world, const Pose2D& truth, const EchoScan& scan,
                    const std::vector<uint8_t>& labels, const std::vector<GlobalSurface>& known,
                    const Pose2D& sensor_pose, const NavigationScanOptions& options,
                    double tolerance, NavigationScore& score) {
  NavigationScan navigation, unshortened;
  navigationScan(scan, labels, known, sensor_pose, options, navigation);
  navigationScan(scan, labels, std::vector<SurfaceLine>(), options, unshortened);
  scoreNavigationScan(world, truth, scan.angle_min, scan.angle_increment, navigation.ranges,
                      unshortened.ranges, known, tolerance, score);
}

std::vector<SurfacePoint> surfacePoints(const emulator::World& world, bool specular, bool glass,
                                        double margin, double step) {
  std::vector<SurfacePoint> points;
  for (size_t k = 0; k < world.segments.size(); ++k) {
    const Material m = truthMaterial(world.segments[k]);
    if (!((specular && isSpecular(m)) || (glass && m == Material::kGlass))) continue;
    const Eigen::Vector2d from = world.segments[k].from, along = world.segments[k].to - from;
    const double length = along.norm();
    const Eigen::Vector2d direction = along / length;
    // Counted in steps, not summed: a sum of 0.05 m steps drifts off the last point.
    const int n = static_cast<int>(std::floor((length - 2.0 * margin) / step + 1e-9));
    for (int i = 0; i <= n; ++i)
      points.push_back({static_cast<int>(k), from + (margin + i * step) * direction,
                        Eigen::Vector2d(-direction.y(), direction.x())});
  }
  return points;
}

bool seesDirectly(const emulator::World& world, const Pose2D& sensor, double angle_min,
                  double angle_max, const SurfacePoint& p, double max_range, double min_facing) {
  const Eigen::Vector2d ray = p.point - sensor.translation();
  const double distance = ray.norm();
  if (!(distance > 0.0 && distance <= max_range)) return false;
  const Eigen::Vector2d direction = ray / distance;
  if (std::abs(direction.dot(p.normal)) < min_facing) return false;
  const double angle = normalizeAngle(std::atan2(direction.y(), direction.x()) - sensor.yaw);
  if (angle < angle_min || angle > angle_max) return false;
  const WorldHit hit = firstWorldHit(world, sensor.translation(), direction);
  // The point's own segment, or where it meets the next one at a corner.
  return std::abs(hit.range - distance) < 0.03;
}

size_t phantomCells(const std::vector<Eigen::Vector2d>& cells, const emulator::World& world,
                    const std::vector<Eigen::Vector2d>& sensors, double max_distance) {
  const std::vector<GlobalSurface> specular = worldSurfaces(world, true, false);
  size_t phantoms = 0;
  for (const Eigen::Vector2d& cell : cells) {
    if (distanceToWorld(world, cell) <= max_distance) continue;
    phantoms += std::any_of(sensors.begin(), sensors.end(), [&](const Eigen::Vector2d& sensor) {
      return behindASurface(cell, sensor, specular, max_distance);
    });
  }
  return phantoms;
}

}  // namespace evaluation
}  // namespace reflection_classifier
