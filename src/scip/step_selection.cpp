#include "reflection_classifier/scip/step_selection.h"

#include <algorithm>
#include <cmath>

namespace reflection_classifier {
namespace scip {

std::optional<StepRange> selectSteps(const DeviceParameters& device, double angle_min,
                                     double angle_max) {
  const double step = 2.0 * M_PI / device.resolution;
  StepRange range;
  range.start = std::max(device.min_step,
                         static_cast<int>(std::ceil(angle_min / step - 1e-9)) + device.front_step);
  range.end = std::min(device.max_step,
                       static_cast<int>(std::floor(angle_max / step + 1e-9)) + device.front_step);
  if (range.end < range.start) return std::nullopt;
  return range;
}

}  // namespace scip
}  // namespace reflection_classifier
