// Test and benchmark helper: a scan history recorded from the emulator along a world's
// trajectory, pre-filtered, with the truth labels and truth surface ids of every return.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/io/scip_scan.h"
#include "reflection_classifier/prefilter.h"

namespace reflection_classifier {
namespace testing {

struct EmulatedHistory {
  std::vector<std::shared_ptr<const StoredScan>> scans;
  std::vector<std::vector<uint8_t>> truth;
  std::vector<std::vector<int>> truth_surfaces;
  emulator::World world;
};

// Scans 0, step, 2 step, ... below `count` of the world, kept as keyframes by `options`.
inline EmulatedHistory recordHistory(const emulator::World& world, uint64_t count,
                                     uint64_t step = 2,
                                     const HistoryOptions& options = HistoryOptions()) {
  const emulator::ScannerModel model(world, 3);
  ScanHistory history(options);
  PreFilter prefilter;
  PreFilterResult result;
  EmulatedHistory out;
  out.world = world;
  scip::DataRequest full;
  full.name = "HE";
  for (uint64_t index = 0; index < count; index += step) {
    emulator::SimulatedScan simulated;
    model.scan(index, simulated);
    EchoScan scan;
    scip::toEchoScan(simulated.record, model.spec(), full, scan);
    prefilter.process(scan, result);
    auto stored = StoredScan::fromScan(scan, result.labels, simulated.sensor_pose,
                                       static_cast<int64_t>(index) * 25000000);
    if (!history.add(stored)) continue;
    out.scans.push_back(stored);
    out.truth.push_back(simulated.labels);
    out.truth_surfaces.push_back(simulated.surfaces);
  }
  return out;
}

inline EmulatedHistory recordHistory(const std::string& world_file, uint64_t count,
                                     uint64_t step = 2) {
  return recordHistory(emulator::loadWorld(std::string(WORLDS_DIR) + "/" + world_file), count,
                       step);
}

}  // namespace testing
}  // namespace reflection_classifier
