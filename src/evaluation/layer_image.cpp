#include "reflection_classifier/evaluation/layer_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

// Colours of the layers, as in the rviz config (BGR).
cv::Scalar labelColour(uint8_t label) {
  switch (label) {
    case kValid:
      return {150, 150, 150};
    case kNoise:
      return {60, 60, 60};
    case kReflective:
    case kMirror:
      return {255, 0, 0};
    case kAffected:
    case kMirrorAffected:
      return {0, 0, 255};
    case kTransparent:
      return {255, 255, 0};
    case kTransparentAffected:
      return {0, 200, 0};
  }
  return {255, 255, 255};
}

cv::Scalar materialColour(Material material) {
  switch (material) {
    case Material::kMirror:
      return {200, 0, 0};
    case Material::kGlass:
      return {200, 200, 0};
    case Material::kMetal:
      return {0, 140, 255};
    case Material::kUnknown:
      break;
  }
  return {255, 0, 255};
}

cv::Scalar segmentColour(const emulator::Segment& segment) {
  switch (segment.material.kind) {
    case emulator::MaterialKind::kMirror:
      return materialColour(Material::kMirror);
    case emulator::MaterialKind::kTransparent:
      return materialColour(Material::kGlass);
    case emulator::MaterialKind::kMetal:
      return materialColour(Material::kMetal);
    case emulator::MaterialKind::kDiffuse:
      break;
  }
  return {0, 0, 0};
}

}  // namespace

void appendLabelledPoints(const EchoScan& scan, const std::vector<uint8_t>& labels,
                          const Pose2D& sensor_pose, std::vector<LabelledPoint>& points) {
  for (size_t i = 0; i < scan.beams(); ++i) {
    const double a = scan.angle(i);
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!scan.measured(k)) continue;
      const double r = scan.ranges[k];
      const Eigen::Vector2d p = sensor_pose.apply({r * std::cos(a), r * std::sin(a)});
      points.push_back({p.x(), p.y(), k < labels.size() ? labels[k] : uint8_t{kValid}});
    }
  }
}

bool writeLayerImage(const std::vector<LabelledPoint>& points, double resolution,
                     const std::string& path, const LayerImageOverlay& overlay) {
  if (points.empty() || !(resolution > 0.0)) return false;
  double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
  const auto extend = [&](double x, double y) {
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  };
  for (const auto& p : points) extend(p.x, p.y);
  if (overlay.world)
    for (const auto& s : overlay.world->segments)
      extend(s.from.x(), s.from.y()), extend(s.to.x(), s.to.y());
  // Phantoms can lie tens of metres out; a picture beyond 8000 pixels helps nobody.
  resolution = std::max(resolution, std::max(max_x - min_x, max_y - min_y) / 8000.0);
  const int width = static_cast<int>((max_x - min_x) / resolution) + 21;
  const int height = static_cast<int>((max_y - min_y) / resolution) + 21;
  const auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - min_x) / resolution) + 10,
                     height - 11 - static_cast<int>((y - min_y) / resolution));
  };
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  if (overlay.world)
    for (const auto& s : overlay.world->segments)
      cv::line(image, pixel(s.from.x(), s.from.y()), pixel(s.to.x(), s.to.y()), segmentColour(s), 1,
               cv::LINE_AA);
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& p : points) {
      if ((p.label == kValid || p.label == kNoise) != (pass == 0)) continue;
      cv::circle(image, pixel(p.x, p.y), 1, labelColour(p.label), cv::FILLED);
    }
  }
  if (overlay.found)
    for (const GlobalSurface& s : *overlay.found) {
      const cv::Point a = pixel(s.start.x(), s.start.y()), b = pixel(s.end.x(), s.end.y());
      cv::line(image, a, b, materialColour(s.material), 3, cv::LINE_AA);
      cv::circle(image, a, 4, {0, 0, 0}, 1, cv::LINE_AA);
      cv::circle(image, b, 4, {0, 0, 0}, 1, cv::LINE_AA);
    }
  return cv::imwrite(path, image);
}

}  // namespace evaluation
}  // namespace reflection_classifier
