// The emulator driven along its world's trajectory, each frame converted into the scan the core
// takes (every step, two echoes, as the driver requests them), with the truth of every return.
// ROS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {
namespace evaluation {

struct EmulatedScan {
  uint64_t index = 0;
  int64_t stamp_ns = 0;  // index scan periods of 25 ms
  EchoScan scan;
  Pose2D sensor_pose;          // the truth
  std::vector<uint8_t> truth;  // per return, in the order of scan.ranges
  // Per return: the reflective world segment it lies on or behind, -1 for ordinary returns.
  std::vector<int> truth_surfaces;
};

// Scan `index` of the model's trajectory.
EmulatedScan emulateScan(const emulator::ScannerModel& model, uint64_t index);

// A scan from an explicit sensor pose with its own noise seed (index and stamp 0).
EmulatedScan emulateScanFrom(const emulator::ScannerModel& model, const Pose2D& sensor_pose,
                             uint64_t noise_seed);

// Scans 0, step, 2 step, ... below `count` in turn; `visit` may move what it keeps out of them.
void emulateDrive(const emulator::ScannerModel& model, uint64_t count, uint64_t step,
                  const std::function<void(EmulatedScan&)>& visit);

}  // namespace evaluation
}  // namespace reflection_classifier
