// The turn a wheel odometry has lately missed per metre driven, beyond what its calibration
// corrects. Measured on every registered step, in rooms and corridors alike (walls fix the yaw
// anywhere), against the yaw the scan alone gives, and forgotten over the last metres. The
// mapper widens the odometry's yaw noise by it: an odometry that turns where it states it does
// not (unequal wheels in a corridor, where no room has calibrated it yet) stops holding the yaw
// it gets wrong. ROS-free.
#pragma once

namespace reflection_classifier {

class UnexplainedTurn {
 public:
  // `horizon`: metres over which a step's weight falls to 1/e.
  explicit UnexplainedTurn(double horizon = 1.0) : horizon_(horizon) {}

  // One step: metres driven and the yaw the scan gave minus the (calibrated) odometry's.
  void observe(double driven, double missed_turn);
  // Least-squares rad per metre over the recent steps; 0 until a quarter of the horizon was
  // driven.
  double perMetre() const;
  void reset() { *this = UnexplainedTurn(horizon_); }

 private:
  double horizon_;
  // Exponentially forgotten sums of d * y and d^2.
  double driven_missed_ = 0.0, driven_sq_ = 0.0;
  double total_driven_ = 0.0;
};

}  // namespace reflection_classifier
