#include "reflection_classifier/ros/conversions.h"

#include <cmath>
#include <limits>

#include "reflection_classifier/ros/wire_checks.h"
#include "reflection_classifier/tsd_grid.h"

namespace reflection_classifier {

void toMultiEchoScan(const scip::EchoRecord& record, const scip::DeviceParameters& device,
                     const scip::DataRequest& request, sensor_msgs::MultiEchoLaserScan& out) {
  const double step = 2.0 * M_PI / device.resolution;
  // A cluster of steps is reported at its centre.
  out.angle_min = device.stepAngle(request.start) + 0.5 * (request.cluster - 1) * step;
  out.angle_increment = request.cluster * step;
  out.angle_max =
      out.angle_min + out.angle_increment * (record.steps() > 0 ? record.steps() - 1 : 0);
  out.time_increment = request.cluster * device.scanPeriod() / device.resolution;
  out.scan_time = device.scanPeriod() * (request.interval + 1);
  out.range_min = device.min_range_mm / 1000.0;
  out.range_max = device.max_range_mm / 1000.0;

  const size_t steps = record.steps();
  const bool with_intensity = !record.intensity.empty();
  out.ranges.resize(steps);
  out.intensities.resize(with_intensity ? steps : 0);
  for (size_t i = 0; i < steps; ++i) {
    const uint32_t begin = record.offsets[i];
    const uint32_t end = record.offsets[i + 1];
    std::vector<float>& ranges = out.ranges[i].echoes;
    ranges.resize(end - begin);
    for (uint32_t k = begin; k < end; ++k) {
      ranges[k - begin] = scip::rangeOf(record.distance_mm[k], device);
    }
    if (with_intensity) {
      std::vector<float>& intensities = out.intensities[i].echoes;
      intensities.assign(record.intensity.begin() + begin, record.intensity.begin() + end);
    }
  }
}

void copyScanGeometry(const sensor_msgs::MultiEchoLaserScan& in, sensor_msgs::LaserScan& out) {
  out.header = in.header;
  out.angle_min = in.angle_min;
  out.angle_max = in.angle_max;
  out.angle_increment = in.angle_increment;
  out.time_increment = in.time_increment;
  out.scan_time = in.scan_time;
  out.range_min = in.range_min;
  out.range_max = in.range_max;
}

void toLaserScan(const sensor_msgs::MultiEchoLaserScan& in, EchoSelection selection,
                 sensor_msgs::LaserScan& out) {
  copyScanGeometry(in, out);
  const size_t beams = in.ranges.size();
  const bool with_intensity = in.intensities.size() == beams;
  out.ranges.assign(beams, std::numeric_limits<float>::infinity());
  out.intensities.assign(with_intensity ? beams : 0, 0.0f);
  for (size_t i = 0; i < beams; ++i) {
    const std::vector<float>& echoes = in.ranges[i].echoes;
    if (echoes.empty()) continue;
    const bool echo_intensities =
        with_intensity && in.intensities[i].echoes.size() == echoes.size();
    size_t chosen = 0;
    if (selection == EchoSelection::kLast) {
      chosen = echoes.size() - 1;
    } else if (selection == EchoSelection::kMostIntense && echo_intensities) {
      const std::vector<float>& intensities = in.intensities[i].echoes;
      for (size_t k = 1; k < echoes.size(); ++k) {
        if (intensities[k] > intensities[chosen]) chosen = k;
      }
    }
    out.ranges[i] = echoes[chosen];
    if (echo_intensities) out.intensities[i] = in.intensities[i].echoes[chosen];
  }
}

bool checkScanAngles(double angle_min, double angle_increment, size_t beams, std::string& error) {
  constexpr double kTurn = 2.0 * M_PI + 1e-3;  // float rounding of a full turn
  if (!std::isfinite(angle_min) || !std::isfinite(angle_increment)) {
    error = "angle_min or angle_increment is not finite";
  } else if (std::abs(angle_min) > kTurn) {
    error = "angle_min " + std::to_string(angle_min) + " rad is beyond one turn";
  } else if (beams > 1 && angle_increment == 0.0) {
    error = "angle_increment is 0 for " + std::to_string(beams) + " beams";
  } else if (beams > 1 && std::abs(angle_increment) * static_cast<double>(beams - 1) > kTurn) {
    error = std::to_string(beams) + " beams of " + std::to_string(angle_increment) +
            " rad span more than one turn";
  } else {
    return true;
  }
  return false;
}

bool checkPose(const Pose2D& pose, std::string& error) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
    error = "the pose is not finite";
    return false;
  }
  if (!TsdGrid::contains({pose.x, pose.y}, 1000.0)) {
    error = "the pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) +
            ") lies beyond the map's extent";
    return false;
  }
  return true;
}

bool fromMultiEchoScan(const sensor_msgs::MultiEchoLaserScan& in, EchoScan& out,
                       std::string& error) {
  out.clear();
  const size_t beams = in.ranges.size();
  if (!checkScanAngles(in.angle_min, in.angle_increment, beams, error)) return false;
  if (beams > kMaxScanBeams) {
    error = std::to_string(beams) + " beams; no scanner sends more than " +
            std::to_string(kMaxScanBeams);
    return false;
  }
  const bool with_intensity = !in.intensities.empty();
  if (with_intensity && in.intensities.size() != beams) {
    error = "ranges has " + std::to_string(beams) + " beams but intensities " +
            std::to_string(in.intensities.size());
    return false;
  }
  out.angle_min = in.angle_min;
  out.angle_increment = in.angle_increment;
  out.range_min = std::isfinite(in.range_min) ? in.range_min : 0.0;
  out.range_max = in.range_max > 0 ? in.range_max : std::numeric_limits<double>::infinity();
  out.offsets.reserve(beams + 1);
  for (size_t i = 0; i < beams; ++i) {
    out.offsets.push_back(static_cast<uint32_t>(out.ranges.size()));
    const std::vector<float>& echoes = in.ranges[i].echoes;
    if (echoes.size() > kMaxEchoesPerBeam) {
      error = "beam " + std::to_string(i) + " has " + std::to_string(echoes.size()) +
              " echoes; no scanner sends more than " + std::to_string(kMaxEchoesPerBeam);
      out.clear();
      return false;
    }
    if (with_intensity) {
      const std::vector<float>& intensities = in.intensities[i].echoes;
      if (intensities.size() != echoes.size()) {
        error = "beam " + std::to_string(i) + " has " + std::to_string(echoes.size()) +
                " ranges but " + std::to_string(intensities.size()) + " intensities";
        out.clear();
        return false;
      }
      out.intensities.insert(out.intensities.end(), intensities.begin(), intensities.end());
    }
    out.ranges.insert(out.ranges.end(), echoes.begin(), echoes.end());
  }
  out.offsets.push_back(static_cast<uint32_t>(out.ranges.size()));
  return true;
}

ReflectiveSurface toSurfaceMsg(const GlobalSurface& s) {
  ReflectiveSurface msg;
  msg.id = s.id;
  msg.start.x = s.start.x();
  msg.start.y = s.start.y();
  msg.end.x = s.end.x();
  msg.end.y = s.end.y();
  msg.material = static_cast<uint8_t>(s.material);
  msg.confidence = static_cast<float>(s.confidence);
  msg.intensity_factor = static_cast<float>(s.evidence.intensity_factor);
  msg.phong_exponent = static_cast<float>(s.evidence.phong_exponent);
  msg.reflection_fit = static_cast<float>(s.evidence.reflection_fit);
  msg.observations = static_cast<uint32_t>(s.evidence.observations);
  return msg;
}

GlobalSurface fromSurfaceMsg(const ReflectiveSurface& msg) {
  GlobalSurface s;
  s.id = msg.id;
  s.start = {msg.start.x, msg.start.y};
  s.end = {msg.end.x, msg.end.y};
  s.material = msg.material <= ReflectiveSurface::METAL ? static_cast<Material>(msg.material)
                                                        : Material::kUnknown;
  s.confidence = msg.confidence;
  s.evidence.intensity_factor = msg.intensity_factor;
  s.evidence.phong_exponent = msg.phong_exponent;
  s.evidence.reflection_fit = msg.reflection_fit;
  s.evidence.observations = static_cast<int>(msg.observations);
  return s;
}

geometry_msgs::Pose toPoseMsg(const Pose2D& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.x;
  msg.position.y = pose.y;
  msg.orientation.z = std::sin(pose.yaw / 2.0);
  msg.orientation.w = std::cos(pose.yaw / 2.0);
  return msg;
}

geometry_msgs::Pose toPoseMsg(const geometry_msgs::Transform& transform) {
  geometry_msgs::Pose pose;
  pose.position.x = transform.translation.x;
  pose.position.y = transform.translation.y;
  pose.position.z = transform.translation.z;
  pose.orientation = transform.rotation;
  return pose;
}

geometry_msgs::TransformStamped toTransformMsg(const Pose2D& pose, const ros::Time& stamp,
                                               const std::string& parent,
                                               const std::string& child) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  const geometry_msgs::Pose p = toPoseMsg(pose);
  t.transform.translation.x = p.position.x;
  t.transform.translation.y = p.position.y;
  t.transform.rotation = p.orientation;
  return t;
}

Pose2D fromPoseMsg(const geometry_msgs::Pose& pose) {
  const auto& q = pose.orientation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {pose.position.x, pose.position.y, yaw};
}

}  // namespace reflection_classifier
