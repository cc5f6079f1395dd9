#include "reflection_classifier/evaluation/map_coverage.h"

#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

uint64_t keyOf(int32_t x, int32_t y) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) | static_cast<uint32_t>(y);
}

// Whether a map cell within `tolerance` of p is occupied (100).
bool occupiedNear(const OccupancyMap& map, const Eigen::Vector2d& p, double tolerance) {
  if (map.resolution <= 0.0) return false;
  const int reach = static_cast<int>(std::ceil(tolerance / map.resolution));
  const int cx = static_cast<int>(std::floor((p.x() - map.origin_x) / map.resolution));
  const int cy = static_cast<int>(std::floor((p.y() - map.origin_y) / map.resolution));
  for (int y = cy - reach; y <= cy + reach; ++y) {
    if (y < 0 || y >= map.height) continue;
    for (int x = cx - reach; x <= cx + reach; ++x) {
      if (x < 0 || x >= map.width) continue;
      if (map.cells[static_cast<size_t>(y) * map.width + x] != 100) continue;
      const Eigen::Vector2d centre(map.origin_x + (x + 0.5) * map.resolution,
                                   map.origin_y + (y + 0.5) * map.resolution);
      if ((centre - p).norm() <= tolerance) return true;
    }
  }
  return false;
}

}  // namespace

void MapCoverage::add(const EchoScan& scan, const std::vector<uint8_t>& truth,
                      const Pose2D& sensor_pose) {
  if (truth.size() != scan.returns()) return;
  for (size_t i = 0; i < scan.beams(); ++i) {
    const double a = scan.angle(i);
    const Eigen::Vector2d direction(std::cos(a), std::sin(a));
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k) || !keptAsReal(truth[k])) continue;
      const Eigen::Vector2d p = sensor_pose.apply(scan.ranges[k] * direction);
      Cell& cell = cells_[keyOf(static_cast<int32_t>(std::floor(p.x() / options_.cell)),
                                static_cast<int32_t>(std::floor(p.y() / options_.cell)))];
      ++cell.real;
      cell.through_glass += truth[k] == kTransparentAffected;
    }
  }
}

void MapCoverage::score(const OccupancyMap& map, TruthShare& all, TruthShare& through_glass) const {
  for (const auto& [key, cell] : cells_) {
    if (cell.real < options_.min_returns) continue;
    const auto x = static_cast<int32_t>(key >> 32), y = static_cast<int32_t>(key & 0xFFFFFFFFu);
    const Eigen::Vector2d centre((x + 0.5) * options_.cell, (y + 0.5) * options_.cell);
    const bool covered = occupiedNear(map, centre, options_.tolerance);
    all.add(covered);
    if (cell.through_glass >= options_.min_returns) through_glass.add(covered);
  }
}

}  // namespace evaluation
}  // namespace reflection_classifier
