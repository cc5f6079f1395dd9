// A multi-echo scan as the core sees it: returns flattened beam-major, like the labels of
// ClassifiedScan. ROS-free.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace reflection_classifier {

struct EchoScan {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = std::numeric_limits<double>::infinity();
  // Returns of beam i are [offsets[i], offsets[i + 1]); offsets.size() == beams() + 1.
  std::vector<uint32_t> offsets;
  std::vector<float> ranges;
  std::vector<float> intensities;  // empty, or one per return

  size_t beams() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  size_t returns() const { return ranges.size(); }
  double angle(size_t beam) const { return angle_min + angle_increment * beam; }
  bool hasIntensities() const { return !intensities.empty(); }
  // A return that measured something: finite and inside the range limits.
  bool measured(size_t k) const {
    const float r = ranges[k];
    return std::isfinite(r) && r >= range_min && r <= range_max;
  }
  void clear() {
    offsets.clear();
    ranges.clear();
    intensities.clear();
  }
};

}  // namespace reflection_classifier
