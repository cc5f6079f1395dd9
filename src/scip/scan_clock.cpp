#include "reflection_classifier/scip/scan_clock.h"

#include <cmath>

namespace reflection_classifier {
namespace scip {

double unwrapSensorClock(uint32_t sensor_ms, double host_ms, double clock_offset_ms) {
  const double expected = std::fmod(host_ms + clock_offset_ms, kSensorClockWrapMs);
  return host_ms + std::remainder(sensor_ms - expected, kSensorClockWrapMs);
}

ScanClock::ScanClock(const StampOptions& options, double scan_period_s,
                     std::optional<double> clock_offset_ms)
    : synchronize_(options.synchronize_time),
      clock_offset_ms_(options.calibrate_time ? clock_offset_ms : std::nullopt),
      scan_period_s_(scan_period_s),
      time_offset_s_(options.time_offset) {}

double ScanClock::stamp(uint32_t sensor_ms, double received_s, double now_s) {
  double stamp;
  // The sensor sends a scan once it has measured it: its least-latency receipt, which the
  // filter maps the sensor clock onto, is one period after the scan's start.
  if (synchronize_)
    stamp = filter_.update(sensor_ms, received_s) - scan_period_s_;
  else if (clock_offset_ms_)
    stamp = unwrapSensorClock(sensor_ms, now_s * 1000.0, *clock_offset_ms_) / 1000.0;
  else
    stamp = received_s - scan_period_s_;
  return stamp + time_offset_s_;
}

}  // namespace scip
}  // namespace reflection_classifier
