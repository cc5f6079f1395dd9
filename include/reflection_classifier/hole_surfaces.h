// Surfaces from holes in walls (hole_crossings.h), pooled over the history, and the test that
// makes one of them a mirror. A hole is no proof, a doorway is one too: classify keeps a hole
// surface only where the reflected-points test finds the room behind it a reflection, or where
// it is a silent mirror (silentMirror). ROS-free.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <vector>

#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/hole_crossings.h"
#include "reflection_classifier/point_cells.h"

namespace reflection_classifier {

// A hole crossing and the sensor position of the scan it came from.
struct PooledCrossing {
  HoleCrossing crossing;
  Eigen::Vector2d sensor = Eigen::Vector2d::Zero();
  bool on_found = false;  // on a surface the echoes found: no evidence of the hole's own
};

// The hole crossings of every stored scan (beams seen at least `min_facing` rad off grazing),
// apart from those on `previous` surfaces that are no specular (a known mirror may grow by its
// hole), and those whose beam or flank the scan saw through a found or previous surface. Those
// on a `found` surface are marked: they place a hole's line, and the rest tell what it is. In
// scan order, the scans spread over `threads` threads (scan_blocks.h).
std::vector<PooledCrossing> poolHoleCrossings(
    const std::vector<std::shared_ptr<const StoredScan>>& scans,
    const std::vector<GlobalSurface>& found, const std::vector<GlobalSurface>& previous,
    double min_facing, double band, int threads = 1);

// Of the crossings on a far mirror, at least this share are silent (silentMirror).
constexpr double kSilentMirrorShare = 0.9;

// A crossing seen within 45 degrees of the wall's normal: what a mirror's hole gives from every
// pose, and a wall, which loses returns only at grazing incidence, does not. Hole surfaces are
// fitted through these, silent or not: a mirror whose image lies within reach brings its phantom
// room back through every beam, and the reflected-points test tells it from a doorway.
bool nearNormal(const HoleCrossing& crossing);

// Grows a hole surface along its line over the crossings (on no found surface) seen within 45
// degrees of its normal, silent or not, that continue it with no gap wider than `gap`: a
// corridor's far mirror shows the corridor on in its room, within reach, and only part of its
// hole is silent. A doorway with a room behind has no silent part to grow from, and a hole at
// least kSilentMirrorShare silent does not grow.
void growOverCrossings(GlobalSurface& surface, const std::vector<PooledCrossing>& pooled,
                       double band, double gap);

// Lays a hole surface on the line through the flanks of its crossings (on no found surface):
// the wall either side of the hole, seen from every pose. The line through the crossings tilts
// with each scan's flank fit, and a far mirror's image turns by twice the tilt (2 degrees left a
// corridor's far mirror fitting none of its reflections). Unchanged with fewer than 10 flanks.
void alignToFlanks(GlobalSurface& surface, const std::vector<PooledCrossing>& pooled, double band);

// Whether the wall goes on past both ends of a hole surface: of the beams of `sampled` that
// cross its line within 0.1 to 0.4 m past either end (within 45 degrees of the normal) and bring
// something back, at least kWalledShare stop on it, and at least kWalledBeams do. A hole that
// brings the room back has no silence to show it is a mirror's; a few objects that line up from
// some poses (a door jamb and an exhibit seen through a pane) frame such a hole too, with open
// space past their ends. Beams that bring nothing back say nothing: a far wall drops returns.
constexpr double kWalledShare = 0.8;
constexpr int kWalledBeams = 50;
bool walledAtBothEnds(const GlobalSurface& surface,
                      const std::vector<std::shared_ptr<const StoredScan>>& sampled, double band);

struct HoleSurface {
  GlobalSurface surface;
  // Of the crossings within `band` of it and on no found surface, those that are silent.
  double silent_share = 0.0;
  double silent_facing = 0.0;                 // median |cos| of incidence of the silent ones
  std::vector<PooledCrossing> silent_sample;  // up to kSilentSample of them, evenly spread
  // On the line of a surface the echoes found, which it extends (classify).
  bool extends_found = false;
  static constexpr size_t kSilentSample = 64;
};

// Whether the sensor went through the surface between two consecutive stored scans: then it is
// no surface at all (beams through a doorway and a pane beyond it line up with the rooms' walls
// behind, and a corridor's far mirror makes the beams between them silent).
bool sensorPassedThrough(const GlobalSurface& surface,
                         const std::vector<std::shared_ptr<const StoredScan>>& scans);

// Whether beams that met the surface head-on (within kHeadOnAngle of its normal, from at most
// kHeadOnRange) went through it more often than they came back from its line, and at least
// kHeadOnBeams did. A mirror or a metal panel sends such a beam straight back along its lobe:
// within a few metres every one drawn answers it, the narrowest lobe (n = 10 000) and the
// weakest (k = 1.2) included. A doorway lets it through, and so does the line across a corridor
// whose walls go on beyond it, silent at grazing incidence: that corridor looks like the mirror
// image of itself.
constexpr double kHeadOnAngle = 0.25 * M_PI / 180.0;  // rad: the UTM-30LX-EW's beam spacing
constexpr double kHeadOnRange = 4.0;                  // m
constexpr int kHeadOnBeams = 10;
bool passedHeadOn(const GlobalSurface& surface,
                  const std::vector<std::shared_ptr<const StoredScan>>& scans, double band);

// Trims a hole surface to where beams from within 45 degrees of its normal pass it open at
// least as often as they meet a return on it: a weak far wall drops returns at random, and
// its gaps join a mirror's hole beside it, but there the wall still answers most beams. False
// when less than 0.3 m remains.
bool trimToOpen(GlobalSurface& surface, const std::vector<std::shared_ptr<const StoredScan>>& scans,
                double band);

// The crossings' evidence on a surface fitted through them.
HoleSurface describeHole(const GlobalSurface& surface, const std::vector<PooledCrossing>& pooled,
                         double band);

// Whether a hole surface is a mirror whose image lies beyond the scanner's reach: nine in ten of
// its crossing beams bring nothing back, seen within 45 degrees of the normal, and they reach
// it through open space. A metal panel's weak diffuse returns fill its hole; a wall loses its
// returns only at grazing incidence (wall holes in the training scenes were seen 62 degrees or
// more off the normal, far-wall mirrors within 21); beams that pass a wall the history saw
// again and again (`real_returns`) before reaching the line, beyond a corner or through a
// pane, run where the hole's line is no wall.
bool silentMirror(const HoleSurface& hole, const PointDensity& real_returns);

}  // namespace reflection_classifier
