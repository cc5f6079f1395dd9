// A reflective surface in the fixed frame, as the classification runs find and type it.
// ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reflection_classifier/material.h"

namespace reflection_classifier {

struct GlobalSurface {
  uint32_t id = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  Material material = Material::kUnknown;
  double confidence = 0.0;
  MaterialEvidence evidence;
  // Glass: the angle to its plane (rad) within which it reflects, as a run measured it
  // (reflectionAngleOf); 0 where no run did, and glass_reflection_angle stands.
  double reflection_angle = 0.0;

  Eigen::Vector2d direction() const { return (end - start).normalized(); }
  Eigen::Vector2d normal() const { return {-direction().y(), direction().x()}; }
  double length() const { return (end - start).norm(); }
  // Mirror image of a point across the surface line.
  Eigen::Vector2d reflect(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d n = normal();
    return p - 2.0 * n.dot(p - start) * n;
  }
};

// Whether p lies on the surface: within `band` of its line and between its ends.
bool onSurface(const Eigen::Vector2d& p, const GlobalSurface& surface, double band);
// Whether p lies on one of the surfaces.
bool onASurface(const Eigen::Vector2d& p, const std::vector<GlobalSurface>& surfaces, double band);

// Whether the straight beam from `sensor` to `point` passes through one of the surfaces more
// than `band` before reaching the point.
bool behindASurface(const Eigen::Vector2d& point, const Eigen::Vector2d& sensor,
                    const std::vector<GlobalSurface>& surfaces, double band);

}  // namespace reflection_classifier
