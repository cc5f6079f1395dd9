// A navigation scan (navigation_scan.h) scored against an emulated world: do beams stop at the
// glass and specular surfaces the post-filter knows, does any range lie behind a mirror, and is
// any beam cut short by a surface where the world has none. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/navigation_scan.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {
namespace evaluation {

// The nearest segment a ray from `origin` along the unit `direction` meets: its index and the
// range, -1 and +inf when none.
struct WorldHit {
  int segment = -1;
  double range = 0.0;
};
WorldHit firstWorldHit(const emulator::World& world, const Eigen::Vector2d& origin,
                       const Eigen::Vector2d& direction);
// The same among the segments that stop the straight beam: all but glass.
WorldHit firstOpaqueHit(const emulator::World& world, const Eigen::Vector2d& origin,
                        const Eigen::Vector2d& direction);

// The world's segments of one material class (truthMaterial) as surfaces, for behindASurface.
std::vector<GlobalSurface> worldSurfaces(const emulator::World& world, bool specular, bool glass);

struct NavigationScore {
  // Beams whose first segment in the world is glass or specular where a known typed surface
  // lies on it: hit when the beam ends within the tolerance of that segment.
  TruthShare stopped_at_surface;
  // Finite ranges: hit when the point lies behind a specular segment (a phantom).
  TruthShare behind_specular;
  // Of those hits, the ranges whose beam crossed the segment where a known typed surface lay on
  // it: the phantoms postfilter/scan let through itself, not the ones of a surface the
  // post-filter did not know yet.
  size_t behind_known_specular = 0;
  // Beams the surfaces shortened (the range is less than the scan's first real return), those
  // of them ending farther than the tolerance from every glass or specular segment, and of
  // these the ones ending short of the first segment that stops the beam (an obstacle in open
  // space, not a drop-out given the range of a wall or one behind it).
  size_t shortened = 0, shortened_off_surface = 0, shortened_into_open = 0;
};

// Scores one scan. `sensor`: the true sensor pose in the world; `ranges`: the navigation scan;
// `unshortened`: the same scan without surfaces (its first real returns); `known`: the
// post-filter's surfaces in a fixed frame lined up with the world (untyped ones are skipped).
void scoreNavigationScan(const emulator::World& world, const Pose2D& sensor, double angle_min,
                         double angle_increment, const std::vector<float>& ranges,
                         const std::vector<float>& unshortened,
                         const std::vector<GlobalSurface>& known, double tolerance,
                         NavigationScore& score);

// One scan of the chain as its postfilter/scan scores: navigationScan on the post-filter's
// `labels` and the surfaces it knew when it labelled the scan (`known`, placed by the labelling
// pose `sensor_pose`), against the same scan without surfaces, from the true pose `truth`.
void scoreChainScan(const emulator::World& world, const Pose2D& truth, const EchoScan& scan,
                    const std::vector<uint8_t>& labels, const std::vector<GlobalSurface>& known,
                    const Pose2D& sensor_pose, const NavigationScanOptions& options,
                    double tolerance, NavigationScore& score);

// Points every `step` m along the world's glass (`glass`) or specular segments, `margin` m from
// their ends (where the next segment's cells begin).
struct SurfacePoint {
  int segment = -1;
  Eigen::Vector2d point = Eigen::Vector2d::Zero(), normal = Eigen::Vector2d::UnitY();
};
std::vector<SurfacePoint> surfacePoints(const emulator::World& world, bool specular, bool glass,
                                        double margin, double step);

// Whether a scanner at `sensor`, its beams from angle_min to angle_max, sees the point
// directly: within `max_range`, the first segment its beam meets, and at least
// acos(min_facing) away from grazing (closer to grazing its beams fall cells apart on it).
bool seesDirectly(const emulator::World& world, const Pose2D& sensor, double angle_min,
                  double angle_max, const SurfacePoint& p, double max_range, double min_facing);

// Phantoms among `cells` (an occupancy grid's): farther than `max_distance` from every segment
// of the world, and behind a specular segment as seen from one of the `sensors` positions.
size_t phantomCells(const std::vector<Eigen::Vector2d>& cells, const emulator::World& world,
                    const std::vector<Eigen::Vector2d>& sensors, double max_distance);

}  // namespace evaluation
}  // namespace reflection_classifier
