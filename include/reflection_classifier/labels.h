// Return labels, identical in value to the constants of ClassifiedScan.msg (DESIGN.md section 3).
#pragma once

#include <cstdint>

namespace reflection_classifier {

enum Label : uint8_t {
  kValid = 0,
  kNoise = 1,
  kReflective = 2,
  kAffected = 3,
  kMirror = 4,
  kMirrorAffected = 5,
  kTransparent = 6,
  kTransparentAffected = 7,
};

constexpr int kLabelCount = 8;

// True for labels of returns that lie on a reflective surface.
constexpr bool isSurfaceLabel(uint8_t label) {
  return label == kReflective || label == kMirror || label == kTransparent;
}
// True for labels of returns seen through or in a reflective surface.
constexpr bool isAffectedLabel(uint8_t label) {
  return label == kAffected || label == kMirrorAffected || label == kTransparentAffected;
}

const char* labelName(uint8_t label);

}  // namespace reflection_classifier
