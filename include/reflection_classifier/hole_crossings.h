// Where beams pass through a straight wall without a return on it: the cue a mirror gives when
// it is seen only from afar. Near normal incidence a mirror answers like a wall; a few degrees
// off it sends the beam on, and the return comes from the room in the mirror, far behind the
// wall's line, with no echo on the mirror first. The echo-difference candidates miss such a
// mirror; its hole in the wall, with the phantom room behind it, is what a scan shows.
// ROS-free (Eigen only).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "reflection_classifier/history.h"

namespace reflection_classifier {

struct HoleCrossing {
  Eigen::Vector2d point;  // in the fixed frame
  // No return at all: the beam went where nothing answers. Through a doorway or a pane the room
  // behind answers; from a mirror whose image lies beyond the scanner's reach nothing does.
  bool silent = false;
  double facing = 0.0;  // |cos| of the angle of incidence on the wall's line
  // The wall returns either side of the gap, in the fixed frame.
  Eigen::Vector2d left_flank = Eigen::Vector2d::Zero(), right_flank = Eigen::Vector2d::Zero();
};

// Where the beams of `scan` cross the line of a wall they pass through: a
// run of at least three beams with no return, or with returns well behind the line, between
// two straight stretches of that wall on one line, the gap 0.3 to 3 m long and seen at least
// `min_facing` (rad) off grazing. Front returns the pre-filter took for noise are not walls.
std::vector<HoleCrossing> holeCrossings(const StoredScan& scan, double min_facing);

}  // namespace reflection_classifier
