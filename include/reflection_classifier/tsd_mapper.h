// Scan-to-map SLAM on the TSD grid: prediction (odometry when given, else constant velocity),
// registration against the field, rejection of poor or implausible fits, integration when the
// pose moved or turned past thresholds. In localization mode it registers against a saved map
// and never changes it. ROS-free.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reflection_classifier/history.h"
#include "reflection_classifier/odometry_calibration.h"
#include "reflection_classifier/scan.h"
#include "reflection_classifier/scan_gap.h"
#include "reflection_classifier/tsd_grid.h"
#include "reflection_classifier/tsd_registration.h"
#include "reflection_classifier/unexplained_turn.h"

namespace reflection_classifier {

struct TsdMapperOptions {
  TsdOptions grid;
  RegistrationOptions registration;
  double integrate_distance = 0.05;  // m moved since the last integrated scan
  double integrate_angle = 0.05;     // rad turned since then
  // Localization: lost when the last kLostAfter fits had less than this share of their points
  // on the map's surfaces on average (a fit can settle 0.4 m off where part of the scan lines
  // up, most of all where odometry holds it there).
  double lost_inlier_share = 0.9;
  // Odometry is corrected by the systematic errors estimated where the scan alone fixes the
  // pose (OdometryCalibration); false: taken as it comes.
  bool calibrate_odometry = true;
  // The (calibrated) odometry's noise per step, in the spirit of amcl's odom_alpha: how firmly
  // its prediction holds the fit. Standard deviations: of the position, a share of the metres
  // driven; of the yaw, a share of the radians turned plus rad per metre driven. The defaults
  // are the emulator's odometry.
  double odom_translation_noise = 0.02;
  double odom_turn_noise = 0.02;
  double odom_turn_per_metre_noise = 0.002;
};

// The registration's pull toward an odometry prediction of `step` (RegistrationOptions'
// prediction weights) for the odometry noise of `options`, its yaw's widened by twice the
// turn per metre the odometry lately missed beyond odom_turn_per_metre_noise
// (UnexplainedTurn::perMetre).
void setPredictionWeights(const TsdMapperOptions& options, const Pose2D& step,
                          double missed_turn_per_metre, RegistrationOptions& registration);

struct MapperUpdate {
  Pose2D pose;
  bool registered = false;  // false: the pose is the prediction (first scan or rejected fit)
  bool integrated = false;
  // Lost: kLostAfter registrations in a row rejected (the pose is a guess), or, localizing, the
  // fits of the last kLostAfter scans moved the pose by more than max_jump together (a tracked
  // robot needs millimetres; a wrong start pose or a wrong map needs that much) or left less
  // than lost_inlier_share of their points on the map.
  bool lost = false;
  double recent_correction = 0.0;    // m, summed over the last kLostAfter scans
  double recent_inlier_share = 1.0;  // mean over them
  RegistrationResult registration;
};

// The scan a map is built from: per beam the nearest return its labels keep for mapping
// (mappingRanges), with the beam angles. `labels` has one entry per return of `scan`.
RangeScan mappingScan(const EchoScan& scan, const std::vector<uint8_t>& labels);

// The refined map: the stored scans integrated on their poses with their labels (the
// classification run's), as the TsdMapper rebuilds it after each run.
void rebuildMap(const std::vector<std::shared_ptr<const StoredScan>>& scans, TsdGrid& grid);
// The same from `count` scans in any form: mapping_scan_at(i, pose) gives scan i's mapping
// scan (mappingScan) and sets its pose. Every scan's returns go in before any beam without
// one, so scans are asked for twice. The TsdMapper builds from the history message this way,
// without a copy of the whole history beside it.
template <typename MappingScanAt>
void rebuildMap(size_t count, MappingScanAt&& mapping_scan_at, TsdGrid& grid) {
  grid.clear();
  for (TsdGrid::Beams beams : {TsdGrid::Beams::kReturns, TsdGrid::Beams::kNoReturns}) {
    for (size_t i = 0; i < count; ++i) {
      Pose2D pose;
      const RangeScan scan = mapping_scan_at(i, pose);
      grid.integrate(scan, pose, beams);
    }
  }
}

class TsdMapperCore {
 public:
  explicit TsdMapperCore(const TsdMapperOptions& options = TsdMapperOptions())
      : options_(options), grid_(options.grid) {}

  // One scan (sensor frame). `odometry_delta`: sensor motion since the previous scan, if known.
  // `stamp_ns`: the scan's time, if known. Without odometry the prediction carries the last
  // motion on over as many scan periods as passed (ScanGap): after a sensor reconnected 1.6 s
  // later, one period's step left the prediction 0.8 m behind a robot at walking speed, where
  // no fit reaches, and the mapper lost its place.
  MapperUpdate addScan(const RangeScan& scan,
                       const std::optional<Pose2D>& odometry_delta = std::nullopt,
                       std::optional<int64_t> stamp_ns = std::nullopt);
  // Where the next scan (at `stamp_ns`, if known) is expected: the last pose moved by the
  // (calibrated) odometry, else by the last motion (constant velocity).
  Pose2D predict(const std::optional<Pose2D>& odometry_delta = std::nullopt,
                 std::optional<int64_t> stamp_ns = std::nullopt) const;
  void reset(const Pose2D& pose = Pose2D());
  // Localization: `map` is the map from now on, every scan (the first too) registers against it
  // starting at `pose`, and nothing is integrated.
  void localizeIn(TsdGrid map, const Pose2D& pose);
  bool localizing() const { return localizing_; }
  static constexpr int kLostAfter = 10;
  const TsdGrid& grid() const { return grid_; }
  TsdGrid& grid() { return grid_; }
  const Pose2D& pose() const { return pose_; }
  const OdometryCalibration& odometryCalibration() const { return calibration_; }
  const UnexplainedTurn& unexplainedTurn() const { return unexplained_turn_; }

 private:
  TsdMapperOptions options_;
  TsdGrid grid_;
  Pose2D pose_;
  Pose2D velocity_;  // last motion over one scan period, in the previous sensor frame
  ScanGap gap_;
  Pose2D last_integrated_;
  bool started_ = false;
  bool localizing_ = false;
  int rejected_in_a_row_ = 0;
  OdometryCalibration calibration_;
  // The previous scan's pose as its scan alone put it, when that fixed it.
  std::optional<Pose2D> last_scan_pose_;
  UnexplainedTurn unexplained_turn_;
  std::optional<double> last_scan_yaw_;  // of the previous scan, when its fit was accepted
  Pose2D correctedOdometry(const Pose2D& odometry_delta) const;
  struct Fit {
    double correction, inlier_share;
  };
  std::deque<Fit> recent_fits_;  // of the last kLostAfter scans
};

// Why `update` is lost, in words for the log.
std::string lostReason(const MapperUpdate& update);

}  // namespace reflection_classifier
