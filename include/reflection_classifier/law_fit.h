// A least-squares fit y = a + b x1 + c x2 kept as its sums, so that a classification run fits
// the intensities of hundreds of thousands of returns without keeping them. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace reflection_classifier {

class LawFit {
 public:
  void add(double x1, double x2, double y);
  // Adds the samples of another fit (kept as sums: the same fit as one that was given all of
  // them, to rounding).
  void merge(const LawFit& other);
  size_t samples() const { return samples_; }
  // (a, b, c); the least-norm solution when the samples do not span x1 or x2 (x2 always 0
  // fits y = a + b x1).
  Eigen::Vector3d coefficients() const;
  // The RMS of y about the fit (0 without samples).
  double residual() const;

 private:
  Eigen::Matrix3d normal_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d moments_ = Eigen::Vector3d::Zero();
  double squares_ = 0.0;
  size_t samples_ = 0;
};

}  // namespace reflection_classifier
