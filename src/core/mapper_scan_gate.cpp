#include "reflection_classifier/mapper_scan_gate.h"

namespace reflection_classifier {

MapperScanGate::Decision MapperScanGate::decide(const Input& input) {
  Decision decision;
  if (!odometry_seen_) ++scans_before_odometry_;
  if (input.odometry) {
    odometry_seen_ = true;
    if (last_odometry_)
      decision.odometry_delta = last_odometry_->inverse().compose(*input.odometry);
    last_odometry_ = input.odometry;
    decision.child = MapChild::kOdometry;
    decision.sensor_in_child = input.odometry;
    return decision;
  }
  if (odometry_seen_) {
    ++dropped_without_odometry_;
    decision.verdict = Verdict::kDropNoOdometry;
    decision.resend_correction = last_correction_;
    return decision;
  }
  if (!input.has_base) return decision;
  if (!input.mount && !mount_seen_ && options_.mount_expected) {
    if (!mount_wait_start_ns_) mount_wait_start_ns_ = input.clock_ns;
    if (input.clock_ns - *mount_wait_start_ns_ < options_.mount_wait_ns) {
      ++dropped_waiting_for_mount_;
      decision.verdict = Verdict::kDropWaitingForMount;
      return decision;
    }
  }
  if (input.mount) {
    mount_seen_ = true;
    decision.child = MapChild::kBase;
    decision.sensor_in_child = input.mount;
  }
  return decision;
}

Pose2D MapperScanGate::placeInMap(const Decision& decision, const Pose2D& sensor_in_map) {
  const Pose2D link = decision.sensor_in_child
                          ? sensor_in_map.compose(decision.sensor_in_child->inverse())
                          : sensor_in_map;
  if (decision.child == MapChild::kOdometry) last_correction_ = link;
  return link;
}

void MapperScanGate::reset() {
  last_odometry_.reset();
  last_correction_.reset();
}

}  // namespace reflection_classifier
