// Test helper: a 6 x 4 m room with a box, first echoes of the emulator from a pose, and a TSD
// grid of the room from six poses.
#pragma once

#include <cstdint>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/scip/device.h"
#include "reflection_classifier/tsd_grid.h"

namespace reflection_classifier {
namespace testing {

inline const char* const kRoom =
    "segments:\n"
    "  - {from: [0, 0], to: [6, 0], material: wall}\n"
    "  - {from: [6, 0], to: [6, 4], material: wall}\n"
    "  - {from: [6, 4], to: [0, 4], material: wall}\n"
    "  - {from: [0, 4], to: [0, 0], material: wall}\n"
    "  - {from: [2.5, 1.5], to: [3.0, 1.5], material: paper}\n"
    "  - {from: [3.0, 1.5], to: [3.0, 2.0], material: paper}\n"
    "  - {from: [3.0, 2.0], to: [2.5, 2.0], material: paper}\n"
    "  - {from: [2.5, 2.0], to: [2.5, 1.5], material: paper}\n"
    "trajectory: {waypoints: [[1, 1]]}\n";

// First echoes of an emulated scan from `pose`, as the mapper takes them.
inline RangeScan firstEchoes(const emulator::ScannerModel& model, const Pose2D& pose,
                             uint64_t seed) {
  emulator::SimulatedScan s;
  model.scanFrom(pose, seed, s);
  RangeScan out;
  for (size_t i = 0; i < s.record.steps(); ++i) {
    out.angles.push_back(static_cast<float>(model.spec().stepAngle(static_cast<int>(i))));
    out.ranges.push_back(scip::rangeOf(s.record.distance_mm[s.record.offsets[i]], model.spec()));
  }
  return out;
}

inline TsdGrid roomGrid(const emulator::ScannerModel& model) {
  TsdGrid grid;
  int seed = 0;
  for (const Pose2D pose : {Pose2D{1, 1, 0}, Pose2D{5, 1, 1.6}, Pose2D{5, 3, 3.1},
                            Pose2D{1, 3, -1.6}, Pose2D{3, 0.7, 0.5}, Pose2D{3, 3.3, -2.5}})
    grid.integrate(firstEchoes(model, pose, seed++), pose);
  return grid;
}

}  // namespace testing
}  // namespace reflection_classifier
