// Return labels, equal in value to the constants of ClassifiedScan.msg (docs/DESIGN.md section 3).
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

// Which verdict wins when several surfaces judge one return: behind beats on beats in front,
// a typed surface beats an untyped one, and behind a mirror (a phantom) beats behind glass.
constexpr int verdictRank(uint8_t label) {
  return label == kMirrorAffected                    ? 6
         : label == kTransparentAffected             ? 5
         : label == kAffected                        ? 4
         : label == kMirror || label == kTransparent ? 3
         : label == kReflective                      ? 2
                                                     : 0;
}

// The pre-filter's own verdict under a typed label it took from a known surface: REFLECTIVE on,
// AFFECTED behind. The post-filter re-types from its current surfaces, so that a type an early
// run gave and a later one corrected does not stay on the returns.
constexpr uint8_t untyped(uint8_t label) {
  return label == kMirror || label == kTransparent                   ? uint8_t{kReflective}
         : label == kMirrorAffected || label == kTransparentAffected ? uint8_t{kAffected}
                                                                     : label;
}

// Returns the chain keeps as real: real objects, the reflective surfaces themselves and objects
// seen through glass; not noise, not what lies behind an unknown or specular surface.
constexpr bool keptAsReal(uint8_t label) {
  return label == kValid || isSurfaceLabel(label) || label == kTransparentAffected;
}

// Returns a map is built from: those the beam hit directly, real objects and the surfaces. Seen
// through glass a beam carves the cells of the pane, which its neighbours mark where the pane
// echoes and drops out where it does not: a flickering pane the mapper registered against (with
// a run every 5 s, corridor training scenes drifted 3.8 and 5.5 cm RMS; without those returns
// 2.0 and 1.8 cm). A pane is an obstacle; what lies behind it is seen from its own side.
constexpr bool keptForMapping(uint8_t label) { return label == kValid || isSurfaceLabel(label); }

const char* labelName(uint8_t label);

}  // namespace reflection_classifier
