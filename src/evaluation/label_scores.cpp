#include "reflection_classifier/evaluation/label_scores.h"

#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {
namespace evaluation {

bool LabelScores::add(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& labels,
                      const std::vector<float>& ranges) {
  if (truth.size() != labels.size() || truth.size() != ranges.size()) return false;
  for (size_t k = 0; k < truth.size(); ++k) {
    if (!std::isfinite(ranges[k])) continue;
    const uint8_t t = truth[k];
    const bool kept = keptAsReal(labels[k]);
    if (t == kMirrorAffected) phantoms_removed.add(!kept);
    if (t == kTransparentAffected) behind_glass_kept.add(kept);
    if (t == kValid) valid_kept.add(kept);
    if (isSurfaceLabel(t)) surfaces_kept.add(kept);
  }
  return true;
}

}  // namespace evaluation
}  // namespace reflection_classifier
