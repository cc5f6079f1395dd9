// The scan a navigation stack is given (postfilter/scan): per beam the nearest real obstacle,
// where glass and mirrors count as obstacles wherever a beam crosses one the post-filter knows,
// and no phantom is ever a range. A costmap or a SLAM node takes it as a plain LaserScan and
// needs to know nothing of multiple echoes or labels. ROS-free (Eigen only).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reflection_classifier/geometry.h"
#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/postfilter_options.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {

struct NavigationScanOptions {
  // m: a return this close behind a crossing is the surface itself, measured without the
  // error of the surface's placement (the post-filter's surface_band).
  double band = 0.05;
  // m: two surfaces whose ends lie this close to where their lines meet are closed into a
  // corner there (the post-filter's corner_margin: how far its fitted ends may fall short).
  // A glass case's fitted panes end a few centimetres before its corners; a beam through that
  // gap runs along the next pane's line and clears its cells in a costmap.
  double corner = 0.15;
};

// The options the post-filter's thresholds give (surface_band, corner_margin).
NavigationScanOptions navigationScanOptions(const PostFilterOptions& options);

struct NavigationScan {
  // One per beam, REP-117: a range in [range_min, range_max]; +inf where the beam measured no
  // object and crosses no known surface (nothing within range: a costmap clears along it);
  // NaN where its only returns are ones that are no obstacle to trust (noise, error codes,
  // reflections, returns behind a surface whose material is not known yet), so that a costmap
  // neither clears nor marks along it.
  std::vector<float> ranges;
  // The intensity of the return taken, 0 where the range is a crossing or none; empty when the
  // scan has no intensities.
  std::vector<float> intensities;
  size_t at_surfaces = 0;  // beams whose range is a surface crossing
};

// Range along the unit `direction` from the sensor at which it crosses the segment
// [surface.start, surface.end] (sensor frame); +inf when it passes beside or away from it.
double crossingRange(const Eigen::Vector2d& direction, const SurfaceLine& surface);

// The segments of `surfaces` with their corners closed (NavigationScanOptions::corner).
std::vector<SurfaceLine> closeCorners(std::vector<SurfaceLine> surfaces, double corner);

// Per beam of `scan` (labels one per return, the post-filter's): the first return kept as real
// (keptAsReal: what is seen through glass is real, what lies behind a mirror never is), unless
// the beam crosses one of the typed `surfaces` (sensor frame, corners closed) more than
// `options.band` before it; then the range of that crossing, whatever the beam returned there.
// All NaN when `labels` is not one per return.
void navigationScan(const EchoScan& scan, const std::vector<uint8_t>& labels,
                    const std::vector<SurfaceLine>& surfaces, const NavigationScanOptions& options,
                    NavigationScan& out);

// The same with the post-filter's surfaces in the fixed frame and the scan's sensor pose in
// it; only typed ones (glass, mirror, metal) stop beams (surfacesInSensorFrame).
void navigationScan(const EchoScan& scan, const std::vector<uint8_t>& labels,
                    const std::vector<GlobalSurface>& surfaces, const Pose2D& sensor_pose,
                    const NavigationScanOptions& options, NavigationScan& out);

}  // namespace reflection_classifier
