// Estimated sensor positions against the truth, pose by pose: the RMS and the largest error in
// the plane that the evaluations and the tests report. ROS-free.
#pragma once

#include <cstddef>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {
namespace evaluation {

class TrajectoryError {
 public:
  // One pose; returns its position error (m).
  double add(const Pose2D& estimate, const Pose2D& truth);
  size_t poses() const { return poses_; }
  double rms() const;  // 0 without poses
  double largest() const { return largest_; }

 private:
  size_t poses_ = 0;
  double squared_ = 0.0;
  double largest_ = 0.0;
};

}  // namespace evaluation
}  // namespace reflection_classifier
