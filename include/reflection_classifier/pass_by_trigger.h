// The pass-by trigger: starts a classification run by itself when reflective returns were seen
// over a wide enough range of viewing directions and the robot has since moved on (none seen
// for a while, far enough). Where reflective returns never stop, as along a glass corridor, the
// same evidence starts a run once `refresh_interval` has passed since the last one. A survey run
// follows every `survey_travel` m driven, evidence or not: a mirror without a diffuse return and
// glass without a surface echo give the pre-filter no candidates, and only a run over the history
// finds them (as holes and mirror backs). ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "reflection_classifier/history.h"

namespace reflection_classifier {

struct PassByOptions {
  double min_view_span = 0.6;  // rad of viewing directions onto the candidates
  int quiet_scans = 40;        // scans without reflective returns after them
  double min_travel = 1.0;     // m travelled since the first candidate
  int min_candidates = 200;    // reflective returns pooled since the last run
  // s: a run also starts this long after the last one while reflective returns keep coming;
  // 0 waits for the pass-by alone.
  double refresh_interval = 5.0;
  // m driven since the last run after which one starts, reflective returns or not; 0 off.
  // Counted in steps of at least kSurveyStep, so that a standing robot's pose jitter adds none.
  double survey_travel = 5.0;
};

class PassByTrigger {
 public:
  static constexpr double kSurveyStep = 0.05;  // m, a keyframe's default distance
  explicit PassByTrigger(const PassByOptions& options = PassByOptions()) : options_(options) {}
  // Feeds one scan (its pose and pre-filter labels); true when a run is due.
  bool update(const StoredScan& scan);
  void reset();
  // Why the last due run was due, for the log: "pass-by" (the robot moved on from the evidence),
  // "refresh" (evidence kept coming for refresh_interval) or "survey" (survey_travel driven);
  // "" before the first.
  const char* reason() const { return reason_; }

 private:
  PassByOptions options_;
  int candidates_ = 0;
  int quiet_ = 0;
  double view_min_ = 0.0, view_max_ = 0.0;
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Zero();
  double travelled_ = 0.0;
  double since_run_ = 0.0;                                   // m driven since the last run
  Eigen::Vector2d surveyed_from_ = Eigen::Vector2d::Zero();  // end of the last counted step
  std::optional<int64_t> last_run_ns_;  // stamp of the last run, or of the first scan
  const char* reason_ = "";
};

}  // namespace reflection_classifier
