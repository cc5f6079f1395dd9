#include "reflection_classifier/evaluation/emulated_drive.h"

#include <utility>

#include "reflection_classifier/io/scip_scan.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

constexpr int64_t kScanPeriodNs = 25000000;

EmulatedScan converted(const emulator::ScannerModel& model, emulator::SimulatedScan& simulated) {
  scip::DataRequest full;
  full.name = "HE";
  EmulatedScan out;
  scip::toEchoScan(simulated.record, model.spec(), full, out.scan);
  out.sensor_pose = simulated.sensor_pose;
  out.truth = std::move(simulated.labels);
  out.truth_surfaces = std::move(simulated.surfaces);
  return out;
}

}  // namespace

EmulatedScan emulateScan(const emulator::ScannerModel& model, uint64_t index) {
  emulator::SimulatedScan simulated;
  model.scan(index, simulated);
  EmulatedScan out = converted(model, simulated);
  out.index = index;
  out.stamp_ns = static_cast<int64_t>(index) * kScanPeriodNs;
  return out;
}

EmulatedScan emulateScanFrom(const emulator::ScannerModel& model, const Pose2D& sensor_pose,
                             uint64_t noise_seed) {
  emulator::SimulatedScan simulated;
  model.scanFrom(sensor_pose, noise_seed, simulated);
  return converted(model, simulated);
}

void emulateDrive(const emulator::ScannerModel& model, uint64_t count, uint64_t step,
                  const std::function<void(EmulatedScan&)>& visit) {
  for (uint64_t index = 0; index < count; index += step) {
    EmulatedScan scan = emulateScan(model, index);
    visit(scan);
  }
}

}  // namespace evaluation
}  // namespace reflection_classifier
