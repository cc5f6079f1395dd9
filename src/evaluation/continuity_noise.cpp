#include "reflection_classifier/evaluation/continuity_noise.h"

#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

bool hasReturnNear(const EchoScan& scan, size_t beam, float range) {
  for (uint32_t q = scan.offsets[beam]; q < scan.offsets[beam + 1]; ++q)
    if (scan.measured(q) && std::abs(scan.ranges[q] - range) <= kContinuityRange) return true;
  return false;
}

}  // namespace

bool onContinuousSurface(const EchoScan& scan, size_t beam, uint32_t k) {
  if (beam == 0 || beam + 1 >= scan.beams() || !scan.measured(k)) return false;
  return hasReturnNear(scan, beam - 1, scan.ranges[k]) &&
         hasReturnNear(scan, beam + 1, scan.ranges[k]);
}

bool ContinuityNoise::add(const EchoScan& scan, const std::vector<uint8_t>& labels) {
  if (labels.size() != scan.returns()) return false;
  for (size_t i = 0; i < scan.beams(); ++i) {
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k)) continue;
      ++returns;
      if (labels[k] != kNoise) continue;
      ++noise;
      noise_on_continuous += onContinuousSurface(scan, i, k);
    }
  }
  return true;
}

}  // namespace evaluation
}  // namespace reflection_classifier
