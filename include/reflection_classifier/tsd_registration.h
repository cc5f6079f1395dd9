// Registration of a scan directly against the TSD field: Gauss-Newton on the bilinear distance
// and its gradient, Huber weights, coarse to fine, and rejection of poor or implausible fits.
// ROS-free (Eigen).
#pragma once

#include <limits>

#include "reflection_classifier/tsd_grid.h"

namespace reflection_classifier {

struct RegistrationOptions {
  int iterations = 15;            // Gauss-Newton iterations per level
  double huber = 0.05;            // m: residuals beyond are down-weighted
  double max_jump = 0.3;          // m of correction beyond which the result is rejected
  double max_turn = 0.35;         // rad
  double min_inlier_share = 0.3;  // share of points with a valid field value
  double max_rms = 0.05;          // m of a good fit
  // Pull toward the prediction, in scan points' worth of information: on the position (per
  // metre) and on the yaw (per radian, over a metre of lever). Zero (the default): the scan
  // alone decides. TsdMapperCore sets them from the odometry's noise for each scan.
  double prediction_weight_position = 0.0;
  double prediction_weight_yaw = 0.0;
};

struct RegistrationResult {
  Pose2D pose;
  bool accepted = false;
  double rms = 0.0;
  double inlier_share = 0.0;
  int iterations = 0;
  // The scan alone fixes the position (its weakest direction has at least 0.4 of the
  // information of its strongest): a room, not a corridor.
  bool constrained = false;
  // Where the scan alone puts the sensor: `pose` without the pull toward the prediction (one
  // Gauss-Newton step back from it). Meaningful when `constrained`.
  Pose2D scan_pose;
  // The yaw the scan alone gives at the fit's position: the yaw's pull undone by a step on the
  // yaw's own information, which walls fix anywhere (in a corridor too).
  double scan_yaw = 0.0;
};

// Aligns the scan's points to the field, starting from `prediction`; coarse to fine over
// every 4th, 2nd and every point. A fit whose rms after the coarsest level is above
// `give_up_rms` stops there, not accepted, with that level's pose, rms and inliers: a second
// candidate that cannot win then costs only the coarsest level.
RegistrationResult registerScan(const TsdGrid& grid, const RangeScan& scan,
                                const Pose2D& prediction,
                                const RegistrationOptions& options = RegistrationOptions(),
                                double give_up_rms = std::numeric_limits<double>::infinity());

}  // namespace reflection_classifier
