// Unit direction of every beam of a scan, in the sensor frame. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "reflection_classifier/scan.h"

namespace reflection_classifier {

// Unit direction of every beam, recomputed only when the scan geometry changes.
class BeamDirections {
 public:
  void update(const EchoScan& scan) { update(scan.angle_min, scan.angle_increment, scan.beams()); }
  void update(double angle_min, double angle_increment, size_t beams);
  const Eigen::Vector2d& operator[](size_t beam) const { return directions_[beam]; }
  size_t size() const { return directions_.size(); }

 private:
  double angle_min_ = 0.0;
  double angle_increment_ = 0.0;
  std::vector<Eigen::Vector2d> directions_;
};

// The directions of one scan geometry, kept per thread: the scans of a history come from one
// sensor, so their directions are computed once, not per scan. Valid until the thread asks for
// another geometry.
const BeamDirections& sharedDirections(double angle_min, double angle_increment, size_t beams);

}  // namespace reflection_classifier
