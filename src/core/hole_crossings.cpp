#include "reflection_classifier/hole_crossings.h"

#include <cmath>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/surface_geometry.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

namespace {

// Beams of wall on each side of a gap: five at 0.25 degrees span 20 cm at 10 m, enough to tell a
// straight wall from an edge and to carry its line across the gap.
constexpr int kFlankBeams = 5;
constexpr int kMinGapBeams = 3;
// Flank returns off the joint line of both flanks by more than this are no straight wall (range
// noise is 1 cm to 10 m, 3 cm beyond).
constexpr double kFlankTolerance = 0.05;
// How far behind the wall's line a return in the gap must lie: clear of range noise and of a
// recess, while the room in a mirror lies metres behind it.
constexpr double kBehindDepth = 0.3;
constexpr double kMinGapLength = 0.3;
constexpr double kMaxGapLength = 3.0;
// A gap wider than this is the open side of a room, not a hole in one wall: 45 degrees.
constexpr size_t kMaxGapBeams = 180;
// Walls the sensor nearly touches are no evidence: their line, carried over from a few
// millimetres of flank, points anywhere.
constexpr double kMinWallDistance = 0.5;

// Range along the beam in direction d to the line normal.dot(p) == offset; <= 0 when the beam
// runs away from it or along it.
double rangeToLine(const LineFit& line, const Eigen::Vector2d& d) {
  const double facing = line.normal.dot(d);
  return std::abs(facing) < 1e-3 ? 0.0 : line.offset / facing;
}

// holeCrossings' per-beam arrays, one set per thread.
struct BeamFronts {
  std::vector<Eigen::Vector2d> front;
  std::vector<double> range;
  std::vector<uint8_t> has, wall, silent;
};

}  // namespace

std::vector<HoleCrossing> holeCrossings(const StoredScan& scan, double min_facing) {
  std::vector<HoleCrossing> crossings;
  const size_t n = scan.beams();
  // The front return of each beam in the sensor frame, if any (range 0 without). Reused per
  // thread: a run asks this of every stored scan.
  thread_local BeamFronts fronts;
  fronts.front.assign(n, Eigen::Vector2d::Zero());
  fronts.range.assign(n, 0.0);
  fronts.has.assign(n, 0);
  fronts.wall.assign(n, 0);
  fronts.silent.assign(n, 1);
  // Through plain pointers: in a shared library every use of a thread_local looks its address
  // up, and a byte stored may alias a vector's own pointers, which the loops then reload (a
  // third of this function's time).
  Eigen::Vector2d* const front = fronts.front.data();
  double* const range = fronts.range.data();
  uint8_t* const has = fronts.has.data();
  uint8_t* const wall = fronts.wall.data();
  uint8_t* const silent = fronts.silent.data();
  const BeamDirections& direction = scan.directions();
  uint32_t next = 0;
  for (size_t b = 0; b < n; ++b) {
    const uint32_t begin = next;
    next += scan.echoes(b);
    for (uint32_t k = begin; k < next; ++k) {
      if (!scan.measured(k)) continue;
      silent[b] = 0;
      if (scan.prefilterLabel(k) == kNoise) continue;
      range[b] = scan.range(k);
      front[b] = range[b] * direction[b];
      has[b] = 1;
      // Phantoms the pre-filter knows, and surfaces, make no flank: a phantom wall behind a
      // mirror has gaps too.
      wall[b] = scan.prefilterLabel(k) == kValid;
      break;
    }
  }
  const auto flankOk = [&](size_t first) {
    if (first + kFlankBeams > n) return false;
    for (size_t b = first; b < first + kFlankBeams; ++b)
      if (!wall[b]) return false;
    return true;
  };
  const auto deep = [&](const LineFit& line, size_t b) {
    const double crossing = rangeToLine(line, direction[b]);
    return crossing > 0.0 && (!has[b] || range[b] > crossing + kBehindDepth);
  };
  const double range_step = std::abs(scan.angle_increment) / std::tan(min_facing);
  std::vector<int> left_indices, flanks;
  for (size_t p = kFlankBeams - 1; p + 1 < n;) {
    const size_t left = p + 1 - kFlankBeams;
    // A gap opens after p only where the next beam has no return or one well behind p's: along
    // a wall seen at least min_facing off grazing the range changes by at most r * increment
    // / tan(min_facing) from beam to beam.
    if ((has[p + 1] && range[p + 1] <= range[p] * (1.0 - range_step) + kBehindDepth) ||
        !flankOk(left)) {
      ++p;
      continue;
    }
    left_indices.clear();
    for (size_t b = left; b <= p; ++b) left_indices.push_back(static_cast<int>(b));
    const LineFit left_line = fitLine(fronts.front, left_indices);
    size_t q = p + 1;
    while (q < n && q - p <= kMaxGapBeams && deep(left_line, q) &&
           (front[p] - rangeToLine(left_line, direction[q]) * direction[q]).norm() <= kMaxGapLength)
      ++q;
    if (q - p - 1 < static_cast<size_t>(kMinGapBeams) || !flankOk(q)) {
      ++p;
      continue;
    }
    // One line through both flanks; the gap must stay deep behind it.
    flanks = left_indices;
    for (size_t b = q; b < q + kFlankBeams; ++b) flanks.push_back(static_cast<int>(b));
    const LineFit line = fitLine(fronts.front, flanks);
    bool straight = true;
    for (int b : flanks)
      straight = straight && std::abs(line.normal.dot(front[b]) - line.offset) <= kFlankTolerance;
    const double length = (front[q] - front[p]).norm();
    const Eigen::Vector2d middle = direction[(p + q) / 2];
    bool open = straight && line.offset >= kMinWallDistance && q - p <= kMaxGapBeams &&
                length >= kMinGapLength && length <= kMaxGapLength &&
                std::abs(line.normal.dot(middle)) >= std::sin(min_facing);
    for (size_t b = p + 1; b < q && open; ++b) open = deep(line, b);
    if (!open) {
      ++p;
      continue;
    }
    const PoseTransform to_fixed(scan.sensor_pose);
    const Eigen::Vector2d left_flank = to_fixed.apply(front[p]);
    const Eigen::Vector2d right_flank = to_fixed.apply(front[q]);
    for (size_t b = p + 1; b < q; ++b)
      crossings.push_back({to_fixed.apply(rangeToLine(line, direction[b]) * direction[b]),
                           silent[b] != 0, std::abs(line.normal.dot(direction[b])), left_flank,
                           right_flank});
    p = q;
  }
  return crossings;
}

}  // namespace reflection_classifier
