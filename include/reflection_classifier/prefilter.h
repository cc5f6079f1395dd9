// The pre-filter, per scan (Koch et al. 2016, section 3): isolated returns, echo
// differences, RANSAC surfaces and in-front / on / behind labels. ROS-free; PCL stays in the .cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reflection_classifier/beam_directions.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {

struct PreFilterOptions {
  double echo_difference = 0.05;   // m: last minus first echo that marks a reflective surface
  double sparse_threshold = 0.05;  // m: a return without a neighbour this close is NOISE
  int sparse_window = 3;           // beams on each side searched for a neighbour
  // rad: a return without such a neighbour is kept when it continues the line through returns
  // of the neighbouring beams and that line meets its beam at this angle or more (a wall at
  // grazing incidence); a depth jump, mixed pixels on it included, meets the beam at less.
  double continuity_angle = 0.07;
  double ransac_threshold = 0.04;  // m: inlier distance of the line model
  int ransac_iterations = 100;
  int ransac_min_points = 20;   // candidate inliers a line needs (the paper's "points to fit")
  int min_surface_points = 40;  // returns on a segment (any echo count) it needs to count
  double surface_band = 0.05;   // m: epsilon band around the surface line ("on")
  double segment_gap = 0.25;    // m: a gap this wide along a line splits it in two
  double specular_lobe = 0.09;  // rad: half width of the single-echo region of a mirror
  int max_surfaces = 8;
};

// A straight surface in the sensor frame: points p with normal.dot(p) == offset between the
// end points, `start` at the smaller beam angle.
struct SurfaceLine {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0.0;
  int inliers = 0;  // candidates (multi-echo first returns) on it
  int support = 0;  // all returns on it, single-echo ones included
  // Final labels for returns on and behind it; REFLECTIVE/AFFECTED when the type is unknown.
  uint8_t on_label = kReflective;
  uint8_t behind_label = kAffected;
};

struct PreFilterResult {
  std::vector<uint8_t> labels;  // one per return of the scan
  std::vector<SurfaceLine> surfaces;
  size_t candidates = 0;  // first echoes with an echo difference
  size_t noise = 0;
};

// Step 1: Cartesian point of every return (NaN for unmeasured ones).
void computePoints(const EchoScan& scan, const BeamDirections& directions,
                   std::vector<Eigen::Vector2f>& points);
// Step 2: NaN returns and returns without a near neighbour become NOISE, others VALID.
size_t markIsolated(const EchoScan& scan, const std::vector<Eigen::Vector2f>& points,
                    const PreFilterOptions& options, std::vector<uint8_t>& labels);
// Step 3: indices of first echoes whose last echo lies more than echo_difference behind.
void findCandidates(const EchoScan& scan, const std::vector<uint8_t>& labels,
                    const PreFilterOptions& options, std::vector<uint32_t>& candidates);
// Step 4: RANSAC lines through the candidates, refined, split at gaps, and kept when enough
// returns of the scan lie on them.
std::vector<SurfaceLine> fitSurfaces(const EchoScan& scan, const BeamDirections& directions,
                                     const std::vector<Eigen::Vector2f>& points,
                                     const std::vector<uint32_t>& candidates,
                                     const PreFilterOptions& options);
// Beams [begin, end] whose direction passes between the surface's end points.
bool sectorOf(const EchoScan& scan, const SurfaceLine& surface, int64_t& begin, int64_t& end);
// Step 5: every measured return inside a surface's sector relabelled in front / on / behind.
// A return already labelled by a nearer surface keeps the stronger verdict.
void labelAgainstSurfaces(const EchoScan& scan, const BeamDirections& directions,
                          const std::vector<SurfaceLine>& surfaces, double band,
                          std::vector<uint8_t>& labels);

// Per beam the nearest measured return kept for mapping (keptForMapping): the scan a mapper
// is given. NaN where the beam measured only returns that are not kept (a reflection says
// nothing about the free space along the straight beam beyond the surface, a drop-out of a pane
// nothing about the pane), or where its "no return" is labelled as gone into a mirror; +inf
// where it measured nothing.
void mappingRanges(const EchoScan& scan, const std::vector<uint8_t>& labels,
                   std::vector<float>& ranges);
// Per beam the nearest return seen through glass (TRANSPARENT_AFFECTED; +inf where none, and
// where the beam met the pane at less than the post-filter's glass_reflection_angle, whose
// returns may be reflections, or where the pane's angle is unknown: no pane echo within 4 beams
// on either side) and the nearest return on the glass before it (TRANSPARENT; NaN where the
// pane gave no echo).
void throughGlassRanges(const EchoScan& scan, const std::vector<uint8_t>& labels,
                        std::vector<float>& through_glass, std::vector<float>& pane);

class PreFilter {
 public:
  explicit PreFilter(const PreFilterOptions& options = PreFilterOptions()) : options_(options) {}
  void setOptions(const PreFilterOptions& options) { options_ = options; }
  const PreFilterOptions& options() const { return options_; }

  // Surfaces whose material is known (from the post-filter), in this scan's sensor frame.
  void setKnownSurfaces(std::vector<SurfaceLine> surfaces) { known_ = std::move(surfaces); }

  // Labels every return of `scan`. The scan must be consistent (see EchoScan).
  void process(const EchoScan& scan, PreFilterResult& result);

 private:
  PreFilterOptions options_;
  std::vector<SurfaceLine> known_;
  BeamDirections directions_;
  std::vector<Eigen::Vector2f> points_;
  std::vector<uint32_t> candidates_;
};

}  // namespace reflection_classifier
