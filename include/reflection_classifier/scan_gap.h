// How many scan periods passed since the previous scan: 1 while scans come at their rate, more
// across a gap (a sensor reconnecting, scans dropped on the way). The period is learnt from the
// intervals themselves, so a bag that kept every 8th scan has a period of 8. ROS-free.
#pragma once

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

  // The periods from the previous scan to one at `stamp_ns`, without taking that scan in: 1 for
  // the first scan, before the period is known, and for a stamp not after the previous one.
  double periodsAt(int64_t stamp_ns) const;
  // periodsAt, and the scan at `stamp_ns` becomes the previous one (an interval within
  // kGapFactor of the period refines the period).
  double advance(int64_t stamp_ns);
  void reset();
  // s; 0 until two scans came.
  double period() const { return period_s_; }

 private:
  std::optional<int64_t> last_ns_;
  double period_s_ = 0.0;
};

}  // namespace reflection_classifier
