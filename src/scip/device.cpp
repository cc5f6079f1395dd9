#include "reflection_classifier/scip/device.h"

#include <limits>

namespace reflection_classifier {
namespace scip {

float rangeOf(uint32_t distance_mm, const DeviceParameters& device) {
  if (distance_mm == kNoObjectCode) return std::numeric_limits<float>::infinity();
  if (distance_mm < static_cast<uint32_t>(device.min_range_mm) ||
      distance_mm > static_cast<uint32_t>(device.max_range_mm))
    return std::numeric_limits<float>::quiet_NaN();
  return distance_mm / 1000.0f;
}

}  // namespace scip
}  // namespace reflection_classifier
