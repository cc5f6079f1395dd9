// How many scan periods passed since the previous scan: 1 while scans come at their rate, more
// across a gap (a sensor reconnecting, scans dropped on the way). The period is the median of the
// recent intervals, so a bag that kept every 8th scan has a period of 8, and the burst of scans
// that follows a delivery held back (stamped on receipt, a few microseconds apart) leaves it
// alone. ROS-free.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace reflection_classifier {

class ScanGap {
 public:
  // An interval up to this many periods is the scanner's own rate (its jitter included); a
  // longer one is a gap of interval / period periods.
  static constexpr double kGapFactor = 1.5;
  // Periods a gap counts for at most: beyond 5 s at 40 Hz the motion before it says nothing
  // about where the sensor is.
  static constexpr double kMaxPeriods = 200.0;
  // Intervals the median is taken over. A delivery held back 0.3 s at 40 Hz is followed by a
  // burst of 12 scans; a burst must be under half of these to leave the period alone, and a new
  // rate takes over after half of them.
  static constexpr size_t kIntervals = 63;

  // The periods from the previous scan to one at `stamp_ns`, without taking that scan in: 1 for
  // the first scan, before the period is known, and for a stamp not after the previous one.
  double periodsAt(int64_t stamp_ns) const;
  // Whether a scan at `stamp_ns` is off the rate: a gap, or an interval under 1 / kGapFactor
  // periods (a scan of a burst). False while the period is unknown.
  bool offRate(int64_t stamp_ns) const;
  // periodsAt, and the scan at `stamp_ns` becomes the previous one, its interval one of the
  // recent intervals.
  double advance(int64_t stamp_ns);
  void reset();
  // s; 0 until two scans came.
  double period() const { return period_s_; }

 private:
  std::optional<int64_t> last_ns_;
  std::array<double, kIntervals> intervals_{};
  size_t interval_count_ = 0;  // intervals taken in, the oldest overwritten past kIntervals
  double period_s_ = 0.0;
};

}  // namespace reflection_classifier
