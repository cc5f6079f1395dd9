// What a SCIP device reports with PP, with the UTM-30LX-EW's values as defaults, and the
// mapping of its distance codes to ranges. ROS-free.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "reflection_classifier/scip/protocol.h"

namespace reflection_classifier {
namespace scip {

struct DeviceParameters {
  std::string model = "UTM-30LX-EW";
  int min_range_mm = 23;     // DMIN
  int max_range_mm = 60000;  // DMAX
  int resolution = 1440;     // ARES: steps per revolution
  int min_step = 0;          // AMIN
  int max_step = 1080;       // AMAX
  int front_step = 540;      // AFRT
  int rpm = 2400;            // SCAN

  double stepAngle(int step) const { return (step - front_step) * 2.0 * M_PI / resolution; }
  double scanPeriod() const { return 60.0 / rpm; }
};

// Distance codes below DMIN are errors; the UTM reports "no object" as 1.
constexpr uint32_t kNoObjectCode = 1;

// Range in metres of a distance code: +inf for "no object", NaN for other error codes.
float rangeOf(uint32_t distance_mm, const DeviceParameters& device);

}  // namespace scip
}  // namespace reflection_classifier
