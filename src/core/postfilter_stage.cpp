#include "reflection_classifier/postfilter_stage.h"

#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

PostFilter::PostFilter(const PostFilterStageOptions& options)
    : options_(options), history_(options.history), pass_by_(options.pass_by) {}

bool PostFilter::addScan(const EchoScan& scan, const std::vector<uint8_t>& prefilter_labels,
                         const Pose2D& sensor_pose, int64_t stamp_ns, Added& added) {
  added = Added();
  added.rejected = StoredScan::unstorable(scan, prefilter_labels);
  std::shared_ptr<StoredScan> stored;
  if (added.rejected.empty())
    stored = StoredScan::fromScan(scan, prefilter_labels, sensor_pose, stamp_ns);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!stored) {
    ++statistics_.rejected;
    return false;
  }
  labelAgainstGlobalSurfaces(*stored, surfaces_, options_.postfilter, real_returns_.get(),
                             PrefilterVerdicts::kKept, added.labels);
  stored->setLabels(added.labels);
  added.run_due = options_.pass_by_trigger && pass_by_.update(*stored);
  if (added.run_due) added.run_reason = pass_by_.reason();
  added.stored = history_.add(std::move(stored));
  return true;
}

PostFilter::Snapshot PostFilter::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {{history_.scans().begin(), history_.scans().end()}, options_.postfilter};
}

ClassificationRun PostFilter::run(const Snapshot& snapshot) {
  const std::vector<GlobalSurface> previous = surfaces();
  ClassificationRun run = classify(snapshot.scans, previous, snapshot.options);
  std::lock_guard<std::mutex> lock(mutex_);
  surfaces_ = run.surfaces;
  real_returns_ = run.real_returns;
  for (const auto& [robot, theirs] : latest_shared_)
    surfaces_ = shared_.merge(robot, theirs, std::move(surfaces_), options_.postfilter);
  run.surfaces = surfaces_;
  // The snapshot's scans take the run's labels (those still in the history keep them); the
  // history only shares them, and only this class writes labels.
  for (size_t i = 0; i < snapshot.scans.size(); ++i)
    const_cast<StoredScan&>(*snapshot.scans[i]).setLabels(run.labels[i]);
  ++statistics_.runs;
  statistics_.last_run_seconds = run.seconds;
  return run;
}

std::vector<GlobalSurface> PostFilter::surfaces() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return surfaces_;
}

void PostFilter::setSurfaces(std::vector<GlobalSurface> surfaces) {
  std::lock_guard<std::mutex> lock(mutex_);
  surfaces_ = std::move(surfaces);
}

void PostFilter::mergeShared(const std::string& robot, const std::vector<GlobalSurface>& theirs) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_shared_[robot] = theirs;
  surfaces_ = shared_.merge(robot, theirs, std::move(surfaces_), options_.postfilter);
}

void PostFilter::setPostFilterOptions(const PostFilterOptions& options) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.postfilter = options;
}

PostFilterOptions PostFilter::postFilterOptions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return options_.postfilter;
}

PostFilter::Statistics PostFilter::statistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statistics s = statistics_;
  s.stored_scans = history_.size();
  s.bytes = history_.bytes();
  s.evicted = history_.evicted();
  s.surfaces = surfaces_.size();
  return s;
}

}  // namespace reflection_classifier
