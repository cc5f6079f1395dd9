// The post-filter's scan history: compact scans with their sensor pose in the fixed frame,
// bounded by keyframe thresholds, a count and a memory budget. ROS-free.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "reflection_classifier/beam_directions.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {

// One scan in 5 bytes per return and about half a byte per beam: range in mm (0 = no object,
// 1 = error), intensity saturated at 65535, and the pre-filter's label and the current one in
// one byte; each beam's return count in 4 bits. A history holds up to 10 000 of these, so every
// byte a return costs is 10 MB at the cap.
struct StoredScan {
  int64_t stamp_ns = 0;
  Pose2D sensor_pose;  // in the fixed frame
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  // Returns per beam, two beams a byte (the even beam in the low nibble): a UTM-30LX-EW gives at
  // most 3, and a whole byte a beam would be 8 % of a stored scan.
  std::vector<uint8_t> echo_nibbles;
  uint32_t beam_count = 0;
  // First return of every kBlock-th beam: the start of any beam is a few additions away, where
  // a full offset table would cost 2 bytes a beam.
  std::vector<uint16_t> block_first;
  std::vector<uint16_t> range_mm;
  std::vector<uint16_t> intensity;
  std::vector<uint8_t> label_pair;  // low nibble: the pre-filter's label; high: the current one

  static constexpr uint16_t kNoObject = 0;
  static constexpr uint16_t kError = 1;
  static constexpr size_t kBlock = 16;
  static constexpr size_t kMaxEchoes = 15;  // returns on one beam

  // Why the scan cannot be stored ("" when it can): more than 65535 returns or beams (a run
  // keeps returns as 16-bit beam and return numbers), more than kMaxEchoes on one beam, a label
  // count that is not the return count, or a label that is no Label.
  static std::string unstorable(const EchoScan& scan, const std::vector<uint8_t>& labels);
  // nullptr for an unstorable scan.
  static std::shared_ptr<StoredScan> fromScan(const EchoScan& scan,
                                              const std::vector<uint8_t>& labels,
                                              const Pose2D& pose, int64_t stamp_ns);
  size_t beams() const { return beam_count; }
  size_t returns() const { return range_mm.size(); }
  // The number of returns of `beam`.
  uint8_t echoes(size_t beam) const { return (echo_nibbles[beam / 2] >> (beam % 2 * 4)) & 0x0F; }
  // Returns of beam b are [firstReturn(b), firstReturn(b) + echoes(b)).
  uint32_t firstReturn(size_t beam) const {
    uint32_t k = block_first[beam / kBlock];
    for (size_t b = beam - beam % kBlock; b < beam; ++b) k += echoes(b);
    return k;
  }
  bool measured(size_t k) const { return range_mm[k] > kError; }
  double range(size_t k) const { return range_mm[k] * 0.001; }
  // Range k in m as the core's scans carry it: +inf for "no object", NaN for an error code.
  float rangeOrCode(size_t k) const { return rangeOfCode(range_mm[k]); }
  // A stored range (mm or a code) as the core's scans carry it.
  static float rangeOfCode(uint16_t mm) {
    return mm == kNoObject ? std::numeric_limits<float>::infinity()
           : mm == kError  ? std::numeric_limits<float>::quiet_NaN()
                           : static_cast<float>(mm * 0.001);
  }
  double angle(size_t beam) const {
    return angle_min + angle_increment * static_cast<double>(beam);
  }
  uint8_t prefilterLabel(size_t k) const { return label_pair[k] & 0x0F; }
  uint8_t label(size_t k) const { return label_pair[k] >> 4; }
  std::vector<uint8_t> prefilterLabels() const;
  std::vector<uint8_t> labels() const;
  // The current labels (one per return, each a Label; others are ignored).
  void setLabels(const std::vector<uint8_t>& labels);
  // The beams' directions in the sensor frame, shared by the scans of one geometry (see
  // sharedDirections: valid until this thread asks for another geometry).
  const BeamDirections& directions() const {
    return sharedDirections(angle_min, angle_increment, beams());
  }
  // Return k of `beam` as a point in the fixed frame (for many, see ScanPoints).
  Eigen::Vector2d point(size_t beam, size_t k) const;
  // The scan back in the core's form (ranges +inf / NaN for the codes).
  EchoScan toEchoScan() const;
  size_t bytes() const;
};

// The returns of one stored scan as points in the fixed frame, with the pose's cosine and sine and
// the beams' directions taken once for the scan, not per point. Valid while `scan` lives and its
// thread asks for no other scan geometry (see sharedDirections).
class ScanPoints {
 public:
  explicit ScanPoints(const StoredScan& scan)
      : scan_(scan), to_fixed_(scan.sensor_pose), directions_(scan.directions()) {}
  explicit ScanPoints(const StoredScan&&) = delete;  // it would dangle
  Eigen::Vector2d operator()(size_t beam, size_t k) const {
    return to_fixed_.apply(scan_.range(k) * directions_[beam]);
  }

 private:
  const StoredScan& scan_;
  PoseTransform to_fixed_;
  const BeamDirections& directions_;
};

struct HistoryOptions {
  double keyframe_distance = 0.05;  // m the sensor moves before the next scan is kept
  double keyframe_angle = 0.05;     // rad it turns before the next scan is kept
  int max_scans = 10000;
  double memory_budget_mb = 256.0;  // MiB
};

class ScanHistory {
 public:
  explicit ScanHistory(const HistoryOptions& options = HistoryOptions()) : options_(options) {}
  void setOptions(const HistoryOptions& options);

  // Keeps the scan when it is a keyframe; drops the oldest scans past count or budget.
  bool add(std::shared_ptr<StoredScan> scan);
  const std::deque<std::shared_ptr<StoredScan>>& scans() const { return scans_; }
  size_t size() const { return scans_.size(); }
  size_t bytes() const { return bytes_; }
  uint64_t evicted() const { return evicted_; }
  void clear();

 private:
  void enforceBounds();

  HistoryOptions options_;
  std::deque<std::shared_ptr<StoredScan>> scans_;
  size_t bytes_ = 0;
  uint64_t evicted_ = 0;
};

}  // namespace reflection_classifier
