// The post-filter's side of the chain: the scan history with poses, the global surfaces, the
// pass-by trigger and the classification runs. The PostFilter nodelet and the offline chain
// (chain.h) both drive this one class. Runs are sequential: each refines the surfaces of the
// one before, so the same scans in the same order give the same surfaces whether a run takes
// place in a worker thread (online) or at once (offline). Thread-safe. ROS-free.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "reflection_classifier/history.h"
#include "reflection_classifier/pass_by_trigger.h"
#include "reflection_classifier/postfilter.h"
#include "reflection_classifier/surface_sharing.h"

namespace reflection_classifier {

struct PostFilterStageOptions {
  PostFilterOptions postfilter;
  HistoryOptions history;
  PassByOptions pass_by;
  bool pass_by_trigger = true;
};

class PostFilter {
 public:
  explicit PostFilter(const PostFilterStageOptions& options = PostFilterStageOptions());

  struct Added {
    std::vector<uint8_t> labels;  // against the current surfaces
    bool stored = false;          // kept in the history (a keyframe)
    bool run_due = false;         // the pass-by trigger fired
    const char* run_reason = "";  // why (PassByTrigger::reason) when it did
    std::string rejected;         // why the scan was not taken, when it was not
  };
  // A pre-filtered scan with its sensor pose in the fixed frame. False (nothing changed) for a
  // scan the history cannot hold (StoredScan::unstorable says why, in `rejected`).
  bool addScan(const EchoScan& scan, const std::vector<uint8_t>& prefilter_labels,
               const Pose2D& sensor_pose, int64_t stamp_ns, Added& added);

  // The history at this moment, and the thresholds of the run on it.
  struct Snapshot {
    std::vector<std::shared_ptr<const StoredScan>> scans;
    PostFilterOptions options;
  };
  Snapshot snapshot() const;
  // One classification run on `snapshot`, refining the current surfaces; then the surfaces are
  // replaced and the snapshot's scans take the run's labels. Runs must not overlap.
  ClassificationRun run(const Snapshot& snapshot);

  std::vector<GlobalSurface> surfaces() const;
  // Surfaces known before any run (a saved file): new scans are labelled with them at once, and
  // runs refine them and keep their ids.
  void setSurfaces(std::vector<GlobalSurface> surfaces);
  // The surfaces another robot of the fleet sent, merged into the own ones (SharedSurfaces);
  // the latest set of each robot is merged again after every run, whose surfaces replace the
  // ones it started from.
  void mergeShared(const std::string& robot, const std::vector<GlobalSurface>& theirs);
  // New thresholds: labels of new scans at once, runs from the next one.
  void setPostFilterOptions(const PostFilterOptions& options);
  PostFilterOptions postFilterOptions() const;

  struct Statistics {
    size_t stored_scans = 0, bytes = 0;
    uint64_t evicted = 0, runs = 0, rejected = 0;
    double last_run_seconds = 0.0;
    size_t surfaces = 0;
  };
  Statistics statistics() const;

 private:
  mutable std::mutex mutex_;  // guards everything below
  PostFilterStageOptions options_;
  ScanHistory history_;
  PassByTrigger pass_by_;
  std::vector<GlobalSurface> surfaces_;
  std::shared_ptr<const PointDensity> real_returns_;  // of the last run
  SharedSurfaces shared_;
  std::map<std::string, std::vector<GlobalSurface>> latest_shared_;  // by robot
  Statistics statistics_;
};

}  // namespace reflection_classifier
