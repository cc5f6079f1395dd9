// Test helper: a global surface from its two ends and its material, the rest at the defaults.
#pragma once

#include <Eigen/Core>

#include "reflection_classifier/global_surface.h"

namespace reflection_classifier {
namespace testing {

inline GlobalSurface along(const Eigen::Vector2d& start, const Eigen::Vector2d& end,
                           Material material = Material::kUnknown) {
  GlobalSurface s;
  s.start = start;
  s.end = end;
  s.material = material;
  return s;
}

}  // namespace testing
}  // namespace reflection_classifier
