// Pictures of classified returns: each return a dot in its layer's colour (the rviz config's),
// the ordinary returns under the reflective layers, optionally the world's segments and the
// surfaces found drawn over them. The demo and the scene evaluation write these. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {
namespace evaluation {

struct LabelledPoint {
  double x, y;
  uint8_t label;
};

// The measured returns of `scan` seen from `sensor_pose`, with `labels` (one per return; a
// shorter list leaves the rest VALID).
void appendLabelledPoints(const EchoScan& scan, const std::vector<uint8_t>& labels,
                          const Pose2D& sensor_pose, std::vector<LabelledPoint>& points);

struct LayerImageOverlay {
  const emulator::World* world = nullptr;  // true segments, thin, in their material's colour
  const std::vector<GlobalSurface>* found =
      nullptr;  // surfaces found, thick, with their ends marked
};

// Writes the PNG at `resolution` m a pixel; false when there is nothing to draw or the file
// cannot be written.
bool writeLayerImage(const std::vector<LabelledPoint>& points, double resolution,
                     const std::string& path, const LayerImageOverlay& overlay = {});

}  // namespace evaluation
}  // namespace reflection_classifier
