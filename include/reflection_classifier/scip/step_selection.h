// The device steps that a field of view selects. ROS-free.
#pragma once

#include <optional>

#include "reflection_classifier/scip/device.h"

namespace reflection_classifier {
namespace scip {

struct StepRange {
  int start = 0;  // first step, as a data request names it
  int end = 0;    // last step, included
};

// The steps from the first at or after `angle_min` to the last at or before `angle_max` (rad,
// 0 ahead; a step within 1e-9 of a step of a bound is on it), clipped to the device's AMIN..AMAX.
// None when they select no step of the device.
std::optional<StepRange> selectSteps(const DeviceParameters& device, double angle_min,
                                     double angle_max);

}  // namespace scip
}  // namespace reflection_classifier
