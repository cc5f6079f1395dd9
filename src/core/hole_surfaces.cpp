#include "reflection_classifier/hole_surfaces.h"

#include <algorithm>
#include <cmath>

#include "reflection_classifier/mirror_backs.h"
#include "reflection_classifier/scan_blocks.h"
#include "reflection_classifier/surface_geometry.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

namespace {

// A silent beam is blocked when it passes this many real returns' worth of wall (3 x 3 cells of
// 5 cm, the ReflectionTest's density) on its way, short of the last kClearance before the line.
constexpr int kSolidReturns = 10;
constexpr double kClearance = 0.2;
constexpr double kStep = 0.05;
// More than this share of blocked beams: no mirror.
constexpr double kMaxBlockedShare = 0.2;

// trimToOpen: bins along the surface, the beams a bin needs before it counts as open, and how
// many scans are asked.
constexpr double kOpenBin = 0.05;
constexpr int kOpenBinBeams = 4;
constexpr size_t kOpenScans = 2000;
constexpr double kMinHoleLength = 0.3;

bool blocked(const PooledCrossing& c, const PointDensity& real_returns) {
  const Eigen::Vector2d beam = c.crossing.point - c.sensor;
  const double length = beam.norm();
  const Eigen::Vector2d d = beam / std::max(length, 1e-9);
  for (double t = kStep; t < length - kClearance; t += kStep)
    if (real_returns.around(c.sensor + t * d) >= kSolidReturns) return true;
  return false;
}

}  // namespace

bool nearNormal(const HoleCrossing& crossing) { return crossing.facing >= kNearNormalFacing; }

std::vector<PooledCrossing> poolHoleCrossings(
    const std::vector<std::shared_ptr<const StoredScan>>& scans,
    const std::vector<GlobalSurface>& found, const std::vector<GlobalSurface>& previous,
    double min_facing, double band, int threads) {
  std::vector<GlobalSurface> surfaces = found, excluded;
  for (const GlobalSurface& s : previous) {
    surfaces.push_back(s);
    if (!isSpecular(s.material)) excluded.push_back(s);
  }
  return gatherInBlocks<PooledCrossing>(
      scans.size(), threads, [&](size_t begin, size_t end, std::vector<PooledCrossing>& out) {
        for (size_t i = begin; i < end; ++i) {
          const Eigen::Vector2d sensor = scans[i]->sensor_pose.translation();
          for (const HoleCrossing& c : holeCrossings(*scans[i], min_facing)) {
            // Behind a pane a beam may be silent because the pane reflected it away, and walls
            // seen through panes make no flank: the rooms behind two panes of a corridor line
            // up across it.
            if (onASurface(c.point, excluded, band) ||
                behindASurface(c.point, sensor, surfaces, band) ||
                behindASurface(c.left_flank, sensor, surfaces, band) ||
                behindASurface(c.right_flank, sensor, surfaces, band))
              continue;
            out.push_back({c, sensor, onASurface(c.point, found, band)});
          }
        }
      });
}

bool sensorPassedThrough(const GlobalSurface& surface,
                         const std::vector<std::shared_ptr<const StoredScan>>& scans) {
  const Eigen::Vector2d normal = surface.normal(), direction = surface.direction();
  const double length = surface.length();
  for (size_t i = 1; i < scans.size(); ++i) {
    const Eigen::Vector2d a = scans[i - 1]->sensor_pose.translation();
    const Eigen::Vector2d b = scans[i]->sensor_pose.translation();
    const double side_a = normal.dot(a - surface.start), side_b = normal.dot(b - surface.start);
    if ((side_a > 0.0) == (side_b > 0.0) || side_a == side_b) continue;
    const Eigen::Vector2d at = a + side_a / (side_a - side_b) * (b - a);
    const double along = direction.dot(at - surface.start);
    if (along >= 0.0 && along <= length) return true;
  }
  return false;
}

bool passedHeadOn(const GlobalSurface& surface,
                  const std::vector<std::shared_ptr<const StoredScan>>& scans, double band) {
  const Eigen::Vector2d normal = surface.normal(), direction = surface.direction();
  const double length = surface.length();
  int passed = 0, answered = 0;
  for (const auto& scan : scans) {
    const Eigen::Vector2d sensor = scan->sensor_pose.translation();
    const double distance = normal.dot(surface.start - sensor);  // along +normal to the line
    const double along = direction.dot(sensor - surface.start);
    if (!(std::abs(distance) > band && std::abs(distance) <= kHeadOnRange && along >= 0.0 &&
          along <= length))
      continue;
    // The beams within kHeadOnAngle of the normal towards the line.
    const Eigen::Vector2d towards = distance > 0.0 ? normal : Eigen::Vector2d(-normal);
    const double heading =
        normalizeAngle(std::atan2(towards.y(), towards.x()) - scan->sensor_pose.yaw);
    if (!beamAnglesUsable(scan->angle_min, scan->angle_increment)) continue;
    const double increment = scan->angle_increment;
    const double centre = (heading - scan->angle_min) / increment;
    const double spread = kHeadOnAngle / std::abs(increment);
    const int64_t first = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(centre - spread)));
    const int64_t last = std::min<int64_t>(static_cast<int64_t>(scan->beams()) - 1,
                                           static_cast<int64_t>(std::floor(centre + spread)));
    for (int64_t b = first; b <= last; ++b) {
      const double crossing = std::abs(distance) / std::cos(scan->angle(b) - heading);
      const uint32_t k0 = scan->firstReturn(b), k1 = k0 + scan->echoes(b);
      bool on = false, in_front = false, error = false;
      for (uint32_t k = k0; k < k1; ++k) {
        error = error || scan->range_mm[k] == StoredScan::kError;
        if (!scan->measured(k)) continue;
        const double r = scan->range(k);
        on = on || std::abs(r - crossing) <= band;
        in_front = in_front || r < crossing - band;
      }
      // Something in front of the line hides it, and an error code may be a receiver that a
      // mirror's lobe saturated: such a beam says nothing about the surface.
      if (on) {
        ++answered;
      } else if (!in_front && !error) {
        ++passed;
      }
    }
  }
  return passed >= kHeadOnBeams && passed > answered;
}

void growOverCrossings(GlobalSurface& surface, const std::vector<PooledCrossing>& pooled,
                       double band, double gap) {
  const Eigen::Vector2d origin = surface.start, direction = surface.direction();
  const Eigen::Vector2d normal = surface.normal();
  std::vector<double> along;
  size_t on = 0, silent = 0;
  const double length = surface.length();
  for (const PooledCrossing& c : pooled) {
    if (c.on_found || c.crossing.facing < kNearNormalFacing ||
        std::abs(normal.dot(c.crossing.point - origin)) > band)
      continue;
    const double a = direction.dot(c.crossing.point - origin);
    along.push_back(a);
    if (a >= 0.0 && a <= length) {
      ++on;
      silent += c.crossing.silent;
    }
  }
  // Where the room in the mirror lies out of reach the whole mirror is silent, and a silent
  // hole is whole: the few crossings that bring something back beside it are its edges' mixed
  // pixels (a training corridor's far mirror grew by 0.2 m over them).
  if (on == 0 || silent >= kSilentMirrorShare * on) return;
  std::sort(along.begin(), along.end());
  double from = 0.0, to = length;
  // Upwards from the end, then downwards from the start, each step at most `gap`.
  for (double a : along)
    if (a > to && a <= to + gap) to = a;
  for (auto a = along.rbegin(); a != along.rend(); ++a)
    if (*a < from && *a >= from - gap) from = *a;
  surface.start = origin + from * direction;
  surface.end = origin + to * direction;
}

void alignToFlanks(GlobalSurface& surface, const std::vector<PooledCrossing>& pooled, double band) {
  constexpr size_t kMinFlanks = 10;
  std::vector<Eigen::Vector2d> flanks;
  for (const PooledCrossing& c : pooled) {
    if (c.on_found || !onSurface(c.crossing.point, surface, band)) continue;
    flanks.push_back(c.crossing.left_flank);
    flanks.push_back(c.crossing.right_flank);
  }
  if (flanks.size() < kMinFlanks) return;
  std::vector<int> all(flanks.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const LineFit wall = fitLine(flanks, all);
  const auto onWall = [&](const Eigen::Vector2d& p) {
    return wall.centroid + wall.direction.dot(p - wall.centroid) * wall.direction;
  };
  surface.start = onWall(surface.start);
  surface.end = onWall(surface.end);
}

bool walledAtBothEnds(const GlobalSurface& surface,
                      const std::vector<std::shared_ptr<const StoredScan>>& sampled, double band) {
  // sidedCrossings leaves the last 0.1 m of a line out at either end.
  constexpr double kPastEnd = 0.5;
  const Eigen::Vector2d d = surface.direction();
  for (const auto& [end, outwards] : {std::pair{surface.start, Eigen::Vector2d(-d)},
                                      std::pair{surface.end, Eigen::Vector2d(d)}}) {
    GlobalSurface past;
    past.start = end;
    past.end = end + kPastEnd * outwards;
    const SidedCrossings c = sidedCrossings(past, sampled, band);
    const int stopped = c.stopped[0] + c.stopped[1];
    const int passed = c.passed[0] + c.passed[1] - c.silent[0] - c.silent[1];
    if (stopped < kWalledBeams || stopped < kWalledShare * (stopped + passed)) return false;
  }
  return true;
}

bool trimToOpen(GlobalSurface& surface, const std::vector<std::shared_ptr<const StoredScan>>& scans,
                double band) {
  const LineCrossings counts = countCrossings(scans, surface.start, surface.end, band,
                                              kNearNormalFacing, kOpenBin, kOpenScans);
  const auto open = [&](size_t i) {
    return counts.open[i] + counts.on[i] >= kOpenBinBeams && counts.open[i] >= counts.on[i];
  };
  size_t lo = 0, hi = counts.open.size();
  while (lo < hi && !open(lo)) ++lo;
  while (hi > lo && !open(hi - 1)) --hi;
  const double length = surface.length();
  const Eigen::Vector2d origin = surface.start, direction = surface.direction();
  const double from = lo * kOpenBin, to = std::min(length, hi * kOpenBin);
  if (to - from < kMinHoleLength) return false;
  surface.start = origin + from * direction;
  surface.end = origin + to * direction;
  return true;
}

HoleSurface describeHole(const GlobalSurface& surface, const std::vector<PooledCrossing>& pooled,
                         double band) {
  HoleSurface hole;
  hole.surface = surface;
  size_t on = 0;
  std::vector<const PooledCrossing*> silent;
  for (const PooledCrossing& c : pooled) {
    if (c.on_found || !onSurface(c.crossing.point, surface, band)) continue;
    ++on;
    if (c.crossing.silent) silent.push_back(&c);
  }
  if (on == 0) return hole;
  hole.silent_share = static_cast<double>(silent.size()) / on;
  if (silent.empty()) return hole;
  std::vector<double> facing;
  for (const PooledCrossing* c : silent) facing.push_back(c->crossing.facing);
  std::nth_element(facing.begin(), facing.begin() + facing.size() / 2, facing.end());
  hole.silent_facing = facing[facing.size() / 2];
  const size_t stride = std::max<size_t>(1, silent.size() / HoleSurface::kSilentSample);
  for (size_t i = 0; i < silent.size() && hole.silent_sample.size() < HoleSurface::kSilentSample;
       i += stride)
    hole.silent_sample.push_back(*silent[i]);
  return hole;
}

bool silentMirror(const HoleSurface& hole, const PointDensity& real_returns) {
  if (hole.silent_share < kSilentMirrorShare || hole.silent_facing < kNearNormalFacing)
    return false;
  size_t blocked_beams = 0;
  for (const PooledCrossing& c : hole.silent_sample) blocked_beams += blocked(c, real_returns);
  return blocked_beams <= kMaxBlockedShare * hole.silent_sample.size();
}

}  // namespace reflection_classifier
