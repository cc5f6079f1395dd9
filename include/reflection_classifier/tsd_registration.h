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
  // Pull toward the prediction along directions the scan constrains poorly (less than a tenth
  // of the best-constrained one), in scan points' worth of information (per metre, per radian
  // over a metre of lever): along a corridor the prediction (odometry) holds the pose instead
  // of letting it slide; across it, and in a room, the scan alone decides. TsdMapperCore
  // uses it only with odometry.
  double prediction_weight = 100.0;
};

struct RegistrationResult {
  Pose2D pose;
  bool accepted = false;
  double rms = 0.0;
  double inlier_share = 0.0;
  int iterations = 0;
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
