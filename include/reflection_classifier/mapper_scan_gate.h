// Which scans the TSD mapper takes, with which odometry prior, and where its pose goes in tf:
// the decisions the TsdMapper nodelet makes on tf's answers and classify_bag on a bag's tf, so
// that the robot and the offline tool map the same scans. Fed with plain values; ROS-free.
//
// The rules: the first scans, and all once odometry was seen, may wait for their odometry (the
// caller waits, for as long as its odom_wait). After odometry was seen, a scan without it is
// dropped: a scan that overtook its odometry must not be predicted blind nor switch the map
// frame's child from odom to the base. Without odometry the mapper places the base (when a mount
// base -> sensor is known) or the sensor; with a robot description a mount that is not known yet
// is waited for, the scans dropped, for a while after the first scan: map -> sensor first and
// map -> base later would give the sensor two parents.
#pragma once

#include <cstdint>
#include <optional>

#include "reflection_classifier/geometry.h"

namespace reflection_classifier {

struct MapperScanGateOptions {
  bool mount_expected = false;  // a robot description will give tf the mount base -> sensor
  // After this many scans without odometry the mapper runs without it and stops waiting.
  int scans_to_find_odometry = 5;
  int64_t mount_wait_ns = 2'000'000'000;  // on the caller's clock, from the first scan
};

class MapperScanGate {
 public:
  // The map frame's child that the mapper's pose places.
  enum class MapChild { kOdometry, kBase, kSensor };
  enum class Verdict {
    kIntegrate,            // into the mapper, with `odometry_delta` as the prior
    kDropNoOdometry,       // odometry was seen but not for this scan
    kDropWaitingForMount,  // the mount base -> sensor is expected and not known yet
  };
  struct Input {
    // The sensor in the odometry frame at the scan's stamp, when tf has it (a checked pose).
    std::optional<Pose2D> odometry;
    bool has_base = false;        // a base frame other than the sensor's own is configured
    std::optional<Pose2D> mount;  // the sensor in the base frame, when tf has it; used only
                                  // without odometry
    int64_t clock_ns = 0;         // now, on the clock the mount wait runs on
  };
  struct Decision {
    Verdict verdict = Verdict::kIntegrate;
    std::optional<Pose2D> odometry_delta;     // the sensor's motion since the last scan with
                                              // odometry (kIntegrate)
    std::optional<Pose2D> resend_correction;  // map -> odometry, to send again at this scan's
                                              // stamp (kDropNoOdometry)
    MapChild child = MapChild::kSensor;       // kIntegrate
    std::optional<Pose2D> sensor_in_child;    // the odometry or mount pose, none for kSensor
  };

  explicit MapperScanGate(const MapperScanGateOptions& options = MapperScanGateOptions())
      : options_(options) {}

  // Whether the caller waits for this scan's odometry before it decides.
  bool waitsForOdometry() const {
    return odometry_seen_ || scans_before_odometry_ < options_.scans_to_find_odometry;
  }
  Decision decide(const Input& input);
  // The transform map -> decision.child for the mapper's pose of the sensor; with odometry it
  // is the correction that a later scan without odometry sends again.
  Pose2D placeInMap(const Decision& decision, const Pose2D& sensor_in_map);
  // The mapper starts over: no prior across, no correction to send again.
  void reset();

  bool odometrySeen() const { return odometry_seen_; }
  uint64_t droppedWithoutOdometry() const { return dropped_without_odometry_; }
  uint64_t droppedWaitingForMount() const { return dropped_waiting_for_mount_; }

 private:
  MapperScanGateOptions options_;
  bool odometry_seen_ = false;
  int scans_before_odometry_ = 0;
  std::optional<Pose2D> last_odometry_;
  std::optional<Pose2D> last_correction_;
  bool mount_seen_ = false;
  std::optional<int64_t> mount_wait_start_ns_;
  uint64_t dropped_without_odometry_ = 0, dropped_waiting_for_mount_ = 0;
};

}  // namespace reflection_classifier
