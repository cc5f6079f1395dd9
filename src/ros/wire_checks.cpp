#include "reflection_classifier/ros/wire_checks.h"

#include <cstring>

namespace reflection_classifier {
namespace {

// Reads ROS's little-endian wire format, failing on the first field the bytes cannot hold.
class WireReader {
 public:
  WireReader(const uint8_t* data, size_t size, std::string& error)
      : data_(data), size_(size), error_(error) {}

  size_t remaining() const { return size_ - offset_; }
  bool skip(size_t bytes, const char* field) {
    if (bytes > remaining()) return fail(field, "is cut short");
    offset_ += bytes;
    return true;
  }
  bool length(uint32_t& value, const char* field) {
    if (remaining() < 4) return fail(field, "is cut short");
    std::memcpy(&value, data_ + offset_, 4);  // ROS serializes little-endian, as this host
    offset_ += 4;
    return true;
  }
  // An array of `count` elements of at least `min_bytes` each must fit in what is left.
  bool array(uint32_t& count, size_t min_bytes, const char* field) {
    if (!length(count, field)) return false;
    if (static_cast<uint64_t>(count) * min_bytes > remaining())
      return fail(field, ("claims " + std::to_string(count) + " elements in " +
                          std::to_string(remaining()) + " bytes")
                             .c_str());
    return true;
  }
  bool string(const char* field) {
    uint32_t bytes = 0;
    return array(bytes, 1, field) && skip(bytes, field);
  }
  bool header() { return skip(12, "header") && string("header.frame_id"); }
  bool end(const char* message) {
    if (remaining() == 0) return true;
    return fail(message, (std::to_string(remaining()) + " bytes left over").c_str());
  }
  bool fail(const char* field, const char* what) {
    error_ = std::string(field) + " " + what;
    return false;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
  std::string& error_;
};

// ranges or intensities: LaserEcho[] of float32[] each.
bool echoArray(WireReader& in, const char* field) {
  uint32_t beams = 0;
  if (!in.array(beams, 4, field)) return false;
  if (beams > kMaxScanBeams)
    return in.fail(field, ("has " + std::to_string(beams) + " beams; no scanner sends more than " +
                           std::to_string(kMaxScanBeams))
                              .c_str());
  for (uint32_t i = 0; i < beams; ++i) {
    uint32_t echoes = 0;
    if (!in.array(echoes, 4, field)) return false;
    if (echoes > kMaxEchoesPerBeam)
      return in.fail(field,
                     ("beam " + std::to_string(i) + " has " + std::to_string(echoes) +
                      " echoes; no scanner sends more than " + std::to_string(kMaxEchoesPerBeam))
                         .c_str());
    if (!in.skip(4 * static_cast<size_t>(echoes), field)) return false;
  }
  return true;
}

}  // namespace

bool checkMultiEchoScanBytes(const uint8_t* data, size_t size, std::string& error) {
  WireReader in(data, size, error);
  return in.header() && in.skip(7 * 4, "angles and limits") && echoArray(in, "ranges") &&
         echoArray(in, "intensities") && in.end("MultiEchoLaserScan");
}

bool checkTfMessageBytes(const uint8_t* data, size_t size, std::string& error) {
  WireReader in(data, size, error);
  uint32_t transforms = 0;
  // A TransformStamped is at least a header (16 bytes), an empty child frame (4) and 7 doubles.
  if (!in.array(transforms, 16 + 4 + 56, "transforms")) return false;
  for (uint32_t i = 0; i < transforms; ++i) {
    if (!in.header() || !in.string("child_frame_id") || !in.skip(56, "transform")) return false;
  }
  return in.end("TFMessage");
}

}  // namespace reflection_classifier
