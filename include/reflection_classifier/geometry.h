// Planar poses and angles, shared by the core, the emulator and the glue.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace reflection_classifier {

inline double normalizeAngle(double angle) { return std::remainder(angle, 2.0 * M_PI); }

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Eigen::Vector2d translation() const { return {x, y}; }
  // This pose applied to a point given in its own frame.
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
  // this * other: `other` expressed in this pose's frame.
  Pose2D compose(const Pose2D& other) const {
    const Eigen::Vector2d t = apply(other.translation());
    return {t.x(), t.y(), normalizeAngle(yaw + other.yaw)};
  }
  Pose2D inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, normalizeAngle(-yaw)};
  }
};

// A pose with its cosine and sine taken once, for the points of a whole scan: Pose2D::apply
// takes them per point, and a classification run applies 10 000 poses to millions of points.
struct PoseTransform {
  explicit PoseTransform(const Pose2D& pose)
      : x(pose.x), y(pose.y), c(std::cos(pose.yaw)), s(std::sin(pose.yaw)) {}
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const {
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
  // A direction, turned only.
  Eigen::Vector2d rotate(const Eigen::Vector2d& d) const {
    return {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
  }
  double x, y, c, s;
};

inline Eigen::Vector2d Pose2D::apply(const Eigen::Vector2d& p) const {
  return PoseTransform(*this).apply(p);
}

}  // namespace reflection_classifier
