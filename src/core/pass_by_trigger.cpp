#include "reflection_classifier/pass_by_trigger.h"

#include <algorithm>
#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {

bool PassByTrigger::update(const StoredScan& scan) {
  if (!last_run_ns_) last_run_ns_ = scan.stamp_ns;
  const Eigen::Vector2d position = scan.sensor_pose.translation();
  if (candidates_ > 0) travelled_ += (position - last_position_).norm();
  last_position_ = position;
  int seen = 0;
  const PoseTransform to_fixed(scan.sensor_pose);
  const BeamDirections& directions = scan.directions();
  uint32_t next = 0;
  for (size_t i = 0; i < scan.beams(); ++i) {
    const uint32_t begin = next;
    next += scan.echoes[i];
    for (uint32_t k = begin; k < next; ++k) {
      if (!scan.measured(k) || !isSurfaceLabel(scan.prefilterLabel(k))) continue;
      const Eigen::Vector2d view = to_fixed.apply(scan.range(k) * directions[i]) - position;
      const double direction = std::atan2(view.y(), view.x());
      if (candidates_ == 0 && seen == 0) {
        view_min_ = view_max_ = direction;
        travelled_ = 0.0;
      }
      // Viewing directions relative to the first one, so the span never wraps.
      const double relative = view_min_ + normalizeAngle(direction - view_min_);
      view_min_ = std::min(view_min_, relative);
      view_max_ = std::max(view_max_, relative);
      ++seen;
    }
  }
  candidates_ += seen;
  if (candidates_ == 0) return false;
  quiet_ = seen > 0 ? 0 : quiet_ + 1;
  const bool evidence = candidates_ >= options_.min_candidates &&
                        view_max_ - view_min_ >= options_.min_view_span &&
                        travelled_ >= options_.min_travel;
  const bool refresh = options_.refresh_interval > 0.0 &&
                       (scan.stamp_ns - *last_run_ns_) * 1e-9 >= options_.refresh_interval;
  const bool due = evidence && (quiet_ >= options_.quiet_scans || refresh);
  if (due) {
    reset();
    last_run_ns_ = scan.stamp_ns;
  }
  return due;
}

void PassByTrigger::reset() {
  candidates_ = 0;
  quiet_ = 0;
  travelled_ = 0.0;
}

}  // namespace reflection_classifier
