#include "reflection_classifier/scan_gap.h"

#include <algorithm>

namespace reflection_classifier {

double ScanGap::periodsAt(int64_t stamp_ns) const {
  if (!last_ns_ || !(period_s_ > 0.0) || stamp_ns <= *last_ns_) return 1.0;
  const double interval = static_cast<double>(stamp_ns - *last_ns_) * 1e-9;
  if (interval <= kGapFactor * period_s_) return 1.0;
  return std::min(interval / period_s_, kMaxPeriods);
}

bool ScanGap::offRate(int64_t stamp_ns) const {
  if (!last_ns_ || !(period_s_ > 0.0)) return false;
  const double interval = static_cast<double>(stamp_ns - *last_ns_) * 1e-9;
  return interval > kGapFactor * period_s_ || interval < period_s_ / kGapFactor;
}

double ScanGap::advance(int64_t stamp_ns) {
  const double periods = periodsAt(stamp_ns);
  if (last_ns_ && stamp_ns <= *last_ns_) return periods;
  if (last_ns_) {
    intervals_[interval_count_ % kIntervals] = static_cast<double>(stamp_ns - *last_ns_) * 1e-9;
    ++interval_count_;
    std::array<double, kIntervals> sorted = intervals_;
    const size_t n = std::min(interval_count_, kIntervals);
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.begin() + n);
    period_s_ = sorted[n / 2];
  }
  last_ns_ = stamp_ns;
  return periods;
}

void ScanGap::reset() {
  last_ns_.reset();
  interval_count_ = 0;
  period_s_ = 0.0;
}

}  // namespace reflection_classifier
