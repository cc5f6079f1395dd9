// The whole chain in one process, in the order the nodelets run it on a robot: pre-filter (with
// the typed surfaces known so far), pose (given, from tf, or from the TSD mapper on the
// pre-filter's mapping scan), the post-filter's history and labels, and the classification runs
// when the pass-by trigger fires. classify_bag drives it; the nodelets drive its pieces
// (PreFilter, TsdMapperCore, PostFilter) one each. ROS-free.
#pragma once

#include <optional>
#include <vector>

#include "reflection_classifier/postfilter_stage.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/tsd_mapper.h"

namespace reflection_classifier {

struct ChainOptions {
  PreFilterOptions prefilter;
  PostFilterStageOptions classifier;
  TsdMapperOptions mapper;
  // After each run the mapper's map is rebuilt from the history with the run's labels and
  // swapped in (TsdMapper's refine_from_history): phantoms out of what later scans register to.
  bool refine_map = true;
};

// The typed surfaces in the sensor frame of a scan taken at `sensor_pose`, as the pre-filter
// takes them (untyped ones are left out: only the post-filter's runs decide about those).
std::vector<SurfaceLine> surfacesInSensorFrame(const std::vector<GlobalSurface>& surfaces,
                                               const Pose2D& sensor_pose);

class ReflectionChain {
 public:
  // With `mapping` the TSD mapper gives the poses, starting at `initial_pose`; without, every
  // scan brings its pose.
  ReflectionChain(const ChainOptions& options, bool mapping, const Pose2D& initial_pose = Pose2D());

  struct Step {
    std::vector<uint8_t> prefilter_labels;
    std::vector<uint8_t> labels;  // the post-filter's, against the surfaces so far
    Pose2D pose;
    bool posed = false;       // false: no pose given and no mapper; the scan stops after the
                              // pre-filter
    bool registered = false;  // by the mapper (false for its first scan and rejected fits)
    bool stored = false;      // kept in the history
    bool ran = false;         // a pass-by run followed this scan
  };
  // One scan. `pose`: the sensor pose in the fixed frame (from tf), or nullopt. `odometry`: the
  // sensor's motion since the previous scan, when known (the mapper's prediction).
  Step process(const EchoScan& scan, int64_t stamp_ns, const std::optional<Pose2D>& pose,
               const std::optional<Pose2D>& odometry = std::nullopt);
  // A scan the mapper does not take (MapperScanGate dropped it): the pre-filter alone, as on the
  // robot, where the post-filter gets no pose for it.
  Step prefilterOnly(const EchoScan& scan);
  // The last run, over the whole history.
  ClassificationRun finish();

  PostFilter& classifier() { return classifier_; }
  const TsdMapperCore& mapper() const { return mapper_; }
  size_t runs() const { return runs_; }

 private:
  // The pre-filter's labels into `step`, with the known surfaces placed at `placement`.
  void prefilter(const EchoScan& scan, const std::optional<Pose2D>& placement, Step& step);

  PreFilter prefilter_;
  PreFilterResult result_;
  PostFilter classifier_;
  TsdMapperCore mapper_;
  bool mapping_, refine_map_;
  size_t runs_ = 0;
};

}  // namespace reflection_classifier
