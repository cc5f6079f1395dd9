#include "reflection_classifier/history.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {

std::string StoredScan::unstorable(const EchoScan& scan, const std::vector<uint8_t>& labels) {
  if (scan.returns() > 65535)
    return std::to_string(scan.returns()) + " returns (at most 65535 can be stored)";
  if (scan.beams() > 65535)
    return std::to_string(scan.beams()) + " beams (at most 65535 can be stored)";
  if (labels.size() != scan.returns())
    return std::to_string(labels.size()) + " labels for " + std::to_string(scan.returns()) +
           " returns";
  for (size_t i = 0; i < scan.beams(); ++i)
    if (scan.offsets[i + 1] - scan.offsets[i] > kMaxEchoes)
      return "beam " + std::to_string(i) + " has " +
             std::to_string(scan.offsets[i + 1] - scan.offsets[i]) + " returns (at most " +
             std::to_string(kMaxEchoes) + ")";
  for (uint8_t label : labels)
    if (label >= kLabelCount) return "label " + std::to_string(label) + " is no label";
  return "";
}

std::shared_ptr<StoredScan> StoredScan::fromScan(const EchoScan& scan,
                                                 const std::vector<uint8_t>& labels,
                                                 const Pose2D& pose, int64_t stamp_ns) {
  if (!unstorable(scan, labels).empty()) return nullptr;
  auto stored = std::make_shared<StoredScan>();
  stored->stamp_ns = stamp_ns;
  stored->sensor_pose = pose;
  stored->angle_min = static_cast<float>(scan.angle_min);
  stored->angle_increment = static_cast<float>(scan.angle_increment);
  stored->beam_count = static_cast<uint32_t>(scan.beams());
  stored->echo_nibbles.assign((scan.beams() + 1) / 2, 0);
  stored->block_first.resize((scan.beams() + kBlock - 1) / kBlock);
  for (size_t i = 0; i < scan.beams(); ++i) {
    stored->echo_nibbles[i / 2] |=
        static_cast<uint8_t>((scan.offsets[i + 1] - scan.offsets[i]) << (i % 2 * 4));
    if (i % kBlock == 0) stored->block_first[i / kBlock] = static_cast<uint16_t>(scan.offsets[i]);
  }
  stored->range_mm.resize(scan.returns());
  stored->intensity.resize(scan.returns());
  stored->label_pair.resize(scan.returns());
  for (size_t k = 0; k < scan.returns(); ++k) {
    const float r = scan.ranges[k];
    if (scan.measured(k) && r < 65.0f) {
      stored->range_mm[k] = static_cast<uint16_t>(std::max(2.0f, std::round(r * 1000.0f)));
    } else {
      stored->range_mm[k] = std::isnan(r) ? kError : kNoObject;
    }
    // NaN intensities (no reading) are stored as 0: a cast of NaN is undefined.
    const float intensity = scan.hasIntensities() ? scan.intensities[k] : 0.0f;
    stored->intensity[k] = std::isnan(intensity)
                               ? uint16_t{0}
                               : static_cast<uint16_t>(std::clamp(intensity, 0.0f, 65535.0f));
    stored->label_pair[k] = static_cast<uint8_t>(labels[k] | labels[k] << 4);
  }
  return stored;
}

std::vector<uint8_t> StoredScan::prefilterLabels() const {
  std::vector<uint8_t> out(returns());
  for (size_t k = 0; k < out.size(); ++k) out[k] = prefilterLabel(k);
  return out;
}

std::vector<uint8_t> StoredScan::labels() const {
  std::vector<uint8_t> out(returns());
  for (size_t k = 0; k < out.size(); ++k) out[k] = label(k);
  return out;
}

void StoredScan::setLabels(const std::vector<uint8_t>& labels) {
  for (size_t k = 0; k < returns() && k < labels.size(); ++k)
    if (labels[k] < kLabelCount)
      label_pair[k] = static_cast<uint8_t>((label_pair[k] & 0x0F) | labels[k] << 4);
}

Eigen::Vector2d StoredScan::point(size_t beam, size_t k) const {
  return ScanPoints(*this)(beam, k);
}

EchoScan StoredScan::toEchoScan() const {
  EchoScan scan;
  scan.angle_min = angle_min;
  scan.angle_increment = angle_increment;
  scan.range_min = 0.002;
  scan.offsets.resize(beams() + 1);
  for (size_t b = 0; b < beams(); ++b) scan.offsets[b + 1] = scan.offsets[b] + echoes(b);
  scan.ranges.resize(returns());
  scan.intensities.assign(intensity.begin(), intensity.end());
  for (size_t k = 0; k < returns(); ++k) scan.ranges[k] = rangeOrCode(k);
  return scan;
}

size_t StoredScan::bytes() const {
  return sizeof(StoredScan) + echo_nibbles.capacity() + block_first.capacity() * sizeof(uint16_t) +
         range_mm.capacity() * sizeof(uint16_t) + intensity.capacity() * sizeof(uint16_t) +
         label_pair.capacity();
}

void ScanHistory::setOptions(const HistoryOptions& options) {
  options_ = options;
  enforceBounds();
}

bool ScanHistory::add(std::shared_ptr<StoredScan> scan) {
  if (!scans_.empty()) {
    const Pose2D& last = scans_.back()->sensor_pose;
    const Pose2D& now = scan->sensor_pose;
    const bool moved = std::hypot(now.x - last.x, now.y - last.y) >= options_.keyframe_distance;
    const bool turned = std::abs(normalizeAngle(now.yaw - last.yaw)) >= options_.keyframe_angle;
    if (!moved && !turned) return false;
  }
  bytes_ += scan->bytes();
  scans_.push_back(std::move(scan));
  enforceBounds();
  return true;
}

void ScanHistory::enforceBounds() {
  while (!scans_.empty() && (scans_.size() > static_cast<size_t>(options_.max_scans) ||
                             static_cast<double>(bytes_) > options_.memory_budget_mb * (1 << 20))) {
    bytes_ -= scans_.front()->bytes();
    scans_.pop_front();
    ++evicted_;
  }
}

void ScanHistory::clear() {
  scans_.clear();
  bytes_ = 0;
}

}  // namespace reflection_classifier
