// Whether a material's confidence means something: of the real surfaces reported with a
// confidence in each band, the share typed right (a mirror typed metal is wrong), pooled over
// scenes. A calibrated confidence of 0.8 is right about 8 times in 10. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "reflection_classifier/evaluation/surface_scores.h"
#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/global_surface.h"

namespace reflection_classifier {
namespace evaluation {

struct ConfidenceBand {
  double from = 0.0, to = 0.0;  // confidence in [from, to); the last band includes 1
  TruthShare typed_right;
};

class ConfidenceCalibration {
 public:
  // Bands of a quarter: [0, 0.25), [0.25, 0.5), [0.5, 0.75), [0.75, 1].
  ConfidenceCalibration();
  // The real surfaces of `score` that a report lies on, with that report's confidence.
  void add(const SurfaceScore& score, const std::vector<GlobalSurface>& reported);
  const std::vector<ConfidenceBand>& bands() const { return bands_; }
  // A bar per band, its height the share typed right, the diagonal where a calibrated
  // confidence would put it.
  bool writeImage(const std::string& path) const;

 private:
  std::vector<ConfidenceBand> bands_;
};

}  // namespace evaluation
}  // namespace reflection_classifier
