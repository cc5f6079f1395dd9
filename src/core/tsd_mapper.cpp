#include "reflection_classifier/tsd_mapper.h"

#include <cmath>

#include "reflection_classifier/prefilter.h"

namespace reflection_classifier {

RangeScan mappingScan(const EchoScan& scan, const std::vector<uint8_t>& labels) {
  RangeScan out;
  mappingRanges(scan, labels, out.ranges);
  out.angles.resize(scan.beams());
  for (size_t i = 0; i < scan.beams(); ++i) out.angles[i] = static_cast<float>(scan.angle(i));
  return out;
}

void rebuildMap(const std::vector<std::shared_ptr<const StoredScan>>& scans, TsdGrid& grid) {
  grid.clear();
  for (TsdGrid::Beams beams : {TsdGrid::Beams::kReturns, TsdGrid::Beams::kNoReturns})
    for (const auto& stored : scans)
      grid.integrate(mappingScan(stored->toEchoScan(), stored->labels()), stored->sensor_pose,
                     beams);
}

void TsdMapperCore::reset(const Pose2D& pose) {
  grid_.clear();
  pose_ = pose;
  velocity_ = Pose2D();
  started_ = false;
  localizing_ = false;
  rejected_in_a_row_ = 0;
  recent_fits_.clear();
}

void TsdMapperCore::localizeIn(TsdGrid map, const Pose2D& pose) {
  reset(pose);
  grid_.swap(map);
  localizing_ = true;
  started_ = true;
}

Pose2D TsdMapperCore::predict(const std::optional<Pose2D>& odometry_delta) const {
  return pose_.compose(odometry_delta ? *odometry_delta : velocity_);
}

MapperUpdate TsdMapperCore::addScan(const RangeScan& scan,
                                    const std::optional<Pose2D>& odometry_delta) {
  MapperUpdate update;
  if (!started_) {
    started_ = true;
    update.integrated = grid_.integrate(scan, pose_);
    last_integrated_ = pose_;
    update.pose = pose_;
    return update;
  }
  const Pose2D prediction = predict(odometry_delta);
  // Only odometry is a prediction worth holding a poorly constrained direction to; constant
  // velocity is not (without odometry the museum loop went from 9.5 to 16.7 mm RMS).
  RegistrationOptions registration = options_.registration;
  if (!odometry_delta) registration.prediction_weight = 0.0;
  update.registration = registerScan(grid_, scan, prediction, registration);
  update.registered = update.registration.accepted;
  rejected_in_a_row_ = update.registered ? 0 : rejected_in_a_row_ + 1;
  const Pose2D pose = update.registered ? update.registration.pose : prediction;
  recent_fits_.push_back(
      {std::hypot(pose.x - prediction.x, pose.y - prediction.y), update.registration.inlier_share});
  if (recent_fits_.size() > static_cast<size_t>(kLostAfter)) recent_fits_.pop_front();
  double shares = 0.0;
  for (const Fit& fit : recent_fits_) {
    update.recent_correction += fit.correction;
    shares += fit.inlier_share;
  }
  update.recent_inlier_share = shares / static_cast<double>(recent_fits_.size());
  update.lost = rejected_in_a_row_ >= kLostAfter ||
                (localizing_ && (update.recent_correction > options_.registration.max_jump ||
                                 update.recent_inlier_share < options_.lost_inlier_share));
  velocity_ = pose_.inverse().compose(pose);
  pose_ = pose;
  update.pose = pose;
  if (localizing_) return update;
  // A rejected fit keeps the prediction and leaves the map alone.
  const bool moved = std::hypot(pose.x - last_integrated_.x, pose.y - last_integrated_.y) >=
                     options_.integrate_distance;
  const bool turned =
      std::abs(normalizeAngle(pose.yaw - last_integrated_.yaw)) >= options_.integrate_angle;
  if (update.registered && (moved || turned) && grid_.integrate(scan, pose)) {
    last_integrated_ = pose;
    update.integrated = true;
  }
  return update;
}

}  // namespace reflection_classifier
