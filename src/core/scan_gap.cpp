#include "reflection_classifier/scan_gap.h"

#include <algorithm>

namespace reflection_classifier {

namespace {

// How much one interval within the rate moves the learnt period: smooths the jitter of the
// stamps without losing a rate that changes.
constexpr double kPeriodWeight = 0.1;

}  // namespace

double ScanGap::periodsAt(int64_t stamp_ns) const {
  if (!last_ns_ || !(period_s_ > 0.0) || stamp_ns <= *last_ns_) return 1.0;
  const double interval = static_cast<double>(stamp_ns - *last_ns_) * 1e-9;
  if (interval <= kGapFactor * period_s_) return 1.0;
  return std::min(interval / period_s_, kMaxPeriods);
}

double ScanGap::advance(int64_t stamp_ns) {
  const double periods = periodsAt(stamp_ns);
  if (last_ns_ && stamp_ns <= *last_ns_) return periods;
  if (last_ns_) {
    const double interval = static_cast<double>(stamp_ns - *last_ns_) * 1e-9;
    if (!(period_s_ > 0.0))
      period_s_ = interval;
    else if (periods == 1.0)
      period_s_ += kPeriodWeight * (interval - period_s_);
  }
  last_ns_ = stamp_ns;
  return periods;
}

void ScanGap::reset() {
  last_ns_.reset();
  period_s_ = 0.0;
}

}  // namespace reflection_classifier
