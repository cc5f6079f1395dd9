#include "reflection_classifier/evaluation/trajectory_error.h"

#include <algorithm>
#include <cmath>

namespace reflection_classifier {
namespace evaluation {

double TrajectoryError::add(const Pose2D& estimate, const Pose2D& truth) {
  const double squared = (estimate.translation() - truth.translation()).squaredNorm();
  const double error = std::sqrt(squared);
  squared_ += squared;
  largest_ = std::max(largest_, error);
  ++poses_;
  return error;
}

double TrajectoryError::rms() const {
  return poses_ ? std::sqrt(squared_ / static_cast<double>(poses_)) : 0.0;
}

}  // namespace evaluation
}  // namespace reflection_classifier
