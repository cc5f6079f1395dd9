// Stored scans labelled against the global surfaces: which beams cross a surface, in front /
// on / behind verdicts by material, and the evidence a labelling pass collects for the material
// rule (Phong samples, per-scan I2/I1, the returns behind for the reflected-points test).
// ROS-free.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/law_fit.h"
#include "reflection_classifier/point_cells.h"
#include "reflection_classifier/postfilter_options.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/reflected_points.h"

namespace reflection_classifier {

// What one labelling pass learns about a surface.
struct SurfaceEvidence {
  LawFit phong;                      // ln(I max(s, 0.7)^2) against ln cos theta (x2 = 0)
  std::vector<double> factors;       // per scan I2/I1
  LawFit first_returns;              // ln I1 against ln cos theta and ln s, on the factors' beams
  std::vector<BehindPoints> behind;  // scans with min_reflected_points or more
  int observations = 0;
  // Adds the evidence of scans labelled after these (a run labels blocks of scans apart).
  void join(SurfaceEvidence&& later);
};

// A segment [start, end] of the fixed frame as one scan sees it: its line in the sensor frame
// (normal away from the sensor) and the beams that may cross it. False when the sensor stands
// on the line or the segment lies behind it.
struct SegmentView {
  Eigen::Vector2d a, along, normal;
  double offset = 0.0;
  int64_t begin = 0, end = -1;
};

bool viewSegment(const StoredScan& scan, const Eigen::Vector2d& start, const Eigen::Vector2d& end,
                 SegmentView& view);

// Where each beam of the view's sector that faces the line (facing >= min_facing, and never
// parallel to it) crosses it: visit(beam, first return, end of its returns, direction, facing,
// crossing range, u), u the distance along the segment from its start (outside [0, length] for
// a beam that passes beside an end: the sector is half a beam wider on each side than the
// segment).
template <typename Visit>
void forEachCrossing(const StoredScan& scan, const SegmentView& view, double min_facing,
                     Visit&& visit) {
  constexpr double kParallel = 1e-3;  // facing below which the crossing range is meaningless
  min_facing = std::max(min_facing, kParallel);
  const BeamDirections& directions = scan.directions();
  uint32_t next = scan.firstReturn(static_cast<size_t>(view.begin));
  for (int64_t i = view.begin; i <= view.end; ++i) {
    const uint32_t first = next;
    next += scan.echoes(i);
    const Eigen::Vector2d& d = directions[i];
    const double facing = view.normal.dot(d);
    if (facing < min_facing) continue;
    const double crossing = view.offset / facing;
    visit(static_cast<size_t>(i), first, next, d, facing, crossing,
          view.along.dot(crossing * d - view.a));
  }
}

// What the pre-filter's own verdicts (REFLECTIVE, AFFECTED) count for on returns that no global
// surface judges. A scan no run has covered yet keeps them: the pre-filter may have seen a
// surface before any run found it. A run drops them: a surface the whole history does not bear
// out was one scan's misfit (on the training scenes dropping them leaves 0.10 % of the valid
// returns removed, not 0.54 %, and 0.35 % of the phantoms kept, not 0.32 %). A run's evidence
// keeps only those the pre-filter drew from the scan's own echoes: its typed verdicts come from
// the known surfaces, an earlier run's output, and would feed back each run's misfits and stale
// ends into the next (with a run every 5 s a hall's aluminium panel becomes glass). NOISE stays
// either way.
enum class PrefilterVerdicts { kKept, kScanOwn, kDropped };

// Labels one scan (from its pre-filter labels, as `verdicts` says) against the surfaces; with
// `evidence` (one per surface) also collects the material evidence, `scan_index` naming the
// scan in it. With `real_returns` (a run's, fixed frame) a return behind glass whose mirror
// image across the pane lands on them, or on their second set (the returns seen behind a
// surface), is a reflection (within glass_reflection_angle of the plane).
void labelScan(const StoredScan& scan, size_t scan_index,
               const std::vector<GlobalSurface>& surfaces, const PostFilterOptions& options,
               const PointDensity* real_returns, PrefilterVerdicts verdicts,
               std::vector<uint8_t>& labels, std::vector<SurfaceEvidence>* evidence);

// The angle to its plane (rad) within which a glass surface reflects, as the first returns behind
// it show: from glass_reflection_angle on, in steps of 1 degree, while at least half of a step's
// returns (20 or more) have their mirror image on `real` or on a return of their own scan, over
// the behind points of at most 300 evenly spread scans. Glass turns from window to mirror at an
// incidence its coating and the wavelength decide, 55 to 85 degrees in the physics drawn; a fixed
// angle left the reflections of the steepest mirroring panes as objects seen through them. Never
// below glass_reflection_angle, which stands where the returns do not tell.
double reflectionAngleOf(const GlobalSurface& surface, const std::vector<BehindPoints>& behind,
                         const std::vector<std::shared_ptr<const StoredScan>>& scans,
                         const PointDensity& real, const PostFilterOptions& options);

// Labels of one scan against known surfaces (typed ones give their final labels) and the real
// returns of the run that typed them (may be null).
void labelAgainstGlobalSurfaces(const StoredScan& scan, const std::vector<GlobalSurface>& surfaces,
                                const PostFilterOptions& options, const PointDensity* real_returns,
                                PrefilterVerdicts verdicts, std::vector<uint8_t>& labels);

// A surface's line through the first returns on it (within `band`) of beams at least
// asin(min_facing) off its plane, from 1 m before its start to 1 m after its end: its own, a
// mirror's specular peak, the wall it is flush with; twice, from at most 1000 evenly spread
// scans. The ends move onto the new line when both move less than `band`. A short piece's
// fitted line is degrees off under centimetres of range noise, and a far reflection mirrored
// across it lands metres from what it shows: a far-wall mirror's piece 0.38 m long, 2.5 deg
// off, had 7 % of the reflections behind it land and was never grown; a far-wall mirror
// 1.36 m long and 0.8 deg off fitted in 8 to 52 % of its tested scans, run by run.
void refitLine(const std::vector<std::shared_ptr<const StoredScan>>& scans, double band,
               double min_facing, GlobalSurface& surface);

// Per bin of `bin` m along [a, b]: the beams that cross it at least asin(min_facing) off its
// plane, those whose first return lies on the line (within `band`) and those that pass it open
// (no return, or the first more than `band` behind); beams stopped in front count for neither.
// At most about `max_scans` scans, evenly spread, are asked.
struct LineCrossings {
  std::vector<int> on, open;
};
LineCrossings countCrossings(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                             const Eigen::Vector2d& a, const Eigen::Vector2d& b, double band,
                             double min_facing, double bin, size_t max_scans);

}  // namespace reflection_classifier
