#include "reflection_classifier/mirror_backs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "reflection_classifier/labels.h"
#include "reflection_classifier/scan_blocks.h"
#include "reflection_classifier/surface_geometry.h"
#include "reflection_classifier/surface_labelling.h"

namespace reflection_classifier {

namespace {

constexpr double kCell = 0.05;
constexpr int kBlock = 8;  // cells per side of the blocks a beam crosses in one step
// Solid: this many returns within the 3 x 3 cells around (as in the ReflectionTest's density).
constexpr int kSolidReturns = 10;
// A grid of more cells than this (a history spread over more than 150 m x 150 m) is not searched.
constexpr size_t kMaxCells = size_t{3000} * 3000;
// Where the beam starts to count, and how far behind a crossed wall its return must lie: clear
// of range noise and of pose errors, while the room in a mirror lies metres behind it.
constexpr double kNearSkip = 0.3;
constexpr double kBehindDepth = 0.3;
// Crossed within 45 degrees of its normal, a wall's 3 x 3 cells span at most 0.21 m of the beam;
// a beam that stays within solid cells longer runs alongside a wall.
constexpr double kMaxCrossingDepth = 0.3;
constexpr double kEndMargin = 0.1;
// solidFromOneSide: beams from either side, and the share that must pass or stop.
constexpr int kMinOpenBeams = 500;
constexpr int kMinSolidBeams = 200;
constexpr double kOneSidedShare = 0.9;

// Cells where returns were seen again and again, over the bounding box of the returns.
class SolidCells {
 public:
  // Points that are not finite are left out; so is the whole grid when it would exceed
  // kMaxCells (the extent is checked in floating point, before any cell index exists).
  explicit SolidCells(const std::vector<Eigen::Vector2d>& points) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const Eigen::Vector2d& p : points) {
      if (!p.allFinite()) continue;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (!(lo.x() <= hi.x())) return;  // no finite point
    origin_ = lo - Eigen::Vector2d::Constant(kCell);
    const Eigen::Vector2d cells = (hi - origin_) / kCell + Eigen::Vector2d::Constant(2.0);
    if (!(cells.x() * cells.y() <= static_cast<double>(kMaxCells))) return;
    width_ = static_cast<int>(cells.x());
    height_ = static_cast<int>(cells.y());
    std::vector<uint16_t> counts(static_cast<size_t>(width_) * height_, 0);
    for (const Eigen::Vector2d& p : points) {
      if (!p.allFinite()) continue;
      uint16_t& c = counts[index(cellOf(p))];
      c = static_cast<uint16_t>(std::min<int>(c + 1, UINT16_MAX));
    }
    // The 3 x 3 sums, as a row pass and a column pass.
    std::vector<int> rows(counts.size(), 0);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        for (int dx = -1; dx <= 1; ++dx)
          if (x + dx >= 0 && x + dx < width_) rows[index({x, y})] += counts[index({x + dx, y})];
    solid_.assign(counts.size(), 0);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        int sum = 0;
        for (int dy = -1; dy <= 1; ++dy)
          if (y + dy >= 0 && y + dy < height_) sum += rows[index({x, y + dy})];
        solid_[index({x, y})] = sum >= kSolidReturns;
      }
    coarse_width_ = (width_ + kBlock - 1) / kBlock;
    coarse_.assign(static_cast<size_t>(coarse_width_) * ((height_ + kBlock - 1) / kBlock), 0);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        if (solid_[index({x, y})]) coarse_[coarseIndex({x, y})] = 1;
  }

  // The distance along the ray from `origin` in direction `d` (unit) to its first solid cell in
  // [from, to), or `to` when there is none. Blocks of kBlock x kBlock cells without a solid one
  // are crossed in one step: most of a beam runs through open space.
  double firstSolid(const Eigen::Vector2d& origin, const Eigen::Vector2d& d, double from,
                    double to) const {
    constexpr double kInverseCell = 1.0 / kCell;
    const double block = kBlock * kCell;
    // Per axis: t per metre along it (0 where the beam runs parallel to it), and the block
    // edge the beam leaves by.
    constexpr double kParallel = 1e-12;
    const Eigen::Vector2d inverse(std::abs(d.x()) > kParallel ? 1.0 / d.x() : 0.0,
                                  std::abs(d.y()) > kParallel ? 1.0 / d.y() : 0.0);
    const Eigen::Vector2d far_edge((d.x() > 0.0) * block, (d.y() > 0.0) * block);
    const auto exitAlong = [&](double corner, double q, double inverse_d) {
      return inverse_d == 0.0 ? std::numeric_limits<double>::infinity() : (corner - q) * inverse_d;
    };
    for (double t = from; t < to;) {
      const Eigen::Vector2d q = (origin - origin_) + t * d;  // grid frame, >= 0 inside
      // Outside the grid (or not finite): nothing solid lies further on.
      if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < width_ * kCell && q.y() < height_ * kCell))
        return to;
      const int x = std::min(static_cast<int>(q.x() * kInverseCell), width_ - 1),
                y = std::min(static_cast<int>(q.y() * kInverseCell), height_ - 1);
      if (coarse_[coarseIndex({x, y})]) {
        if (solid_[index({x, y})]) return t;
        t += kCell;
        continue;
      }
      // On to the edge of this empty block, and a hair beyond it.
      const Eigen::Vector2d corner = block * Eigen::Vector2d(x / kBlock, y / kBlock) + far_edge;
      t += std::min(exitAlong(corner.x(), q.x(), inverse.x()),
                    exitAlong(corner.y(), q.y(), inverse.y())) +
           1e-6;
    }
    return to;
  }

  bool solid(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (p - origin_) / kCell;
    if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.x() < width_ && q.y() < height_)) return false;
    return solid_[index(cellOf(p))];
  }

 private:
  Eigen::Vector2i cellOf(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin_.x()) / kCell)),
            static_cast<int>(std::floor((p.y() - origin_.y()) / kCell))};
  }
  size_t index(const Eigen::Vector2i& c) const {
    return static_cast<size_t>(c.y()) * static_cast<size_t>(width_) + static_cast<size_t>(c.x());
  }
  size_t coarseIndex(const Eigen::Vector2i& c) const {
    return static_cast<size_t>(c.y() / kBlock) * static_cast<size_t>(coarse_width_) +
           static_cast<size_t>(c.x() / kBlock);
  }

  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0, coarse_width_ = 0;
  std::vector<uint8_t> solid_, coarse_;
};

// The range of the beam's first measured return; infinity when nothing came back, NaN when
// the beam has only errors.
double firstRange(const StoredScan& scan, size_t first, size_t echoes) {
  for (size_t k = first; k < first + echoes; ++k) {
    if (scan.measured(k)) return scan.range(k);
    if (scan.range_mm[k] == StoredScan::kNoObject) return std::numeric_limits<double>::infinity();
  }
  return echoes == 0 ? std::numeric_limits<double>::infinity()
                     : std::numeric_limits<double>::quiet_NaN();
}

bool solidLabel(uint8_t label) { return label == kValid || label == kMirror; }

}  // namespace

std::vector<std::shared_ptr<const StoredScan>> sampleScans(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, size_t max_scans) {
  std::vector<std::shared_ptr<const StoredScan>> sampled;
  if (max_scans == 0) return sampled;
  const size_t stride = std::max<size_t>(1, (scans.size() + max_scans - 1) / max_scans);
  for (size_t i = 0; i < scans.size(); i += stride) sampled.push_back(scans[i]);
  return sampled;
}

std::vector<Eigen::Vector2d> wallPassings(
    const std::vector<std::shared_ptr<const StoredScan>>& scans, int threads) {
  // Solid: the pre-filter's VALID single returns, and those it puts on a known mirror (a found
  // mirror's back is labelled on the mirror once the mirror is known). Not those on panes: a
  // pane is no wall, and every beam through it would cross one.
  const std::vector<Eigen::Vector2d> returns = gatherInBlocks<Eigen::Vector2d>(
      scans.size(), threads, [&](size_t begin, size_t end, std::vector<Eigen::Vector2d>& out) {
        for (size_t i = begin; i < end; ++i) {
          const StoredScan& scan = *scans[i];
          const ScanPoints points(scan);
          uint32_t k = 0;
          for (size_t b = 0; b < scan.beams(); k += scan.echoes(b++)) {
            if (scan.echoes(b) != 1 || !scan.measured(k) || !solidLabel(scan.prefilterLabel(k)))
              continue;
            out.push_back(points(b, k));
          }
        }
      });
  const SolidCells solid(returns);
  return gatherInBlocks<Eigen::Vector2d>(
      scans.size(), threads, [&](size_t begin, size_t end, std::vector<Eigen::Vector2d>& out) {
        for (size_t i = begin; i < end; ++i) {
          const StoredScan& scan = *scans[i];
          const BeamDirections& directions = scan.directions();
          const Eigen::Vector2d origin = scan.sensor_pose.translation();
          const PoseTransform to_fixed(scan.sensor_pose);
          uint32_t k = 0;
          for (size_t b = 0; b < scan.beams(); k += scan.echoes(b++)) {
            const double range = firstRange(scan, k, scan.echoes(b));
            // Beams that bring nothing back are the holes' (hole_crossings.h).
            if (!std::isfinite(range) || range < kNearSkip + kBehindDepth) continue;
            const Eigen::Vector2d d = to_fixed.rotate(directions[b]);
            const double t = solid.firstSolid(origin, d, kNearSkip, range - kBehindDepth);
            if (t >= range - kBehindDepth) continue;
            double end_of_wall = t;
            while (end_of_wall + kCell < range && solid.solid(origin + (end_of_wall + kCell) * d))
              end_of_wall += kCell;
            if (end_of_wall - t <= kMaxCrossingDepth && end_of_wall < range - kBehindDepth)
              out.push_back(origin + 0.5 * (t + end_of_wall) * d);
          }
        }
      });
}

SidedCrossings sidedCrossings(const GlobalSurface& line,
                              const std::vector<std::shared_ptr<const StoredScan>>& scans,
                              double band) {
  SidedCrossings crossings;
  const Eigen::Vector2d n = line.normal();
  const double length = line.length();
  for (const auto& scan : scans) {
    SegmentView view;
    if (!viewSegment(*scan, line.start, line.end, view)) continue;
    const int side = n.dot(scan->sensor_pose.translation() - line.start) > 0.0 ? 0 : 1;
    forEachCrossing(*scan, view, kNearNormalFacing,
                    [&](size_t, uint32_t first, uint32_t next, const Eigen::Vector2d&, double,
                        double crossing, double u) {
                      if (u < kEndMargin || u > length - kEndMargin) return;
                      const double range = firstRange(*scan, first, next - first);
                      if (std::isnan(range) || range < crossing - band) return;
                      if (range <= crossing + band) {
                        ++crossings.stopped[side];
                      } else if (range > crossing + kBehindDepth) {
                        ++crossings.passed[side];
                        crossings.silent[side] += std::isinf(range);
                      }
                    });
  }
  return crossings;
}

bool solidFromOneSide(const SidedCrossings& c) {
  for (int open = 0; open < 2; ++open) {
    const int solid = 1 - open;
    if (c.passed[open] < kMinOpenBeams || c.stopped[solid] < kMinSolidBeams) continue;
    if (c.passed[open] >= kOneSidedShare * (c.passed[open] + c.stopped[open]) &&
        c.stopped[solid] >= kOneSidedShare * (c.stopped[solid] + c.passed[solid]))
      return true;
  }
  return false;
}

}  // namespace reflection_classifier
