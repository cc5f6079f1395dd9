#include "reflection_classifier/chain.h"

namespace reflection_classifier {

std::vector<SurfaceLine> surfacesInSensorFrame(const std::vector<GlobalSurface>& surfaces,
                                               const Pose2D& sensor_pose) {
  std::vector<SurfaceLine> lines;
  const Pose2D to_sensor = sensor_pose.inverse();
  for (const GlobalSurface& s : surfaces) {
    if (s.material == Material::kUnknown || !(s.length() > 0.0)) continue;
    SurfaceLine line;
    line.start = to_sensor.apply(s.start);
    line.end = to_sensor.apply(s.end);
    const Eigen::Vector2d direction = (line.end - line.start).normalized();
    line.normal = {-direction.y(), direction.x()};
    if (line.normal.dot(line.start) < 0) line.normal = -line.normal;
    line.offset = line.normal.dot(line.start);
    const MaterialLabels labels = labelsOf(s.material);
    line.on_label = labels.on;
    line.behind_label = labels.behind;
    lines.push_back(line);
  }
  return lines;
}

ReflectionChain::ReflectionChain(const ChainOptions& options, bool mapping,
                                 const Pose2D& initial_pose)
    : prefilter_(options.prefilter),
      classifier_(options.classifier),
      mapper_(options.mapper),
      mapping_(mapping),
      refine_map_(options.refine_map) {
  mapper_.reset(initial_pose);
}

ReflectionChain::Step ReflectionChain::process(const EchoScan& scan, int64_t stamp_ns,
                                               const std::optional<Pose2D>& pose,
                                               const std::optional<Pose2D>& odometry) {
  Step step;
  // The known surfaces go where the best pose so far puts them: the given one, else the
  // mapper's prediction (on the robot: tf at the stamp, else the latest pose over odometry).
  prefilter(
      scan,
      pose ? pose
           : (mapping_ ? std::optional<Pose2D>(mapper_.predict(odometry, stamp_ns)) : std::nullopt),
      step);
  if (pose) {
    step.pose = *pose;
  } else if (mapping_) {
    const MapperUpdate update =
        mapper_.addScan(mappingScan(scan, result_.labels), odometry, stamp_ns);
    step.pose = update.pose;
    step.registered = update.registered;
  } else {
    return step;
  }
  step.posed = true;
  PostFilter::Added added;
  if (!classifier_.addScan(scan, result_.labels, step.pose, stamp_ns, added)) return step;
  step.labels = std::move(added.labels);
  step.stored = added.stored;
  if (added.run_due) {
    const PostFilter::Snapshot snapshot = classifier_.snapshot();
    classifier_.run(snapshot);
    ++runs_;
    step.ran = true;
    if (mapping_ && refine_map_) {
      TsdGrid refined(mapper_.grid().options());
      rebuildMap(snapshot.scans, refined);
      mapper_.grid().swap(refined);
    }
  }
  return step;
}

ReflectionChain::Step ReflectionChain::prefilterOnly(const EchoScan& scan) {
  Step step;
  // Its surfaces at the mapper's latest pose (on the robot: tf's latest map -> sensor).
  prefilter(scan, mapping_ ? std::optional<Pose2D>(mapper_.pose()) : std::nullopt, step);
  return step;
}

void ReflectionChain::prefilter(const EchoScan& scan, const std::optional<Pose2D>& placement,
                                Step& step) {
  prefilter_.setKnownSurfaces(placement ? surfacesInSensorFrame(classifier_.surfaces(), *placement)
                                        : std::vector<SurfaceLine>());
  prefilter_.process(scan, result_);
  step.prefilter_labels = result_.labels;
}

ClassificationRun ReflectionChain::finish() {
  ++runs_;
  return classifier_.run(classifier_.snapshot());
}

}  // namespace reflection_classifier
