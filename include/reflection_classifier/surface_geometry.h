// Geometry both filters share: a line through points, a segment's extent along it, the beams of
// a scan that may cross a segment, and the in-front / on / behind verdict of a return.
// ROS-free (Eigen only).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {

// A straight line: points p with normal.dot(p) == offset; `direction` is along it.
struct LineFit {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();
  double offset = 0.0;
};

// Total least squares (PCA) through points[indices]; the normal points away from the origin of
// the points' frame (the sensor, for sensor-frame points). At least two distinct points.
LineFit fitLine(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& indices);

// The piece of `line` that points[indices] cover: the end points of their projections.
void segmentEnds(const LineFit& line, const std::vector<Eigen::Vector2d>& points,
                 const std::vector<int>& indices, Eigen::Vector2d& start, Eigen::Vector2d& end);

// Whether a scan's angles can be turned into beam numbers: finite, angle_min within a few turns
// and an increment large enough that no beam number overflows. Angles beyond that come from no
// scanner, and the casts to a beam number would be undefined.
bool beamAnglesUsable(double angle_min, double angle_increment);

// Beams [begin, end] of a scan (angle_min, angle_increment, beams) whose footprint, half a
// beam either side of its direction, reaches between the sensor-frame end points a and b.
// False when none does, the segment spans more than half a turn, or the scan geometry is
// degenerate (zero, non-finite or absurd angles).
bool beamSector(double angle_min, double angle_increment, size_t beams, const Eigen::Vector2d& a,
                const Eigen::Vector2d& b, int64_t& begin, int64_t& end);

// The facing (cosine of the incidence) of a beam within 45 degrees of a surface's normal: the
// near-normal views on which holes and mirror backs are judged, where a beam through a mirror
// goes into the room it shows, not along the wall beside it.
constexpr double kNearNormalFacing = 0.707;

enum class Side : uint8_t { kInFront, kOn, kBehind };

// Where a return at `range` lies relative to a surface its beam crosses at `crossing`.
inline Side sideOf(double range, double crossing, double band) {
  return range < crossing - band    ? Side::kInFront
         : range <= crossing + band ? Side::kOn
                                    : Side::kBehind;
}

// A surface's verdict on a return: it replaces NOISE and any weaker verdict (verdictRank).
inline void applyVerdict(uint8_t verdict, uint8_t& label) {
  if (label == kNoise || verdictRank(verdict) > verdictRank(label)) label = verdict;
}

}  // namespace reflection_classifier
