#include "reflection_classifier/law_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace reflection_classifier {

void LawFit::add(double x1, double x2, double y) {
  const Eigen::Vector3d row(1.0, x1, x2);
  normal_.noalias() += row * row.transpose();
  moments_ += y * row;
  squares_ += y * y;
  ++samples_;
}

void LawFit::merge(const LawFit& other) {
  normal_ += other.normal_;
  moments_ += other.moments_;
  squares_ += other.squares_;
  samples_ += other.samples_;
}

Eigen::Vector3d LawFit::coefficients() const {
  if (samples_ == 0) return Eigen::Vector3d::Zero();
  return normal_.completeOrthogonalDecomposition().solve(moments_);
}

double LawFit::residual() const {
  if (samples_ == 0) return 0.0;
  const Eigen::Vector3d law = coefficients();
  // Sum of (y - law . row)^2 from the sums; rounding may leave it a hair below 0.
  const double squares = squares_ - 2.0 * law.dot(moments_) + law.dot(normal_ * law);
  return std::sqrt(std::max(0.0, squares) / static_cast<double>(samples_));
}

}  // namespace reflection_classifier
