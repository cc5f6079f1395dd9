// How the TsdMapper's tracking goes, from its updates: the counts and the losses its
// diagnostics report. ROS-free.
#pragma once

#include <cstdint>

#include "reflection_classifier/tsd_mapper.h"

namespace reflection_classifier {

class MapperTracking {
 public:
  // A loss stays recent this long, so that a diagnostics reader at 1 Hz sees a short one.
  static constexpr double kRecentlyLost = 10.0;

  // One update of the mapper at `now_s` (seconds on any steady clock); true when it starts a
  // loss.
  bool add(const MapperUpdate& update, double now_s);
  // Tracking again after a loss that ended less than kRecentlyLost before `now_s`.
  bool recentlyLost(double now_s) const {
    return !lost_ && times_lost_ > 0 && now_s - last_lost_s_ < kRecentlyLost;
  }
  double secondsSinceLoss(double now_s) const { return now_s - last_lost_s_; }

  bool lost() const { return lost_; }
  uint64_t timesLost() const { return times_lost_; }
  uint64_t scans() const { return scans_; }
  uint64_t unregistered() const { return unregistered_; }
  double recentCorrection() const { return recent_correction_; }
  double recentInlierShare() const { return recent_inlier_share_; }

 private:
  bool lost_ = false;
  uint64_t times_lost_ = 0, scans_ = 0, unregistered_ = 0;
  double last_lost_s_ = 0.0;  // the last update that was lost
  double recent_correction_ = 0.0, recent_inlier_share_ = 1.0;
};

}  // namespace reflection_classifier
