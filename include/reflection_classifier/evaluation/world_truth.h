// What the emulator's world says a filter should find: the material class of a segment and
// whether a found line or point lies on the world. Used to score results against the truth
// (tests, the demo). ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/material.h"
#include "reflection_classifier/occupancy_map.h"

namespace reflection_classifier {
namespace evaluation {

// The post-filter's material class of a segment; kUnknown for diffuse (not reflective) ones.
reflection_classifier::Material truthMaterial(const emulator::Segment& segment);

// Length (m) of the line start-end lying on the segment: parallel within `max_direction`
// (sine of the angle), its midpoint within `max_distance` of the segment's line; 0 otherwise.
double overlapOnSegment(const emulator::Segment& segment, const Eigen::Vector2d& start,
                        const Eigen::Vector2d& end, double max_distance = 0.05,
                        double max_direction = 0.05);

// The segment the line lies on with the largest overlap, nullptr when none. A reflective segment
// wins over a diffuse one unless the diffuse one overlaps kFaceMargin more: the two faces of a
// free-standing mirror (its diffuse back 3 cm behind) both lie under a surface found on it, and
// which overlapped more was chance.
const emulator::Segment* segmentUnder(const emulator::World& world, const Eigen::Vector2d& start,
                                      const Eigen::Vector2d& end, double max_distance = 0.05,
                                      double max_direction = 0.05);

// Distance (m) from a point to the nearest segment of the world.
double distanceToWorld(const emulator::World& world, const Eigen::Vector2d& point);

// Occupied cells of a map, and those of them farther than `max_distance` (m) from every segment
// of the world: phantoms behind mirrors, clutter, smear from pose errors.
struct MapScore {
  size_t occupied = 0, off_world = 0;
};
MapScore scoreMap(const OccupancyMap& map, const emulator::World& world, double max_distance = 0.1);

// A share counted against the truth: of `total` cases, `hits` went right; 1 when there were none.
struct TruthShare {
  size_t hits = 0, total = 0;
  void add(bool hit) {
    hits += hit;
    ++total;
  }
  double value() const { return total ? static_cast<double>(hits) / total : 1.0; }
};

}  // namespace evaluation
}  // namespace reflection_classifier
