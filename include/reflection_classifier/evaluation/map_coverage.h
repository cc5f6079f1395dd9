// How much of the real surfaces a drive saw the map holds: every 5 cm world cell with at least
// 3 truly real returns (the emulator's truth, on the truth poses) is covered when an occupied
// map cell lies within 10 cm. The same for the cells seen through glass, where a map built
// only from what the beams hit directly holds nothing. ROS-free.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/occupancy_map.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {
namespace evaluation {

struct MapCoverageOptions {
  double cell = 0.05;       // m, world cells the returns are counted in
  int min_returns = 3;      // truly real returns a cell needs to count
  double tolerance = 0.10;  // m from the cell's centre to an occupied map cell
};

class MapCoverage {
 public:
  explicit MapCoverage(const MapCoverageOptions& options = MapCoverageOptions())
      : options_(options) {}
  // One scan's returns with their truth labels, placed with the truth sensor pose. Ignored when
  // the labels do not match the returns.
  void add(const EchoScan& scan, const std::vector<uint8_t>& truth, const Pose2D& sensor_pose);
  // Shares of the counted cells that `map` covers: all of them, and those seen through glass
  // (at least min_returns of their returns were).
  void score(const OccupancyMap& map, TruthShare& all, TruthShare& through_glass) const;

 private:
  struct Cell {
    int real = 0, through_glass = 0;
  };
  MapCoverageOptions options_;
  std::unordered_map<uint64_t, Cell> cells_;
};

}  // namespace evaluation
}  // namespace reflection_classifier
