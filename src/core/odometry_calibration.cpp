#include "reflection_classifier/odometry_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace reflection_classifier {

namespace {

// A registered step may differ from the odometry's by the largest calibration error plus this
// much of registration noise (m, rad); beyond, it is a fault (slip, a jump), not calibration.
constexpr double kStepTranslationSlack = 0.005;
constexpr double kStepTurnSlack = 0.01;

}  // namespace

bool OdometryCalibration::observe(const Pose2D& odometry_delta, const Pose2D& registered_delta) {
  const Eigen::Vector2d odometry = odometry_delta.translation();
  const double d = odometry.norm(), a = odometry_delta.yaw;
  const double y = normalizeAngle(registered_delta.yaw - odometry_delta.yaw);
  if ((registered_delta.translation() - odometry).norm() >
          kMaxScaleError * d + kStepTranslationSlack ||
      std::abs(y) > kMaxScaleError * std::abs(a) + kMaxTurnPerMetre * d + kStepTurnSlack)
    return false;
  distance_ += d;
  turned_ += std::abs(a);
  odometry_sq_ += odometry.squaredNorm();
  cross_ += registered_delta.translation().dot(odometry);
  aa_ += a * a;
  ad_ += a * d;
  dd_ += d * d;
  ay_ += a * y;
  dy_ += d * y;
  return true;
}

double OdometryCalibration::scale() const {
  if (!calibrated() || !(odometry_sq_ > 0.0)) return 1.0;
  return std::clamp(cross_ / odometry_sq_, 1.0 - kMaxScaleError, 1.0 + kMaxScaleError);
}

OdometryCalibration::TurnModel OdometryCalibration::turnModel() const {
  TurnModel m;
  if (!calibrated() || !(dd_ > 0.0)) return m;
  const double det = aa_ * dd_ - ad_ * ad_;
  // Turning and driving together, never apart, cannot be told apart: then per metre only.
  if (turned_ >= kMinTurned && det > 1e-3 * aa_ * dd_) {
    m.scale_error = (dd_ * ay_ - ad_ * dy_) / det;
    m.per_metre = (aa_ * dy_ - ad_ * ay_) / det;
  } else {
    m.per_metre = dy_ / dd_;
  }
  m.scale_error = std::clamp(m.scale_error, -kMaxScaleError, kMaxScaleError);
  m.per_metre = std::clamp(m.per_metre, -kMaxTurnPerMetre, kMaxTurnPerMetre);
  return m;
}

double OdometryCalibration::turnScale() const { return 1.0 + turnModel().scale_error; }

double OdometryCalibration::turnPerMetre() const { return turnModel().per_metre; }

Pose2D OdometryCalibration::correct(const Pose2D& odometry_delta) const {
  const TurnModel turn = turnModel();
  const double s = scale();
  const double driven = odometry_delta.translation().norm();
  return {s * odometry_delta.x, s * odometry_delta.y,
          normalizeAngle((1.0 + turn.scale_error) * odometry_delta.yaw + turn.per_metre * driven)};
}

std::string OdometryCalibration::summary() const {
  char text[160];
  if (calibrated())
    std::snprintf(text, sizeof(text),
                  "translation x %.4f, turn x %.4f, %+.4f rad per metre (from %.1f m)", scale(),
                  turnScale(), turnPerMetre(), distance_);
  else
    std::snprintf(text, sizeof(text),
                  "measuring: %.2f of %.2f m driven where the scan fixes the pose", distance_,
                  min_distance_);
  return text;
}

}  // namespace reflection_classifier
