#include "reflection_classifier/global_surface.h"

#include <cmath>

namespace reflection_classifier {

bool onSurface(const Eigen::Vector2d& p, const GlobalSurface& surface, double band) {
  const double along = surface.direction().dot(p - surface.start);
  return along >= 0.0 && along <= surface.length() &&
         std::abs(surface.normal().dot(p - surface.start)) <= band;
}

bool onASurface(const Eigen::Vector2d& p, const std::vector<GlobalSurface>& surfaces, double band) {
  for (const GlobalSurface& s : surfaces)
    if (onSurface(p, s, band)) return true;
  return false;
}

bool behindASurface(const Eigen::Vector2d& point, const Eigen::Vector2d& sensor,
                    const std::vector<GlobalSurface>& surfaces, double band) {
  const Eigen::Vector2d beam = point - sensor;
  const double length = beam.norm();
  if (!(length > band)) return false;
  for (const GlobalSurface& s : surfaces) {
    const Eigen::Vector2d e = s.end - s.start;
    const double denom = beam.x() * e.y() - beam.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d w = s.start - sensor;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;        // along the beam, 0..1
    const double u = (w.x() * beam.y() - w.y() * beam.x()) / denom;  // along the surface
    if (u >= 0.0 && u <= 1.0 && t > 0.0 && t * length < length - band) return true;
  }
  return false;
}

}  // namespace reflection_classifier
