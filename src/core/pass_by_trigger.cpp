#include "reflection_classifier/pass_by_trigger.h"

#include <algorithm>
#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {

bool PassByTrigger::update(const StoredScan& scan) {
  const Eigen::Vector2d position = scan.sensor_pose.translation();
  if (!last_run_ns_) {
    last_run_ns_ = scan.stamp_ns;
    last_position_ = surveyed_from_ = position;
  }
  if (candidates_ > 0) travelled_ += (position - last_position_).norm();
  last_position_ = position;
  const double surveyed = (position - surveyed_from_).norm();
  if (surveyed >= kSurveyStep) {
    since_run_ += surveyed;
    surveyed_from_ = position;
  }
  int seen = 0;
  const ScanPoints points(scan);
  uint32_t next = 0;
  for (size_t i = 0; i < scan.beams(); ++i) {
    const uint32_t begin = next;
    next += scan.echoes(i);
    for (uint32_t k = begin; k < next; ++k) {
      if (!scan.measured(k) || !isSurfaceLabel(scan.prefilterLabel(k))) continue;
      const Eigen::Vector2d view = points(i, k) - position;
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
  const bool survey = options_.survey_travel > 0.0 && since_run_ >= options_.survey_travel;
  if (candidates_ == 0 && !survey) return false;
  quiet_ = seen > 0 ? 0 : quiet_ + 1;
  const bool evidence = candidates_ >= options_.min_candidates &&
                        view_max_ - view_min_ >= options_.min_view_span &&
                        travelled_ >= options_.min_travel;
  const bool refresh = options_.refresh_interval > 0.0 &&
                       (scan.stamp_ns - *last_run_ns_) * 1e-9 >= options_.refresh_interval;
  const bool passed_by = evidence && quiet_ >= options_.quiet_scans;
  const bool due = survey || passed_by || (evidence && refresh);
  if (due) {
    reason_ = passed_by ? "pass-by" : evidence && refresh ? "refresh" : "survey";
    reset();
    last_run_ns_ = scan.stamp_ns;
  }
  return due;
}

void PassByTrigger::reset() {
  candidates_ = 0;
  quiet_ = 0;
  travelled_ = 0.0;
  since_run_ = 0.0;
}

}  // namespace reflection_classifier
