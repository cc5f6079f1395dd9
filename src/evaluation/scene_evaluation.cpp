#include "reflection_classifier/evaluation/scene_evaluation.h"

#include "reflection_classifier/evaluation/map_coverage.h"

#include <cmath>
#include <ctime>
#include <memory>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/io/scip_scan.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

struct EmulatedScan {
  EchoScan scan;
  Pose2D sensor_pose;
  int64_t stamp_ns = 0;
  std::vector<uint8_t> truth;
};

double processorSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

bool reflectiveLabel(uint8_t label) { return isSurfaceLabel(label) || isAffectedLabel(label); }

// The odometry's motion between two readings, with the systematic error asked for.
Pose2D odometryStep(const Pose2D& from, const Pose2D& to, const SceneEvaluationOptions& options) {
  Pose2D step = from.inverse().compose(to);
  const double driven = std::hypot(step.x, step.y);
  step.x *= 1.0 + options.odometry_scale_error;
  step.y *= 1.0 + options.odometry_scale_error;
  step.yaw = normalizeAngle(step.yaw + options.odometry_turn_per_metre * driven);
  return step;
}

// One pass of the chain over the scans; `mapping`: poses from the mapper, else the truth.
ChainEvaluation runChain(const std::vector<EmulatedScan>& scans, const emulator::World& world,
                         const std::vector<bool>& counted, const SceneEvaluationOptions& options,
                         bool mapping, SceneEvaluation& out, const EvaluationProgress& progress) {
  ChainEvaluation result;
  const double start = processorSeconds();
  ReflectionChain chain(options.chain, mapping, scans.front().sensor_pose);
  std::vector<std::shared_ptr<const StoredScan>> posed(scans.size());
  double squared = 0.0;
  const char* stage = mapping ? "chain, mapper poses" : "chain, truth poses";
  emulator::OdometryModel wheels(world.seed + 1);
  Pose2D last_odometry;
  for (size_t i = 0; i < scans.size(); ++i) {
    const EmulatedScan& s = scans[i];
    std::optional<Pose2D> odometry;
    if (mapping && options.odometry) {
      const Pose2D reading = wheels.update(s.sensor_pose);
      if (i > 0) odometry = odometryStep(last_odometry, reading, options);
      last_odometry = reading;
    }
    const ReflectionChain::Step step =
        chain.process(s.scan, s.stamp_ns,
                      mapping ? std::nullopt : std::optional<Pose2D>(s.sensor_pose), odometry);
    if (!mapping) {
      for (size_t k = 0; k < s.truth.size() && k < step.prefilter_labels.size(); ++k) {
        if (!s.scan.measured(k)) continue;
        const bool reflective = reflectiveLabel(s.truth[k]);
        const bool predicted = reflectiveLabel(step.prefilter_labels[k]);
        if (predicted) out.prefilter_precision.add(reflective);
        if (reflective) out.prefilter_recall.add(predicted);
      }
    }
    squared += (step.pose.translation() - s.sensor_pose.translation()).squaredNorm();
    posed[i] = StoredScan::fromScan(s.scan, step.prefilter_labels, step.pose, s.stamp_ns);
    if (progress && i % 200 == 0) progress(stage, i, scans.size());
  }
  const ClassificationRun run = chain.finish();
  result.reported = run.surfaces;
  result.trajectory_rms = std::sqrt(squared / scans.size());
  // Every scan's final labels, as classify_bag writes them to /postfilter/classified.
  for (size_t i = 0; i < scans.size(); ++i) {
    if (!posed[i]) continue;
    std::vector<uint8_t> labels;
    // The final run covered every scan.
    labelAgainstGlobalSurfaces(*posed[i], run.surfaces, options.chain.classifier.postfilter,
                               run.real_returns.get(), PrefilterVerdicts::kDropped, labels);
    result.labels.add(scans[i].truth, labels, scans[i].scan.ranges);
    if (!mapping && i % 4 == 0)
      appendLabelledPoints(scans[i].scan, labels, scans[i].sensor_pose, out.layer_points);
  }
  result.surfaces = scoreSurfaces(world, counted, run.surfaces, options.surface_end_tolerance);
  if (mapping) {
    TsdGrid refined(options.chain.mapper.grid);
    rebuildMap(chain.classifier().snapshot().scans, refined);
    out.map = toOccupancy(refined);
  }
  result.seconds = processorSeconds() - start;
  return result;
}

}  // namespace

SceneEvaluation evaluateScene(const emulator::GeneratedScene& scene,
                              const SceneEvaluationOptions& options,
                              const EvaluationProgress& progress) {
  SceneEvaluation out;
  out.seed = scene.world.seed;
  out.name = scene.world.name;
  out.layout = scene.layout;
  const emulator::ScannerModel model(scene.world, scene.world.seed);
  const size_t count = static_cast<size_t>(model.duration() / model.spec().scanPeriod()) + 1;
  scip::DataRequest full;
  full.name = "HE";
  std::vector<EmulatedScan> scans(count);
  std::vector<size_t> returns_on(scene.world.segments.size(), 0);
  for (size_t i = 0; i < count; ++i) {
    emulator::SimulatedScan simulated;
    model.scan(i, simulated);
    scip::toEchoScan(simulated.record, model.spec(), full, scans[i].scan);
    scans[i].sensor_pose = simulated.sensor_pose;
    scans[i].stamp_ns = static_cast<int64_t>(i) * 25000000;
    scans[i].truth = std::move(simulated.labels);
    for (int segment : simulated.surfaces)
      if (segment >= 0) ++returns_on[segment];
    if (progress && i % 200 == 0) progress("emulating", i, count);
  }
  out.scans = count;
  std::vector<bool> counted(returns_on.size());
  for (size_t i = 0; i < counted.size(); ++i)
    counted[i] = returns_on[i] >= options.min_surface_returns;

  out.truth_poses = runChain(scans, scene.world, counted, options, false, out, progress);
  out.mapped = runChain(scans, scene.world, counted, options, true, out, progress);
  out.map_score = scoreMap(out.map, scene.world, options.map_tolerance);
  for (int y = 0; y < out.map.height; ++y)
    for (int x = 0; x < out.map.width; ++x) {
      if (out.map.cells[static_cast<size_t>(y) * out.map.width + x] != 0) continue;
      ++out.free_cells;
      const Eigen::Vector2d centre(out.map.origin_x + (x + 0.5) * out.map.resolution,
                                   out.map.origin_y + (y + 0.5) * out.map.resolution);
      out.free_outside += !emulator::onFloor(scene, centre);
    }
  MapCoverage coverage;
  for (const EmulatedScan& s : scans) coverage.add(s.scan, s.truth, s.sensor_pose);
  coverage.score(out.map, out.coverage, out.coverage_through_glass);
  return out;
}

}  // namespace evaluation
}  // namespace reflection_classifier
