// The surfaces a run found, scored against the world's reflective segments: which real surfaces
// were found whole (both ends within a tolerance) with the right material, and which reported
// surfaces are spurious (on no reflective segment, or a second report of one). ROS-free.
#pragma once

#include <string>
#include <vector>

#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/global_surface.h"

namespace reflection_classifier {
namespace evaluation {

struct SurfaceOutcome {
  int segment = -1;  // index into world.segments
  reflection_classifier::Material truth = reflection_classifier::Material::kUnknown;
  bool reported = false;  // some surface found lies on it
  reflection_classifier::Material material = reflection_classifier::Material::kUnknown;
  double end_error = 0.0;  // m, the larger of the two ends' errors of the best report
  bool found = false;      // reported, right material, both ends within the tolerance
  int report = -1;         // index of the best report into the reports, -1 when none
};

struct SurfaceScore {
  std::vector<SurfaceOutcome> real;  // the reflective segments that count
  size_t found = 0;
  size_t spurious = 0;
  size_t reported = 0;
};

// m: the larger of the two ends' distances from the segment's ends, paired either way round.
double endError(const GlobalSurface& report, const emulator::Segment& segment);

// `counted`: per segment of the world, whether it counts (a segment the robot never saw well
// enough cannot be asked for); segments that are not reflective never count. A report lies on a
// segment when parallel within 0.1 (sine) and its middle within 0.1 m of the line and overlaps
// it; each report goes to the segment it overlaps most.
SurfaceScore scoreSurfaces(const emulator::World& world, const std::vector<bool>& counted,
                           const std::vector<GlobalSurface>& reports, double end_tolerance = 0.15);

}  // namespace evaluation
}  // namespace reflection_classifier
