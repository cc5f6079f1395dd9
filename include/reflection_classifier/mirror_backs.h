// Free-standing mirrors that give no front return. From behind, such a mirror is a wall the
// history sees again and again (its diffuse back); from the front, beams cross that wall's line
// and come back from the room in the mirror, metres behind it. No echo difference marks it and
// no wall either side frames it as a hole. A real wall stops beams from both sides, a phantom
// wall in an unfound mirror's room lets them through from both, and so does a pane: only a
// mirror's back is solid from one side alone. ROS-free (Eigen only).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/history.h"

namespace reflection_classifier {

// Beams that cross a line segment within 45 degrees of its normal, by the side of the line
// their sensor was on (0: the side normal() points to). `stopped`: the first return lies on the
// line; `passed`: none, or the first lies well behind it. Beams with a return in front of the
// line say nothing. `silent`: those of `passed` with no return at all.
struct SidedCrossings {
  int stopped[2] = {0, 0};
  int passed[2] = {0, 0};
  int silent[2] = {0, 0};
};

// How many stored scans a mirror-back search looks at.
constexpr size_t kMirrorBackScans = 300;

// The stored scans a mirror-back search looks at: at most `max_scans`, evenly spread.
std::vector<std::shared_ptr<const StoredScan>> sampleScans(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, size_t max_scans);

// Where beams of `scans` cross a thin solid wall (cells where the pre-filter's VALID single
// returns of those scans were seen again and again) well before their own first return. Walls
// run alongside at grazing incidence make no crossing: the beam stays within the wall's cells.
// In scan order, the scans spread over `threads` threads (scan_blocks.h).
std::vector<Eigen::Vector2d> wallPassings(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, int threads = 1);

// How the beams of `scans` cross `line` (its last 0.1 m at either end left out); a return
// within `band` of the crossing lies on the line.
SidedCrossings sidedCrossings(const GlobalSurface& line,
                              const std::vector<std::shared_ptr<const StoredScan>>& scans,
                              double band);

// Whether the crossings are a mirror's back: from one side nine beams in ten pass, from the
// other nine in ten stop, with at least 500 passing and 200 stopped beams (over
// kMirrorBackScans scans; lines beside panes reached 340 passing beams).
bool solidFromOneSide(const SidedCrossings& crossings);

}  // namespace reflection_classifier
