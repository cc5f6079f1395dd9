// The post-filter's scan history: compact scans with their sensor pose in the fixed frame,
// bounded by keyframe thresholds, a count and a memory budget. ROS-free.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "reflection_classifier/geometry.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {

// One scan in 5 bytes per return and 1 per beam: range in mm (0 = no object, 1 = error),
// intensity saturated at 65535, the pre-filter's label and the current one.
struct StoredScan {
  int64_t stamp_ns = 0;
  Pose2D sensor_pose;  // in the fixed frame
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  std::vector<uint8_t> echoes;    // returns per beam
  std::vector<uint16_t> offsets;  // first return of each beam, beams + 1 (at most 65535 returns)
  std::vector<uint16_t> range_mm;
  std::vector<uint16_t> intensity;
  std::vector<uint8_t> prefilter_labels;
  std::vector<uint8_t> labels;  // after the last classification run

  static constexpr uint16_t kNoObject = 0;
  static constexpr uint16_t kError = 1;

  // nullptr for a scan of more than 65535 returns.
  static std::shared_ptr<StoredScan> fromScan(const EchoScan& scan,
                                              const std::vector<uint8_t>& labels,
                                              const Pose2D& pose, int64_t stamp_ns);
  size_t beams() const { return echoes.size(); }
  size_t returns() const { return range_mm.size(); }
  bool measured(size_t k) const { return range_mm[k] > kError; }
  double range(size_t k) const { return range_mm[k] * 0.001; }
  double angle(size_t beam) const {
    return angle_min + angle_increment * static_cast<double>(beam);
  }
  // Return k as a point in the fixed frame.
  Eigen::Vector2d point(size_t beam, size_t k) const;
  // The scan back in the core's form (ranges +inf / NaN for the codes).
  EchoScan toEchoScan() const;
  size_t bytes() const;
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
