#include "reflection_classifier/mapper_tracking.h"

namespace reflection_classifier {

bool MapperTracking::add(const MapperUpdate& update, double now_s) {
  ++scans_;
  if (!update.registered) ++unregistered_;
  const bool starts_loss = update.lost && !lost_;
  if (starts_loss) ++times_lost_;
  lost_ = update.lost;
  if (update.lost) last_lost_s_ = now_s;
  recent_correction_ = update.recent_correction;
  recent_inlier_share_ = update.recent_inlier_share;
  return starts_loss;
}

}  // namespace reflection_classifier
