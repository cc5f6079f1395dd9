#include "reflection_classifier/evaluation/world_truth.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace reflection_classifier {
namespace evaluation {

// emulator::MaterialPhysics is the emulator's physics; Material is the class the post-filter
// decides.
using SurfaceMaterial = reflection_classifier::Material;

SurfaceMaterial truthMaterial(const emulator::Segment& segment) {
  switch (segment.material.kind) {
    case emulator::MaterialKind::kMirror:
      return SurfaceMaterial::kMirror;
    case emulator::MaterialKind::kMetal:
      return SurfaceMaterial::kMetal;
    case emulator::MaterialKind::kTransparent:
      return SurfaceMaterial::kGlass;
    case emulator::MaterialKind::kDiffuse:
      break;
  }
  return SurfaceMaterial::kUnknown;
}

double overlapOnSegment(const emulator::Segment& segment, const Eigen::Vector2d& start,
                        const Eigen::Vector2d& end, double max_distance, double max_direction) {
  const double length = (segment.to - segment.from).norm();
  if (length <= 0.0 || (end - start).norm() <= 0.0) return 0.0;
  const Eigen::Vector2d d = (segment.to - segment.from) / length;
  const Eigen::Vector2d line = (end - start).normalized();
  if (std::abs(line.x() * d.y() - line.y() * d.x()) > max_direction) return 0.0;
  const Eigen::Vector2d n(-d.y(), d.x());
  if (std::abs(n.dot(0.5 * (start + end) - segment.from)) > max_distance) return 0.0;
  const double a = d.dot(start - segment.from), b = d.dot(end - segment.from);
  return std::max(0.0, std::min(std::max(a, b), length) - std::max(std::min(a, b), 0.0));
}

const emulator::Segment* segmentUnder(const emulator::World& world, const Eigen::Vector2d& start,
                                      const Eigen::Vector2d& end, double max_distance,
                                      double max_direction) {
  constexpr double kFaceMargin = 0.05;  // m
  const auto score = [](const emulator::Segment& segment, double overlap) {
    return truthMaterial(segment) == SurfaceMaterial::kUnknown ? overlap - kFaceMargin : overlap;
  };
  const emulator::Segment* best = nullptr;
  double best_overlap = 0.0;
  for (const emulator::Segment& segment : world.segments) {
    const double overlap = overlapOnSegment(segment, start, end, max_distance, max_direction);
    if (overlap > 0.0 && (!best || score(segment, overlap) > score(*best, best_overlap)))
      best_overlap = overlap, best = &segment;
  }
  return best;
}

double distanceToWorld(const emulator::World& world, const Eigen::Vector2d& point) {
  double best = std::numeric_limits<double>::infinity();
  for (const emulator::Segment& segment : world.segments) {
    const Eigen::Vector2d v = segment.to - segment.from;
    const double t =
        std::clamp(v.dot(point - segment.from) / std::max(v.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (segment.from + t * v - point).norm());
  }
  return best;
}

MapScore scoreMap(const OccupancyMap& map, const emulator::World& world, double max_distance) {
  MapScore score;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      if (map.cells[static_cast<size_t>(y) * map.width + x] != 100) continue;
      ++score.occupied;
      const Eigen::Vector2d centre(map.origin_x + (x + 0.5) * map.resolution,
                                   map.origin_y + (y + 0.5) * map.resolution);
      score.off_world += distanceToWorld(world, centre) > max_distance;
    }
  return score;
}

}  // namespace evaluation
}  // namespace reflection_classifier
