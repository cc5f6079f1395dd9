// The stamp of each scan of a stream on the host's clock, as the driver's time options choose:
// synchronize_time maps the sensor's clock with SensorClockFilter (the least latency) less one
// scan period;
// calibrate_time shifts it by the offset TM measured, its 24-bit wrap resolved against the host
// clock; otherwise the receive time less one scan period (REP-117 stamps the first beam).
// Seconds since the stream's epoch (the host clock when it started), time_offset added.
// ROS-free.
#pragma once

#include <cstdint>
#include <optional>

#include "reflection_classifier/scip/urg_client.h"

namespace reflection_classifier {
namespace scip {

// The sensor's millisecond clock counts modulo 2^24 (4.66 h).
constexpr double kSensorClockWrapMs = 16777216.0;

// The host time (ms since the epoch) of the sensor stamp `sensor_ms` read at host time
// `host_ms`, for a sensor clock `clock_offset_ms` ahead of the host's at the epoch: the wrap
// that puts it nearest the host clock, which stays within half a wrap of it.
double unwrapSensorClock(uint32_t sensor_ms, double host_ms, double clock_offset_ms);

// The driver's time options (UrgDriverOptions), as the clock needs them.
struct StampOptions {
  bool synchronize_time = false;
  bool calibrate_time = false;
  double time_offset = 0.0;  // s added to every stamp
};

class ScanClock {
 public:
  // `clock_offset_ms`: the sensor clock minus the host's at the epoch, when TM measured it;
  // calibrate_time without it stamps with the receive time.
  ScanClock(const StampOptions& options, double scan_period_s,
            std::optional<double> clock_offset_ms);
  // The stamp of a scan that the sensor stamped `sensor_ms`, received at `received_s` and
  // processed at `now_s` (host seconds since the epoch).
  double stamp(uint32_t sensor_ms, double received_s, double now_s);

 private:
  bool synchronize_;
  std::optional<double> clock_offset_ms_;
  double scan_period_s_, time_offset_s_;
  SensorClockFilter filter_;
};

}  // namespace scip
}  // namespace reflection_classifier
