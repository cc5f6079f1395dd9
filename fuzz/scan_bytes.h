// The byte form of the scan-path fuzz target's input: a few MultiEchoLaserScans, each with an
// optional pose or odometry step. Every field comes straight from the bytes (floats as bit
// patterns, so NaN, inf and 1e30 all occur); make_seeds writes emulated scans in this form.
#pragma once

#include <sensor_msgs/MultiEchoLaserScan.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {
namespace fuzzing {

struct FuzzScan {
  sensor_msgs::MultiEchoLaserScan scan;
  std::optional<Pose2D> pose;      // from tf
  std::optional<Pose2D> odometry;  // motion since the previous scan
};

// Reads little pieces off a byte string; past the end everything reads as zero.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool done() const { return offset_ >= size_; }
  uint8_t byte() { return offset_ < size_ ? data_[offset_++] : 0; }
  uint16_t u16() { return static_cast<uint16_t>(byte() | byte() << 8); }
  float real() {
    uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits |= static_cast<uint32_t>(byte()) << (8 * i);
    float value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
};

inline void putReal(std::string& out, float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(bits >> (8 * i)));
}

inline void putU16(std::string& out, uint16_t value) {
  out.push_back(static_cast<char>(value & 0xff));
  out.push_back(static_cast<char>(value >> 8));
}

// Flags byte: bit 0 pose given, bit 1 odometry given, bit 2 intensities present.
inline std::vector<FuzzScan> decodeScans(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  std::vector<FuzzScan> scans;
  while (!in.done()) {
    FuzzScan s;
    const uint8_t flags = in.byte();
    s.scan.angle_min = in.real();
    s.scan.angle_max = in.real();
    s.scan.angle_increment = in.real();
    s.scan.range_min = in.real();
    s.scan.range_max = in.real();
    const Pose2D pose{in.real(), in.real(), in.real()};
    if (flags & 1) s.pose = pose;
    if (flags & 2) s.odometry = pose;
    const uint16_t beams = in.u16();
    s.scan.ranges.resize(beams);
    if (flags & 4) s.scan.intensities.resize(beams);
    for (uint16_t i = 0; i < beams && !in.done(); ++i) {
      const uint8_t echoes = in.byte() & 7;
      for (uint8_t k = 0; k < echoes; ++k) {
        s.scan.ranges[i].echoes.push_back(in.real());
        if (flags & 4) s.scan.intensities[i].echoes.push_back(in.real());
      }
    }
    scans.push_back(std::move(s));
  }
  return scans;
}

inline std::string encodeScan(const FuzzScan& s) {
  std::string out;
  const bool intensities = !s.scan.intensities.empty();
  out.push_back(static_cast<char>((s.pose ? 1 : 0) | (s.odometry ? 2 : 0) | (intensities ? 4 : 0)));
  for (float v : {s.scan.angle_min, s.scan.angle_max, s.scan.angle_increment, s.scan.range_min,
                  s.scan.range_max})
    putReal(out, v);
  const Pose2D pose = s.pose ? *s.pose : s.odometry ? *s.odometry : Pose2D();
  for (double v : {pose.x, pose.y, pose.yaw}) putReal(out, static_cast<float>(v));
  putU16(out, static_cast<uint16_t>(s.scan.ranges.size()));
  for (size_t i = 0; i < s.scan.ranges.size(); ++i) {
    const auto& echoes = s.scan.ranges[i].echoes;
    out.push_back(static_cast<char>(echoes.size()));
    for (size_t k = 0; k < echoes.size(); ++k) {
      putReal(out, echoes[k]);
      if (intensities) putReal(out, s.scan.intensities[i].echoes[k]);
    }
  }
  return out;
}

}  // namespace fuzzing
}  // namespace reflection_classifier
