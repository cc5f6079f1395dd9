#include "reflection_classifier/chain.h"

#include "reflection_classifier/parameters.h"

namespace reflection_classifier {

bool validate(const ChainOptions& o, std::string& error) {
  std::string all, one;
  const auto add = [&](bool ok) {
    if (!ok) all += (all.empty() ? "" : "; ") + one;
  };
  add(validate(o.prefilter, one));
  add(validate(o.classifier.postfilter, one));
  add(validate(o.classifier.history, one));
  add(validate(o.mapper, one));
  error = all;
  return all.empty();
}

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
      grid_options_(options.mapper.grid),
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
  const std::optional<Pose2D> placement =
      pose ? pose : (mapping_ ? std::optional<Pose2D>(mapper_.predict(odometry)) : std::nullopt);
  prefilter_.setKnownSurfaces(placement ? surfacesInSensorFrame(classifier_.surfaces(), *placement)
                                        : std::vector<SurfaceLine>());
  prefilter_.process(scan, result_);
  step.prefilter_labels = result_.labels;
  if (pose) {
    step.pose = *pose;
  } else if (mapping_) {
    const MapperUpdate update = mapper_.addScan(mappingScan(scan, result_.labels), odometry);
    step.pose = update.pose;
    step.registered = update.registered;
  } else {
    return step;
  }
  step.posed = true;
  SurfaceClassifier::Added added;
  if (!classifier_.addScan(scan, result_.labels, step.pose, stamp_ns, added)) return step;
  step.labels = std::move(added.labels);
  step.stored = added.stored;
  if (added.run_due) {
    classifier_.run(classifier_.snapshot());
    ++runs_;
    step.ran = true;
    if (mapping_ && refine_map_) {
      TsdGrid refined(grid_options_);
      rebuildMap(classifier_.snapshot().scans, refined);
      mapper_.grid().swap(refined);
    }
  }
  return step;
}

ClassificationRun ReflectionChain::finish() {
  ++runs_;
  return classifier_.run(classifier_.snapshot());
}

void rebuildMap(const std::vector<std::shared_ptr<const StoredScan>>& scans, TsdGrid& grid) {
  grid.clear();
  for (const auto& stored : scans)
    grid.integrate(mappingScan(stored->toEchoScan(), stored->labels), stored->sensor_pose);
}

}  // namespace reflection_classifier
