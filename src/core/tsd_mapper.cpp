#include "reflection_classifier/tsd_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reflection_classifier/prefilter.h"

namespace reflection_classifier {

namespace {

// rad per scan (2.3 deg/s at 40 Hz): a constant-velocity prediction turning faster is also tried
// without its turn (addScan).
constexpr double kTurningPerScan = 0.001;
// The fit without the turn replaces the other only with an rms below this share of the other's:
// between two fits of about equal quality, choosing only adds noise (so the museum loops of
// seeds 1 to 6 come out the same with or without the straight fit, to the tenth of a
// millimetre).
constexpr double kClearlyBetterRms = 0.8;
// What a scan point's residual is worth against the odometry: a standard deviation of 1 cm, the
// scanner's range noise. With 2 cm (the odometry held firmer) a perfect odometry did better
// along corridors (development seeds 48 to 72: 0.6 to 5.7 cm RMS, against 1.1 to 7.5), but one
// 2 % long and turning 0.01 rad/m did far worse (15 to 27 cm, against 2.9 to 12), and so did
// the museum with an odometry 3 % long (7.4 cm, against 2.4).
constexpr double kPointNoise = 0.01;
// m and rad: the odometry's noise when it stands still, so that its weight stays finite. The
// yaw's floor is under the stated noise of a step at walking speed (0.002 rad/m of 1.25 cm is
// 2.5e-5): with 1e-4 the odometry's yaw held 16 times less than it states, and a young map
// turned the fit by 4 to 10 mrad along a corridor (the corridor world 5.3 cm RMS offline, 3.0
// with 1e-5; tuning seeds 58 and 10: 7.5 -> 3.2 and 6.2 -> 4.5 cm).
constexpr double kStillTranslationNoise = 1e-4;
constexpr double kStillTurnNoise = 1e-5;
// An odometry turning 0.01 rad/m it does not state, held that firmly, drove the corridors of the
// ten tuning seeds 29 to 52 cm RMS off. Its yaw noise is widened by twice the turn per metre it
// lately missed beyond the stated one: 3.3 to 9.8 cm (widened once: 2.9 to 19 cm), while an
// odometry as good as it states, whose misses the fits' yaw noise makes look like 1 to 2
// mrad/m, keeps its hold (the same to 1 mm on those seeds).
constexpr double kMissedTurnWidening = 2.0;

// `step` (one scan period's motion) a fraction `share` of the way.
Pose2D partOf(const Pose2D& step, double share) {
  return {step.x * share, step.y * share, step.yaw * share};
}

// The motion over `periods` scan periods at one period's `step`: the arc a constant velocity
// drives, one step after the other.
Pose2D stepsOver(const Pose2D& step, double periods) {
  if (periods == 1.0) return step;
  Pose2D total;
  const int whole = static_cast<int>(periods);
  for (int i = 0; i < whole; ++i) total = total.compose(step);
  return total.compose(partOf(step, periods - whole));
}

}  // namespace

void setPredictionWeights(const TsdMapperOptions& options, const Pose2D& step,
                          double missed_turn_per_metre, RegistrationOptions& registration) {
  const double driven = std::hypot(step.x, step.y);
  const double position = kStillTranslationNoise + options.odom_translation_noise * driven;
  const double widening =
      kMissedTurnWidening *
      std::max(0.0, std::abs(missed_turn_per_metre) - options.odom_turn_per_metre_noise);
  const double yaw = kStillTurnNoise + options.odom_turn_noise * std::abs(step.yaw) +
                     (options.odom_turn_per_metre_noise + widening) * driven;
  registration.prediction_weight_position = std::pow(kPointNoise / position, 2);
  registration.prediction_weight_yaw = std::pow(kPointNoise / yaw, 2);
}

RangeScan mappingScan(const EchoScan& scan, const std::vector<uint8_t>& labels) {
  RangeScan out;
  mappingRanges(scan, labels, out.ranges);
  throughGlassRanges(scan, labels, out.through_glass, out.pane);
  out.angles.resize(scan.beams());
  for (size_t i = 0; i < scan.beams(); ++i) out.angles[i] = static_cast<float>(scan.angle(i));
  return out;
}

void rebuildMap(const std::vector<std::shared_ptr<const StoredScan>>& scans, TsdGrid& grid) {
  rebuildMap(
      scans.size(),
      [&](size_t i, Pose2D& pose) {
        pose = scans[i]->sensor_pose;
        return mappingScan(scans[i]->toEchoScan(), scans[i]->labels());
      },
      grid);
}

void TsdMapperCore::reset(const Pose2D& pose) {
  grid_.clear();
  pose_ = pose;
  velocity_ = Pose2D();
  started_ = false;
  localizing_ = false;
  rejected_in_a_row_ = 0;
  gap_.reset();
  calibration_.reset();
  last_scan_pose_.reset();
  unexplained_turn_.reset();
  last_scan_yaw_.reset();
  recent_fits_.clear();
}

void TsdMapperCore::localizeIn(TsdGrid map, const Pose2D& pose) {
  reset(pose);
  grid_.swap(map);
  localizing_ = true;
  started_ = true;
}

Pose2D TsdMapperCore::correctedOdometry(const Pose2D& odometry_delta) const {
  return options_.calibrate_odometry ? calibration_.correct(odometry_delta) : odometry_delta;
}

Pose2D TsdMapperCore::predict(const std::optional<Pose2D>& odometry_delta,
                              std::optional<int64_t> stamp_ns) const {
  if (odometry_delta) return pose_.compose(correctedOdometry(*odometry_delta));
  return pose_.compose(stepsOver(velocity_, stamp_ns ? gap_.periodsAt(*stamp_ns) : 1.0));
}

MapperUpdate TsdMapperCore::addScan(const RangeScan& scan,
                                    const std::optional<Pose2D>& odometry_delta,
                                    std::optional<int64_t> stamp_ns) {
  MapperUpdate update;
  const bool off_rate = stamp_ns && gap_.offRate(*stamp_ns);
  const double periods = stamp_ns ? gap_.advance(*stamp_ns) : 1.0;
  if (!started_) {
    started_ = true;
    update.integrated = grid_.integrate(scan, pose_);
    last_integrated_ = pose_;
    update.pose = pose_;
    return update;
  }
  const std::optional<Pose2D> odometry =
      odometry_delta ? std::optional<Pose2D>(correctedOdometry(*odometry_delta)) : std::nullopt;
  const Pose2D step = stepsOver(velocity_, periods);
  const Pose2D prediction = pose_.compose(odometry ? *odometry : step);
  // Only odometry is a prediction worth holding the fit to; constant velocity is not (without
  // odometry, a fit held to constant velocity puts the museum loop at 16.7 mm RMS, not 9.5).
  RegistrationOptions registration = options_.registration;
  if (odometry_delta)
    setPredictionWeights(options_, *odometry_delta, unexplained_turn_.perMetre(), registration);
  update.registration = registerScan(grid_, scan, prediction, registration);
  // Constant velocity takes a fit's correction of the yaw for a turn, and each prediction then
  // turns further. Once the yaw is off by the field's band over the range of the far walls that
  // fix it (0.01 rad at 20 m), the fit stays near where it started, and the mapper is lost (a
  // generated hall: 10.7 m RMS). So a turning prediction is also tried without its turn, and that
  // fit taken when it is clearly better. Most turns are real, and such a fit stops at its
  // coarsest level once it cannot be clearly better (the real recording: median 0.55 -> 0.43 ms a
  // scan).
  if (!odometry_delta && std::abs(velocity_.yaw) > kTurningPerScan) {
    const double give_up = update.registration.accepted
                               ? kClearlyBetterRms * update.registration.rms
                               : std::numeric_limits<double>::infinity();
    const RegistrationResult straight =
        registerScan(grid_, scan, pose_.compose({step.x, step.y, 0.0}), registration, give_up);
    if ((straight.accepted && !update.registration.accepted) ||
        (straight.accepted == update.registration.accepted &&
         straight.rms < kClearlyBetterRms * update.registration.rms))
      update.registration = straight;
  }
  // A scan off the rate is also fitted from the one-period prediction (the last motion, no pull),
  // and the better fit says which it was. Without odometry: a stamp late by a delivery held back
  // (stamps taken on receipt) looks like a gap, while the scan is one period on. With odometry,
  // which is read at the stamp: such a scan meets the odometry of a later pose, and the scans
  // queued behind it arrive together with the odometry of one pose, while each is one period on
  // (after a true gap the odometry's fit wins).
  double periods_taken = periods;
  bool odometry_taken = odometry_delta.has_value();
  Pose2D fitted_from = prediction;
  if (odometry_delta ? off_rate : periods != 1.0) {
    const Pose2D last_motion = pose_.compose(velocity_);
    const RegistrationResult one_period =
        registerScan(grid_, scan, last_motion, options_.registration);
    if ((one_period.accepted && !update.registration.accepted) ||
        (one_period.accepted == update.registration.accepted &&
         one_period.rms < update.registration.rms)) {
      update.registration = one_period;
      if (!odometry_delta) {
        periods_taken = 1.0;
      } else {
        odometry_taken = false;
        if (one_period.accepted) fitted_from = last_motion;
      }
    }
  }
  update.registered = update.registration.accepted;
  rejected_in_a_row_ = update.registered ? 0 : rejected_in_a_row_ + 1;
  const Pose2D pose = update.registered ? update.registration.pose : prediction;
  // Only a step between two poses the scans fixed alone, without the odometry's pull, measures
  // the odometry's error: a pose held by the odometry would measure it against itself.
  // A scan whose odometry was not its motion measures nothing of the odometry, nor does the
  // next, whose odometry starts from that stamp.
  const bool constrained = update.registered && update.registration.constrained;
  if (odometry_taken && constrained && last_scan_pose_)
    calibration_.observe(*odometry_delta,
                         last_scan_pose_->inverse().compose(update.registration.scan_pose));
  last_scan_pose_.reset();
  if (constrained && odometry_taken) last_scan_pose_ = update.registration.scan_pose;
  // Every accepted step measures the turn the odometry misses: walls fix the yaw in corridors
  // too, where nothing calibrates the odometry.
  if (odometry_taken && update.registered && last_scan_yaw_)
    unexplained_turn_.observe(
        odometry->translation().norm(),
        normalizeAngle(update.registration.scan_yaw - *last_scan_yaw_ - odometry->yaw));
  last_scan_yaw_.reset();
  if (update.registered && odometry_taken) last_scan_yaw_ = update.registration.scan_yaw;
  // The correction is the fit's from where it started: localizing, a burst's odometry would
  // otherwise add 1.25 cm a scan.
  recent_fits_.push_back({std::hypot(pose.x - fitted_from.x, pose.y - fitted_from.y),
                          update.registration.inlier_share});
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
  // Across a gap, the mean step of its periods (on an arc, to within its curvature).
  const Pose2D motion = pose_.inverse().compose(pose);
  velocity_ = periods_taken == 1.0 ? motion : partOf(motion, 1.0 / periods_taken);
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

std::string lostReason(const MapperUpdate& update) {
  if (!update.registered)
    return std::to_string(TsdMapperCore::kLostAfter) +
           " registrations in a row rejected; the pose is the prediction";
  return "the fits of the last " + std::to_string(TsdMapperCore::kLostAfter) +
         " scans moved the pose by " + std::to_string(update.recent_correction) + " m and left " +
         std::to_string(update.recent_inlier_share) +
         " of their points on the map: the start pose or the map is wrong";
}

}  // namespace reflection_classifier
