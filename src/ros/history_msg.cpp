#include "reflection_classifier/ros/history_msg.h"

#include <limits>

namespace reflection_classifier {

ClassifiedHistory toHistoryMsg(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                               const std_msgs::Header& header, const std::string& sensor_frame) {
  ClassifiedHistory msg;
  msg.header = header;
  msg.sensor_frame = sensor_frame;
  size_t beams = 0, returns = 0;
  for (const auto& scan : scans) {
    beams += scan->beams();
    returns += scan->returns();
  }
  msg.stamps.reserve(scans.size());
  msg.sensor_poses.reserve(scans.size());
  msg.angle_min.reserve(scans.size());
  msg.angle_increment.reserve(scans.size());
  msg.scan_beam_offset.reserve(scans.size() + 1);
  msg.scan_return_offset.reserve(scans.size() + 1);
  msg.echoes.reserve(beams);
  msg.range_mm.reserve(returns);
  msg.labels.reserve(returns);
  msg.scan_beam_offset.push_back(0);
  msg.scan_return_offset.push_back(0);
  for (size_t i = 0; i < scans.size(); ++i) {
    const StoredScan& scan = *scans[i];
    msg.stamps.emplace_back().fromNSec(static_cast<uint64_t>(scan.stamp_ns));
    geometry_msgs::Pose2D& pose = msg.sensor_poses.emplace_back();
    pose.x = scan.sensor_pose.x;
    pose.y = scan.sensor_pose.y;
    pose.theta = scan.sensor_pose.yaw;
    msg.angle_min.push_back(scan.angle_min);
    msg.angle_increment.push_back(scan.angle_increment);
    for (size_t b = 0; b < scan.beams(); ++b) msg.echoes.push_back(scan.echoes(b));
    msg.range_mm.insert(msg.range_mm.end(), scan.range_mm.begin(), scan.range_mm.end());
    for (size_t k = 0; k < scan.returns(); ++k) msg.labels.push_back(scan.label(k));
    msg.scan_beam_offset.push_back(static_cast<uint32_t>(msg.echoes.size()));
    msg.scan_return_offset.push_back(static_cast<uint32_t>(msg.range_mm.size()));
  }
  return msg;
}

std::string historyMsgError(const ClassifiedHistory& msg) {
  const size_t n = msg.stamps.size();
  if (msg.sensor_poses.size() != n || msg.angle_min.size() != n || msg.angle_increment.size() != n)
    return "per-scan arrays of different lengths";
  if (msg.scan_beam_offset.size() != n + 1 || msg.scan_return_offset.size() != n + 1)
    return "offsets are not scans + 1 entries";
  if (msg.range_mm.size() != msg.labels.size())
    return std::to_string(msg.labels.size()) + " labels for " +
           std::to_string(msg.range_mm.size()) + " ranges";
  if (msg.scan_beam_offset.front() != 0 || msg.scan_return_offset.front() != 0 ||
      msg.scan_beam_offset.back() != msg.echoes.size() ||
      msg.scan_return_offset.back() != msg.range_mm.size())
    return "offsets do not span the arrays";
  // Rising offsets from 0 to the sizes stay inside the arrays.
  for (size_t i = 0; i < n; ++i)
    if (msg.scan_beam_offset[i + 1] < msg.scan_beam_offset[i] ||
        msg.scan_return_offset[i + 1] < msg.scan_return_offset[i])
      return "offsets fall at scan " + std::to_string(i);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t b0 = msg.scan_beam_offset[i], b1 = msg.scan_beam_offset[i + 1];
    const uint32_t r0 = msg.scan_return_offset[i], r1 = msg.scan_return_offset[i + 1];
    size_t returns = 0;
    for (uint32_t b = b0; b < b1; ++b) returns += msg.echoes[b];
    if (returns != r1 - r0)
      return "scan " + std::to_string(i) + ": " + std::to_string(returns) + " echoes for " +
             std::to_string(r1 - r0) + " returns";
  }
  return "";
}

size_t historyScans(const ClassifiedHistory& msg) { return msg.stamps.size(); }

HistoryEntry historyEntry(const ClassifiedHistory& msg, size_t i) {
  HistoryEntry entry;
  entry.stamp_ns = static_cast<int64_t>(msg.stamps[i].toNSec());
  entry.sensor_pose = {msg.sensor_poses[i].x, msg.sensor_poses[i].y, msg.sensor_poses[i].theta};
  EchoScan& scan = entry.scan;
  scan.angle_min = msg.angle_min[i];
  scan.angle_increment = msg.angle_increment[i];
  scan.range_min = 0.002;
  const uint32_t b0 = msg.scan_beam_offset[i], b1 = msg.scan_beam_offset[i + 1];
  const uint32_t r0 = msg.scan_return_offset[i], r1 = msg.scan_return_offset[i + 1];
  scan.offsets.assign(1, 0);
  for (uint32_t b = b0; b < b1; ++b) scan.offsets.push_back(scan.offsets.back() + msg.echoes[b]);
  scan.ranges.resize(r1 - r0);
  for (uint32_t k = r0; k < r1; ++k) scan.ranges[k - r0] = StoredScan::rangeOfCode(msg.range_mm[k]);
  entry.labels.assign(msg.labels.begin() + r0, msg.labels.begin() + r1);
  return entry;
}

}  // namespace reflection_classifier
