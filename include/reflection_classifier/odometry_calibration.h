// Online calibration of wheel odometry against the scan matcher. Where the scan alone fixes the
// pose (a room, not a corridor), the registered motion is compared with the odometry's, and the
// usual systematic errors of wheel odometry are estimated by least squares: a scale of the
// translation (wheel diameter), a scale of the turn (wheel base) and a turn per metre driven
// (unequal wheels). Along a corridor, where the scan cannot fix the pose, the corrected
// odometry then holds it. ROS-free.
#pragma once

#include <string>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {

class OdometryCalibration {
 public:
  // `min_distance`: metres of observed driving before the estimate is applied.
  explicit OdometryCalibration(double min_distance = 2.0) : min_distance_(min_distance) {}

  // One step the scan alone fixed: the odometry's motion and the registered one, both in the
  // previous sensor frame. A step farther off than any calibration explains (a wheel slipping,
  // a fit jumping back onto the map) is left out; returns whether it was taken.
  bool observe(const Pose2D& odometry_delta, const Pose2D& registered_delta);
  // The odometry's motion corrected by the estimate; unchanged until min_distance is observed.
  Pose2D correct(const Pose2D& odometry_delta) const;
  bool calibrated() const { return distance_ >= min_distance_; }
  double observedDistance() const { return distance_; }  // m
  double scale() const;                                  // of the translation
  double turnScale() const;     // of the turn; 1 until kMinTurned was observed
  double turnPerMetre() const;  // rad the odometry misses per metre driven
  void reset() { *this = OdometryCalibration(min_distance_); }
  // For people: the estimate and what it rests on, or how far it has to go.
  std::string summary() const;

  // Estimates beyond these are taken for a fault, not for calibration, and held at them.
  static constexpr double kMaxScaleError = 0.2;
  static constexpr double kMaxTurnPerMetre = 0.1;
  // rad turned before the turn's scale is estimated: until then a turn per metre alone
  // explains the yaw the odometry misses.
  static constexpr double kMinTurned = M_PI;

 private:
  double min_distance_;
  double distance_ = 0.0;     // m of odometry observed
  double turned_ = 0.0;       // rad of odometry observed
  double odometry_sq_ = 0.0;  // sum of |t_odometry|^2
  double cross_ = 0.0;        // sum of t_registered . t_odometry
  // Least squares of the missed yaw y = yaw_registered - yaw_odometry on the odometry's turn
  // a and distance d: sums of a^2, a d, d^2, a y, d y.
  double aa_ = 0.0, ad_ = 0.0, dd_ = 0.0, ay_ = 0.0, dy_ = 0.0;
  struct TurnModel {
    double scale_error = 0.0, per_metre = 0.0;
  };
  TurnModel turnModel() const;
};

}  // namespace reflection_classifier
