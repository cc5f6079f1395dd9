// A 2D truncated signed distance grid (TSD-SLAM style): square partitions allocated when first
// touched, per cell a truncated signed distance and a weight, scans integrated along their beams,
// and ray casting of the model. Registration against the field: tsd_registration.h; occupancy
// and map files: map_files.h. ROS-free (Eigen).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {

struct TsdOptions {
  double cell_size = 0.025;  // m
  int truncation_cells = 4;  // band half width in cells
  float max_weight = 20.0f;  // running average weight cap
  double max_range = 30.0;   // m: returns beyond are not integrated
  double free_range = 10.0;  // m cleared along beams without a return
};

// Beams of one scan in its sensor frame: direction angle and range (+inf: no return). What a
// beam saw through a glass pane comes besides (empty, or one entry per beam): the range of that
// object (+inf: none) and of the pane in that beam (NaN where it gave no echo). A map holds
// those objects, but registration takes only `ranges`: a flickering pane in front of them
// moves.
struct RangeScan {
  std::vector<float> angles;
  std::vector<float> ranges;
  std::vector<float> through_glass;
  std::vector<float> pane;
};

// How far each beam of `scan` without a return (+inf) may clear free space: half a metre past
// the nearer of the nearest returns on either side of it, at most `free_range`; a beam with no
// return on either side clears `free_range`. Other beams keep their range. A beam that came
// back empty went into a mirror, a dark or grazing wall or open space; it can have crossed
// little more than its neighbours did, and clearing `free_range` through walls the grid had not
// seen yet (corners seen only at grazing incidence) drew fans of free space outside the
// building (generated scene 12: 16 % of its free cells outside the walls).
std::vector<float> noReturnReach(const RangeScan& scan, double max_range, double free_range);

struct TsdCell {
  float distance = 1.0f;  // truncated signed distance, in units of the truncation band
  float weight = 0.0f;
};

class TsdGrid {
 public:
  static constexpr int kPartitionSize = 64;  // cells per side of a partition
  // The grid covers [-kMaxExtent, kMaxExtent] m on both axes: a scan from a pose beyond (or not
  // finite) is rejected and counted, never allocated; cell indices stay far from overflow.
  static constexpr double kMaxExtent = 1e5;

  explicit TsdGrid(const TsdOptions& options = TsdOptions()) : options_(options) {}
  TsdGrid(const TsdGrid&) = delete;
  TsdGrid& operator=(const TsdGrid&) = delete;
  // Moves keep the partitions (owned by pointer) and their index.
  TsdGrid(TsdGrid&& other) noexcept
      : options_(other.options_),
        partitions_(std::move(other.partitions_)),
        index_(std::move(other.index_)) {
    other.partitions_.clear();
    other.index_ = PartitionIndex();
  }
  const TsdOptions& options() const { return options_; }

  // Which beams of a scan to integrate: a map rebuilt from many scans takes every scan's
  // returns before any beam without one, so that those stop at walls seen later on.
  enum class Beams { kAll, kReturns, kNoReturns };
  // Integrates a scan taken at `sensor_pose` (map frame): the beams with a return first, then
  // those without, which clear free space only up to the first surface the grid knows along
  // them. False, counted in rejectedScans(), for a pose whose beams could leave the extent.
  bool integrate(const RangeScan& scan, const Pose2D& sensor_pose, Beams beams = Beams::kAll);
  // Whether `p` lies inside the extent with `margin` m to spare (false for NaN and inf).
  static bool contains(const Eigen::Vector2d& p, double margin = 0.0) {
    return std::abs(p.x()) <= kMaxExtent - margin && std::abs(p.y()) <= kMaxExtent - margin;
  }
  uint64_t rejectedScans() const { return rejected_scans_; }
  // Signed distance (m) at a point, bilinear; false where any of the 4 cells is unobserved.
  bool distanceAt(const Eigen::Vector2d& p, double& distance,
                  Eigen::Vector2d* gradient = nullptr) const;
  // distanceAt() at every point, with its gradient; `valid[i]` is its result. The cells of a
  // point a few ahead are fetched while one is interpolated: a map is larger than the caches,
  // and a scan's points walk across it.
  void distancesAt(const std::vector<Eigen::Vector2d>& points, std::vector<double>& distances,
                   std::vector<Eigen::Vector2d>& gradients, std::vector<uint8_t>& valid) const;
  // Model ranges: zero crossing per beam, interpolated; +inf where none within max_range.
  RangeScan rayCast(const Pose2D& sensor_pose, const std::vector<float>& angles,
                    std::vector<Eigen::Vector2d>* normals = nullptr) const;

  const TsdCell* cell(int64_t x, int64_t y) const;
  size_t partitions() const { return partitions_.size(); }
  size_t bytes() const;
  // Observed extent in cells: [min_x, max_x) x [min_y, max_y); false when empty.
  bool bounds(int64_t& min_x, int64_t& min_y, int64_t& max_x, int64_t& max_y) const;
  void clear() {
    partitions_.clear();
    index_ = PartitionIndex();
  }
  // Exchanges the contents of two grids (used to swap a rebuilt map in).
  void swap(TsdGrid& other) {
    std::swap(options_, other.options_);
    partitions_.swap(other.partitions_);
    std::swap(index_, other.index_);
  }

  // Binary save and load of the grid itself, so that a run can be resumed.
  bool save(const std::string& path) const;
  bool load(const std::string& path, std::string& error);

 private:
  struct Partition {
    TsdCell cells[kPartitionSize * kPartitionSize];
  };
  TsdCell& touch(int64_t x, int64_t y);
  // Starts loading the cells distanceAt(p) reads.
  void prefetchCells(const Eigen::Vector2d& p) const;
  // Weighted running average with the weight cap.
  void updateCell(TsdCell& cell, float distance) const;
  static uint64_t key(int64_t px, int64_t py) {
    return (static_cast<uint64_t>(px) << 32) ^ (static_cast<uint64_t>(py) & 0xFFFFFFFFu);
  }
  // The partition (px, py) that key() made `key` of.
  static std::pair<int64_t, int64_t> partitionOfKey(uint64_t key) {
    return {static_cast<int32_t>(key >> 32), static_cast<int32_t>(key & 0xFFFFFFFFu)};
  }

  // The partitions in a table over their bounding box, so that a lookup never hashes: the
  // registration looks one up at every interpolation, and the points of a scan alternate
  // between partitions (behind a one-partition cache the hash lookups were a sixth of the
  // mapper's profile on the real recording). A box of more than kMaxIndexed partitions (scans
  // kilometres apart) is not tabled; lookups then hash.
  struct PartitionIndex {
    int64_t px0 = 0, py0 = 0, columns = 0, rows = 0;
    std::vector<Partition*> table;
    bool hashed = false;
  };
  static constexpr int64_t kMaxIndexed = int64_t{1} << 20;

  Partition* find(int64_t px, int64_t py) const {
    if (index_.hashed) return findHashed(px, py);
    const uint64_t column = static_cast<uint64_t>(px - index_.px0);
    const uint64_t row = static_cast<uint64_t>(py - index_.py0);
    return column < static_cast<uint64_t>(index_.columns) &&
                   row < static_cast<uint64_t>(index_.rows)
               ? index_.table[row * index_.columns + column]
               : nullptr;
  }
  Partition* findHashed(int64_t px, int64_t py) const;
  // The table after a partition was added at (px, py); rebuilt, with room to grow, when that
  // lies outside its box.
  void indexPartition(int64_t px, int64_t py, Partition* partition);
  void rebuildIndex(int64_t margin);

  TsdOptions options_;
  uint64_t rejected_scans_ = 0;
  std::unordered_map<uint64_t, std::unique_ptr<Partition>> partitions_;
  PartitionIndex index_;
};

}  // namespace reflection_classifier
