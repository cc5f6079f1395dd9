// Returns labelled NOISE although they lie on a continuous surface, for recordings without
// truth (the real sensor): a return counts as on a continuous surface when both neighbouring
// beams hold a measured return within `kContinuityRange` of its range. A mixed pixel between two
// depths has at least one neighbour at the other depth, so it does not count. ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reflection_classifier/scan.h"

namespace reflection_classifier {
namespace evaluation {

constexpr float kContinuityRange = 0.3f;  // m

struct ContinuityNoise {
  size_t returns = 0;              // measured returns seen
  size_t noise = 0;                // of them labelled NOISE
  size_t noise_on_continuous = 0;  // of those on a continuous surface

  // One scan and its labels (one per return). False (nothing counted) when they differ in
  // length.
  bool add(const EchoScan& scan, const std::vector<uint8_t>& labels);
  double share() const { return returns ? static_cast<double>(noise_on_continuous) / returns : 0; }
};

// Whether measured return `k` of beam `beam` has a measured return within kContinuityRange of
// its range on both neighbouring beams.
bool onContinuousSurface(const EchoScan& scan, size_t beam, uint32_t k);

}  // namespace evaluation
}  // namespace reflection_classifier
