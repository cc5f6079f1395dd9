// Final labels scored against the emulator's truth, return by return: the shares the demo,
// the regression bags and the tests report. Only measured returns count: a beam without a
// return has no truth (the emulator calls it VALID), and the post-filter labels a beam that
// went into a mirror and never came back MIRROR_AFFECTED on purpose, so that it clears no free
// space behind the mirror. Counting those made "valid kept" read 87 % where it is 99.9 %.
// ROS-free.
#pragma once

#include <cstdint>
#include <vector>

#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/history.h"

namespace reflection_classifier {
namespace evaluation {

struct LabelScores {
  TruthShare phantoms_removed;   // truth MIRROR_AFFECTED, not kept for mapping
  TruthShare behind_glass_kept;  // truth TRANSPARENT_AFFECTED, kept
  TruthShare valid_kept;         // truth VALID, kept
  TruthShare surfaces_kept;      // truth on a reflective surface, kept
  // Truth MIRROR_AFFECTED, labelled anything but VALID: a phantom left VALID is one nothing took
  // for a reflection (one kept as TRANSPARENT_AFFECTED was taken for an object behind glass).
  TruthShare phantoms_labelled;

  // One measured return.
  void add(uint8_t truth, uint8_t label);

  // One scan: truth and labels per return, `ranges` the returns' ranges (m) in the same order.
  // False (nothing counted) when the three differ in length.
  bool add(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& labels,
           const std::vector<float>& ranges);
  // One stored scan's returns (StoredScan::measured), labels as its returns.
  bool addStored(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& labels,
                 const StoredScan& scan);
};

}  // namespace evaluation
}  // namespace reflection_classifier
