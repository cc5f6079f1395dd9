#include "reflection_classifier/tsd_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace reflection_classifier {

namespace {

// Partition and in-partition coordinates of a cell: the partition size is a power of two, so an
// arithmetic shift is the floor division, also for negative cells.
constexpr int kPartitionShift = 6;
static_assert(TsdGrid::kPartitionSize == 1 << kPartitionShift, "partition size is 2^shift");
constexpr int64_t kLocalMask = TsdGrid::kPartitionSize - 1;
inline int64_t partitionOf(int64_t cell) { return cell >> kPartitionShift; }
inline int64_t localIndex(int64_t x, int64_t y) {
  return ((y & kLocalMask) << kPartitionShift) | (x & kLocalMask);
}
// floor(f) for a finite f well inside int64_t, without the libm call std::floor is without
// SSE 4.1 (the baseline x86-64 build): registration interpolates the field thousands of times a
// scan.
inline int64_t floorIndex(double f) {
  const int64_t i = static_cast<int64_t>(f);
  return i - (f < static_cast<double>(i));
}

constexpr char kMagic[4] = {'T', 'S', 'D', '1'};

// A return the grid integrates, and a beam that went out and met nothing (+inf); NaN and the
// other error codes carry no information.
inline bool isHit(float r, double max_range) {
  return std::isfinite(r) && r > 0.0f && r <= max_range;
}
inline bool isNoReturn(float r) { return std::isinf(r) && r > 0.0f; }

// Cosine between beam i and the surface it hit, from the line through its neighbours' returns;
// 1 where a neighbour is missing or on another surface (a jump), at least 0.3 so that grazing
// views keep a band of at most 3.3 times the truncation along the beam.
double incidenceCosine(const RangeScan& scan, size_t i) {
  constexpr float kMaxJump = 0.2f;  // m between neighbouring returns on one surface
  constexpr double kMinCosine = 0.3;
  if (i == 0 || i + 1 >= scan.ranges.size()) return 1.0;
  const float r = scan.ranges[i], r0 = scan.ranges[i - 1], r1 = scan.ranges[i + 1];
  if (!std::isfinite(r0) || !std::isfinite(r1) || std::abs(r0 - r) > kMaxJump ||
      std::abs(r1 - r) > kMaxJump)
    return 1.0;
  const Eigen::Vector2d p0(r0 * std::cos(scan.angles[i - 1]), r0 * std::sin(scan.angles[i - 1]));
  const Eigen::Vector2d p1(r1 * std::cos(scan.angles[i + 1]), r1 * std::sin(scan.angles[i + 1]));
  const Eigen::Vector2d tangent = (p1 - p0).normalized();
  const Eigen::Vector2d beam(std::cos(scan.angles[i]), std::sin(scan.angles[i]));
  return std::max(kMinCosine, std::abs(beam.x() * tangent.y() - beam.y() * tangent.x()));
}

}  // namespace

std::vector<float> noReturnReach(const RangeScan& scan, double max_range, double free_range) {
  const size_t beams = std::min(scan.angles.size(), scan.ranges.size());
  // Half a metre past the nearer neighbour: a mirror or a dark pane in a wall lies about where
  // the wall does, and the beam meets it there. Stopping at the neighbour's range itself left
  // the museum's mirror wall without free cells in front of it (4.1 instead of 0.8 cm RMS).
  constexpr float kPastNeighbours = 0.5f;
  const float unlimited = static_cast<float>(free_range);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> reach(scan.ranges.begin(), scan.ranges.begin() + beams);
  // A beam without a return holds the nearest return on its left after the first pass, and
  // the nearer of both sides after the second.
  float last = inf;
  for (size_t i = 0; i < beams; ++i) {
    if (isNoReturn(scan.ranges[i])) reach[i] = last;
    if (isHit(scan.ranges[i], max_range)) last = scan.ranges[i];
  }
  last = inf;
  for (size_t i = beams; i-- > 0;) {
    if (isNoReturn(scan.ranges[i]))
      reach[i] = std::min(std::min(reach[i], last) + kPastNeighbours, unlimited);
    if (isHit(scan.ranges[i], max_range)) last = scan.ranges[i];
  }
  return reach;
}

TsdGrid::Partition* TsdGrid::findHashed(int64_t px, int64_t py) const {
  const auto it = partitions_.find(key(px, py));
  return it == partitions_.end() ? nullptr : it->second.get();
}

void TsdGrid::indexPartition(int64_t px, int64_t py, Partition* partition) {
  if (index_.hashed) return;
  const uint64_t column = static_cast<uint64_t>(px - index_.px0);
  const uint64_t row = static_cast<uint64_t>(py - index_.py0);
  if (column < static_cast<uint64_t>(index_.columns) && row < static_cast<uint64_t>(index_.rows)) {
    index_.table[row * index_.columns + column] = partition;
    return;
  }
  // Room for 16 more partitions (25 m at 2.5 cm cells) on every side: a drive grows the box
  // a few times, not at every new partition.
  constexpr int64_t kGrowth = 16;
  rebuildIndex(kGrowth);
}

void TsdGrid::rebuildIndex(int64_t margin) {
  index_ = PartitionIndex();
  if (partitions_.empty()) return;
  int64_t min_x = std::numeric_limits<int64_t>::max(), min_y = min_x;
  int64_t max_x = std::numeric_limits<int64_t>::min(), max_y = max_x;
  for (const auto& entry : partitions_) {
    const auto [px, py] = partitionOfKey(entry.first);
    min_x = std::min(min_x, px);
    min_y = std::min(min_y, py);
    max_x = std::max(max_x, px);
    max_y = std::max(max_y, py);
  }
  const int64_t columns = max_x - min_x + 1 + 2 * margin, rows = max_y - min_y + 1 + 2 * margin;
  if (columns > kMaxIndexed / rows) {
    index_.hashed = true;
    return;
  }
  index_.px0 = min_x - margin;
  index_.py0 = min_y - margin;
  index_.columns = columns;
  index_.rows = rows;
  index_.table.assign(static_cast<size_t>(columns * rows), nullptr);
  for (const auto& entry : partitions_) {
    const auto [px, py] = partitionOfKey(entry.first);
    index_.table[(py - index_.py0) * columns + (px - index_.px0)] = entry.second.get();
  }
}

TsdCell& TsdGrid::touch(int64_t x, int64_t y) {
  const int64_t px = partitionOf(x), py = partitionOf(y);
  Partition* partition = find(px, py);
  if (!partition) {
    std::unique_ptr<Partition>& slot = partitions_[key(px, py)];
    slot = std::make_unique<Partition>();
    partition = slot.get();
    indexPartition(px, py, partition);
  }
  return partition->cells[localIndex(x, y)];
}

const TsdCell* TsdGrid::cell(int64_t x, int64_t y) const {
  const Partition* partition = find(partitionOf(x), partitionOf(y));
  return partition ? &partition->cells[localIndex(x, y)] : nullptr;
}

void TsdGrid::updateCell(TsdCell& c, float distance) const {
  c.distance = (c.distance * c.weight + distance) / (c.weight + 1.0f);
  c.weight = std::min(c.weight + 1.0f, options_.max_weight);
}

bool TsdGrid::integrate(const RangeScan& scan, const Pose2D& sensor_pose, Beams which) {
  constexpr double kNearFreeSpace = 1.0;   // m before a return updated on every integration
  constexpr float kNoReturnWeight = 1.0f;  // weight of the free space beams without return claim
  const double cell = options_.cell_size;
  const double band = options_.truncation_cells * cell;
  const Eigen::Vector2d origin = sensor_pose.translation();
  // No beam may reach beyond the extent: the longest one ends a band behind max_range.
  const double longest = std::max(options_.max_range, options_.free_range) + 2.0 * band + cell;
  if (!contains(origin, longest) || !std::isfinite(sensor_pose.yaw)) {
    ++rejected_scans_;
    return false;
  }
  const size_t beams = std::min(scan.angles.size(), scan.ranges.size());
  const double spacing =
      beams > 1 ? std::abs(scan.angles.back() - scan.angles.front()) / (beams - 1) : 0.0;
  const std::vector<float> clear_to =
      which == Beams::kReturns ? std::vector<float>()
                               : noReturnReach(scan, options_.max_range, options_.free_range);
  const bool has_through_glass = scan.through_glass.size() >= beams && scan.pane.size() >= beams;
  for (size_t pass = 0; pass < 3 * beams; ++pass) {
    // Returns in the first pass, what was seen through glass in the second, beams without a
    // return in the third.
    const bool returns_pass = pass < 2 * beams;
    const bool through = pass >= beams && returns_pass;
    if ((returns_pass && which == Beams::kNoReturns) || (!returns_pass && which == Beams::kReturns))
      continue;
    if (through && !has_through_glass) continue;
    const size_t i = pass % beams;
    const float r = through ? scan.through_glass[i] : scan.ranges[i];
    const bool hit = isHit(r, options_.max_range);
    if (hit != returns_pass || (!hit && !isNoReturn(r))) continue;
    const double a = sensor_pose.yaw + scan.angles[i];
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    // The field stores the distance to the surface, not along the beam: the beam's distance
    // times the cosine of its incidence. Along-beam distances of oblique views stretch the
    // field differently on each side of a surface and from each viewpoint, which shifted the
    // zero crossings and made the museum trajectory drift twice as much (6.6 vs 3.1 cm RMS).
    // The neighbours of a return seen through glass are the pane's: along the beam for those.
    const double incidence = hit && !through ? incidenceCosine(scan, i) : 1.0;
    const double end = hit ? r + band / incidence : clear_to[i];
    // Near the sensor the beams are denser than the cells: beam i (i = 2^k * odd) clears free
    // space only from where beams 2^k apart are one cell apart, so each cell is crossed about
    // once per scan. The last metre before a return is cleared by every beam.
    const int level = i == 0 ? 62 : __builtin_ctzll(i);
    const double sparse_begin =
        level >= 62 || spacing <= 0 ? 0.0 : cell / (spacing * std::ldexp(1.0, level));
    // A beam without a return walks from the sensor, so that it meets every surface it would
    // have to cross, but claims cells only from where it is sparse.
    double begin = hit ? std::min(sparse_begin, std::max(0.0, r - kNearFreeSpace)) : 0.0;
    // Seen through glass a beam marks the object with a band of free space before it and
    // clears nothing else: never the pane's cells, so the pane stays an obstacle, nor the room
    // behind it. Free space cleared from the pane onward meets the pane's own band behind it,
    // seen from other poses at other angles, and draws a second surface 15 to 30 cm behind
    // every pane.
    if (through) {
      const float pane = scan.pane[i];
      begin = std::max(
          begin,
          std::min<double>(r, std::max<double>(r - band, std::isfinite(pane) ? pane + band : 0.0)));
    }
    const double claim_from = hit ? 0.0 : std::min(sparse_begin, options_.free_range);
    // Every cell the beam passes, once, in order (Amanatides and Woo's traversal).
    const Eigen::Vector2d start = origin + begin * d;
    int64_t x = static_cast<int64_t>(std::floor(start.x() / cell));
    int64_t y = static_cast<int64_t>(std::floor(start.y() / cell));
    const int step_x = d.x() >= 0 ? 1 : -1, step_y = d.y() >= 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double delta_x = d.x() != 0 ? cell / std::abs(d.x()) : inf;
    const double delta_y = d.y() != 0 ? cell / std::abs(d.y()) : inf;
    double next_x = d.x() != 0 ? begin + ((x + (step_x > 0)) * cell - start.x()) / d.x() : inf;
    double next_y = d.y() != 0 ? begin + ((y + (step_y > 0)) * cell - start.y()) / d.y() : inf;
    // The beam stays in one partition for up to 64 cells: look it up only when it leaves.
    int64_t px = partitionOf(x) + 1, py = partitionOf(y);
    TsdCell* cells = nullptr;
    for (double t = begin; t <= end;) {
      // The signed distance of the cell centre along the beam.
      const double sdf = hit ? r - (d.x() * ((x + 0.5) * cell - origin.x()) +
                                    d.y() * ((y + 0.5) * cell - origin.y()))
                             : options_.free_range;
      if (sdf < -band / incidence) break;
      if (partitionOf(x) != px || partitionOf(y) != py) {
        px = partitionOf(x);
        py = partitionOf(y);
        cells = &touch(x, y) - localIndex(x, y);
      }
      TsdCell& c = cells[localIndex(x, y)];
      if (hit) {
        updateCell(c, static_cast<float>(std::min(sdf * incidence, band) / band));
      } else if (c.weight < kNoReturnWeight) {
        // A beam without a return may have died on a dark or grazing wall it crossed: it
        // claims unobserved cells as free, with the weight of one look, and never outvotes a
        // return. Otherwise the space behind a far wall, cleared before the wall was seen,
        // met the wall's band and drew a second wall behind it.
        if (t >= claim_from) {
          c.distance = 1.0f;
          c.weight = kNoReturnWeight;
        }
      } else if (c.distance < 1.0f) {
        // A surface the grid knows: the beam cannot have crossed it. Going on cleared fans of
        // free space behind walls seen at grazing incidence and behind mirrors.
        break;
      }
      if (next_x < next_y) {
        t = next_x;
        next_x += delta_x;
        x += step_x;
      } else {
        t = next_y;
        next_y += delta_y;
        y += step_y;
      }
    }
  }
  return true;
}

bool TsdGrid::distanceAt(const Eigen::Vector2d& p, double& distance,
                         Eigen::Vector2d* gradient) const {
  if (!contains(p)) return false;
  const double size = options_.cell_size;
  const double fx = p.x() / size - 0.5, fy = p.y() / size - 0.5;
  const int64_t x0 = floorIndex(fx), y0 = floorIndex(fy);
  const double a = fx - x0, b = fy - y0;
  const TsdCell *c00, *c10, *c01, *c11;
  if ((x0 & kLocalMask) != kLocalMask && (y0 & kLocalMask) != kLocalMask) {
    // All four cells in one partition: one lookup.
    const Partition* partition = find(partitionOf(x0), partitionOf(y0));
    if (!partition) return false;
    c00 = &partition->cells[localIndex(x0, y0)];
    c10 = c00 + 1;
    c01 = c00 + kPartitionSize;
    c11 = c01 + 1;
  } else {
    c00 = cell(x0, y0);
    c10 = cell(x0 + 1, y0);
    c01 = cell(x0, y0 + 1);
    c11 = cell(x0 + 1, y0 + 1);
  }
  if (!c00 || !c10 || !c01 || !c11 || c00->weight <= 0 || c10->weight <= 0 || c01->weight <= 0 ||
      c11->weight <= 0)
    return false;
  const double band = options_.truncation_cells * size;
  const double d00 = c00->distance, d10 = c10->distance, d01 = c01->distance, d11 = c11->distance;
  distance = band * ((1 - a) * (1 - b) * d00 + a * (1 - b) * d10 + (1 - a) * b * d01 + a * b * d11);
  if (gradient) {
    gradient->x() = band * ((d10 - d00) * (1 - b) + (d11 - d01) * b) / size;
    gradient->y() = band * ((d01 - d00) * (1 - a) + (d11 - d10) * a) / size;
  }
  return true;
}

void TsdGrid::prefetchCells(const Eigen::Vector2d& p) const {
  if (!contains(p)) return;
  const double size = options_.cell_size;
  const int64_t x0 = floorIndex(p.x() / size - 0.5), y0 = floorIndex(p.y() / size - 0.5);
  const Partition* partition = find(partitionOf(x0), partitionOf(y0));
  if (!partition) return;
  // Both rows of the four cells; the second, in the next partition, is left to the lookup.
  __builtin_prefetch(&partition->cells[localIndex(x0, y0)]);
  if ((y0 & kLocalMask) != kLocalMask)
    __builtin_prefetch(&partition->cells[localIndex(x0, y0 + 1)]);
}

void TsdGrid::distancesAt(const std::vector<Eigen::Vector2d>& points,
                          std::vector<double>& distances, std::vector<Eigen::Vector2d>& gradients,
                          std::vector<uint8_t>& valid) const {
  // Points ahead whose cells are on their way.
  constexpr size_t kAhead = 8;
  const size_t n = points.size();
  distances.resize(n);
  gradients.resize(n);
  valid.resize(n);
  for (size_t i = 0; i < std::min(n, kAhead); ++i) prefetchCells(points[i]);
  for (size_t i = 0; i < n; ++i) {
    if (i + kAhead < n) prefetchCells(points[i + kAhead]);
    valid[i] = distanceAt(points[i], distances[i], &gradients[i]);
  }
}

RangeScan TsdGrid::rayCast(const Pose2D& sensor_pose, const std::vector<float>& angles,
                           std::vector<Eigen::Vector2d>* normals) const {
  RangeScan out;
  out.angles = angles;
  out.ranges.assign(angles.size(), std::numeric_limits<float>::infinity());
  if (normals) normals->assign(angles.size(), Eigen::Vector2d::Zero());
  const double step = 0.5 * options_.cell_size;
  const Eigen::Vector2d origin = sensor_pose.translation();
  for (size_t i = 0; i < angles.size(); ++i) {
    const double a = sensor_pose.yaw + angles[i];
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (double t = 0.0; t <= options_.max_range; t += step) {
      double value;
      if (!distanceAt(origin + t * d, value)) {
        previous = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (previous > 0.0 && value <= 0.0) {
        const double crossing = t - step + step * previous / (previous - value);
        out.ranges[i] = static_cast<float>(crossing);
        if (normals) {
          double ignored;
          Eigen::Vector2d g;
          if (distanceAt(origin + crossing * d, ignored, &g) && g.norm() > 1e-9)
            (*normals)[i] = -g.normalized();
        }
        break;
      }
      previous = value;
    }
  }
  return out;
}

size_t TsdGrid::bytes() const { return partitions_.size() * (sizeof(Partition) + 32); }

bool TsdGrid::bounds(int64_t& min_x, int64_t& min_y, int64_t& max_x, int64_t& max_y) const {
  if (partitions_.empty()) return false;
  min_x = min_y = std::numeric_limits<int64_t>::max();
  max_x = max_y = std::numeric_limits<int64_t>::min();
  for (const auto& entry : partitions_) {
    const auto [px, py] = partitionOfKey(entry.first);
    min_x = std::min(min_x, px * kPartitionSize);
    min_y = std::min(min_y, py * kPartitionSize);
    max_x = std::max(max_x, (px + 1) * kPartitionSize);
    max_y = std::max(max_y, (py + 1) * kPartitionSize);
  }
  return true;
}

bool TsdGrid::save(const std::string& path) const {
  std::ofstream file(path, std::ios::binary);
  file.write(kMagic, 4);
  const double cell = options_.cell_size;
  const int32_t truncation = options_.truncation_cells;
  const uint64_t count = partitions_.size();
  file.write(reinterpret_cast<const char*>(&cell), sizeof(cell));
  file.write(reinterpret_cast<const char*>(&truncation), sizeof(truncation));
  file.write(reinterpret_cast<const char*>(&count), sizeof(count));
  for (const auto& entry : partitions_) {
    file.write(reinterpret_cast<const char*>(&entry.first), sizeof(entry.first));
    file.write(reinterpret_cast<const char*>(entry.second->cells), sizeof(Partition::cells));
  }
  return static_cast<bool>(file);
}

bool TsdGrid::load(const std::string& path, std::string& error) {
  std::ifstream file(path, std::ios::binary);
  char magic[4];
  double cell = 0;
  int32_t truncation = 0;
  uint64_t count = 0;
  if (!file.read(magic, 4) || std::memcmp(magic, kMagic, 4) != 0) {
    error = path + ": not a TSD grid file";
    return false;
  }
  file.read(reinterpret_cast<char*>(&cell), sizeof(cell));
  file.read(reinterpret_cast<char*>(&truncation), sizeof(truncation));
  file.read(reinterpret_cast<char*>(&count), sizeof(count));
  if (!file || std::abs(cell - options_.cell_size) > 1e-9 ||
      truncation != options_.truncation_cells) {
    error = path + ": cell size or truncation differ from this grid's";
    return false;
  }
  std::unordered_map<uint64_t, std::unique_ptr<Partition>> loaded;
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t k;
    auto partition = std::make_unique<Partition>();
    if (!file.read(reinterpret_cast<char*>(&k), sizeof(k)) ||
        !file.read(reinterpret_cast<char*>(partition->cells), sizeof(Partition::cells))) {
      error = path + ": truncated";
      return false;
    }
    loaded[k] = std::move(partition);
  }
  partitions_ = std::move(loaded);
  rebuildIndex(0);
  return true;
}

}  // namespace reflection_classifier
