// One generated scene through the offline chain, scored against its truth: the scene's
// trajectory emulated scan by scan, the chain (the core's ReflectionChain, as classify_bag runs
// it) once with the truth poses and once estimating them with the mapper (classify_bag --map,
// no tf), and every figure the generalization table asks for. ROS-free.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reflection_classifier/chain.h"
#include "reflection_classifier/emulator/scene_generator.h"
#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/evaluation/layer_image.h"
#include "reflection_classifier/evaluation/navigation_truth.h"
#include "reflection_classifier/evaluation/surface_scores.h"
#include "reflection_classifier/occupancy_map.h"

namespace reflection_classifier {
namespace evaluation {

struct SceneEvaluationOptions {
  ChainOptions chain;
  // A reflective segment counts when at least this many returns of the drive lie on or behind
  // it: one the robot barely saw cannot be asked for.
  size_t min_surface_returns = 150;
  double surface_end_tolerance = 0.15;  // m
  double map_tolerance = 0.15;          // m, occupied cells farther from the world are ghosts
  double navigation_tolerance = 0.1;    // m, a range this close to a segment ends on it
  // The mapped run given wheel odometry, as the robot of scripts/demo.sh has it: the emulator's
  // OdometryModel along the sensor's path (white noise), plus a systematic error.
  bool odometry = false;
  double odometry_scale_error = 0.0;     // share of each step's translation
  double odometry_turn_per_metre = 0.0;  // rad of yaw error per metre driven
};

struct ChainEvaluation {
  LabelScores labels;  // the final labels of every scan against the truth
  SurfaceScore surfaces;
  std::vector<GlobalSurface> reported;
  double trajectory_rms = 0.0;  // m, sensor positions against the truth (mapped run)
  double seconds = 0.0;         // processor time of the run
};

struct SceneEvaluation {
  uint32_t seed = 0;
  std::string name, layout;
  size_t scans = 0;
  ChainEvaluation truth_poses, mapped;
  // The pre-filter of the truth-pose run, per return: a return is reflective when it lies on or
  // behind a reflective surface, predicted when the pre-filter says so.
  TruthShare prefilter_precision, prefilter_recall;
  // The truth-pose run's postfilter/scan, each scan's as the node publishes it: on the surfaces
  // known when the scan came, none yet on the first pass by a surface.
  NavigationScore navigation;
  // The mapped run's refined map: ghosts (occupied cells off the world) and free cells outside
  // the floor (behind the outer walls).
  OccupancyMap map;
  MapScore map_score;
  size_t free_cells = 0, free_outside = 0;
  // The real surfaces the drive saw that the refined map holds (map_coverage.h).
  TruthShare coverage, coverage_through_glass;
  std::vector<LabelledPoint> layer_points;  // truth-pose run's final labels, every 4th scan
};

// Called now and then with what is being done, how far and out of how much.
using EvaluationProgress = std::function<void(const char* stage, size_t done, size_t total)>;

SceneEvaluation evaluateScene(const emulator::GeneratedScene& scene,
                              const SceneEvaluationOptions& options,
                              const EvaluationProgress& progress = {});

}  // namespace evaluation
}  // namespace reflection_classifier
