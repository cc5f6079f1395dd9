// The post-filter (Koch et al. 2016, section 4): a classification run finds global
// surfaces in the pooled pre-filter candidates of the scan history, relabels every stored return
// in front / on / behind them, and types each surface by the material rule from its evidence.
// The pieces: surface_labelling.h (labels, evidence), reflected_points.h (ICP test),
// material.h (the rule), pass_by_trigger.h (when to run). ROS-free; PCL stays in the .cpp files.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/point_cells.h"
#include "reflection_classifier/postfilter_options.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

struct ClassificationRun {
  std::vector<GlobalSurface> surfaces;
  std::vector<std::vector<uint8_t>> labels;  // per scan of the input, per return
  std::vector<Eigen::Vector2d> recovered;    // reflections mapped back to where the object is
  // The real returns of the history (ReflectionTest's target): labelling against the run's
  // surfaces asks them whether a return behind glass is the pane's reflection.
  std::shared_ptr<const PointDensity> real_returns;
  double seconds = 0.0;
};

// Extends `into` by `other` when both lie on one line (merge_angle, merge_distance) and their
// extents overlap or come within segment_gap; true, `into` unchanged, for a piece of it (both
// ends within merge_distance of it and within its extent); false, `into` unchanged, when they
// are different surfaces.
bool absorbSurface(GlobalSurface& into, const GlobalSurface& other, const PostFilterOptions& o);

// One classification run over `scans`, refining `previous` surfaces (ids are kept).
ClassificationRun classify(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                           const std::vector<GlobalSurface>& previous,
                           const PostFilterOptions& options);

// Points of the history whose current label (StoredScan::label, a run's once it has covered
// the scan) is one of `wanted`, thinned to one per `cell`, for the layer clouds.
std::vector<Eigen::Vector2d> layerPoints(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, const std::vector<uint8_t>& wanted,
    double cell);

}  // namespace reflection_classifier
