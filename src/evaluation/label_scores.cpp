#include "reflection_classifier/evaluation/label_scores.h"

#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {
namespace evaluation {

void LabelScores::add(uint8_t truth, uint8_t label) {
  const bool kept = keptAsReal(label);
  if (truth == kMirrorAffected) {
    phantoms_removed.add(!kept);
    phantoms_labelled.add(label != kValid);
  }
  if (truth == kTransparentAffected) behind_glass_kept.add(kept);
  if (truth == kValid) valid_kept.add(kept);
  if (isSurfaceLabel(truth)) surfaces_kept.add(kept);
}

bool LabelScores::add(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& labels,
                      const std::vector<float>& ranges) {
  if (truth.size() != labels.size() || truth.size() != ranges.size()) return false;
  for (size_t k = 0; k < truth.size(); ++k)
    if (std::isfinite(ranges[k])) add(truth[k], labels[k]);
  return true;
}

bool LabelScores::addStored(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& labels,
                            const StoredScan& scan) {
  if (truth.size() != labels.size() || truth.size() != scan.returns()) return false;
  for (size_t k = 0; k < truth.size(); ++k)
    if (scan.measured(k)) add(truth[k], labels[k]);
  return true;
}

}  // namespace evaluation
}  // namespace reflection_classifier
