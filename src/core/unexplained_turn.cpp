#include "reflection_classifier/unexplained_turn.h"

#include <cmath>

namespace reflection_classifier {

void UnexplainedTurn::observe(double driven, double missed_turn) {
  if (!std::isfinite(driven) || !std::isfinite(missed_turn) || driven < 0.0) return;
  const double keep = std::exp(-driven / horizon_);
  driven_missed_ = keep * driven_missed_ + driven * missed_turn;
  driven_sq_ = keep * driven_sq_ + driven * driven;
  total_driven_ += driven;
}

double UnexplainedTurn::perMetre() const {
  return total_driven_ >= 0.25 * horizon_ && driven_sq_ > 0.0 ? driven_missed_ / driven_sq_ : 0.0;
}

}  // namespace reflection_classifier
