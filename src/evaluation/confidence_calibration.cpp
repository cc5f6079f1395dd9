#include "reflection_classifier/evaluation/confidence_calibration.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace reflection_classifier {
namespace evaluation {

ConfidenceCalibration::ConfidenceCalibration() {
  for (int b = 0; b < 4; ++b) bands_.push_back({0.25 * b, 0.25 * (b + 1), {}});
}

void ConfidenceCalibration::add(const SurfaceScore& score,
                                const std::vector<GlobalSurface>& reported) {
  for (const SurfaceOutcome& outcome : score.real) {
    if (outcome.report < 0 || static_cast<size_t>(outcome.report) >= reported.size()) continue;
    const double confidence = reported[outcome.report].confidence;
    for (size_t b = 0; b < bands_.size(); ++b) {
      const bool last = b + 1 == bands_.size();
      if (confidence >= bands_[b].from && (confidence < bands_[b].to || last)) {
        bands_[b].typed_right.add(outcome.material == outcome.truth);
        break;
      }
    }
  }
}

bool ConfidenceCalibration::writeImage(const std::string& path) const {
  const int width = 460, height = 320, left = 50, bottom = 270, plot = 220;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto put = [&](const std::string& text, int x, int y) {
    cv::putText(image, text, {x, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  };
  const int band_width = (width - left - 20) / static_cast<int>(bands_.size());
  cv::line(image, {left, bottom},
           {left + band_width * static_cast<int>(bands_.size()), bottom - plot}, {180, 180, 180}, 1,
           cv::LINE_AA);
  for (size_t b = 0; b < bands_.size(); ++b) {
    const ConfidenceBand& band = bands_[b];
    const int x = left + band_width * static_cast<int>(b);
    char text[64];
    std::snprintf(text, sizeof(text), "%.2f-%.2f", band.from, band.to);
    put(text, x + 8, bottom + 18);
    std::snprintf(text, sizeof(text), "n = %zu", band.typed_right.total);
    put(text, x + 8, bottom + 36);
    if (band.typed_right.total == 0) continue;
    const double share = band.typed_right.value();
    const int top = bottom - static_cast<int>(plot * share);
    cv::rectangle(image, {x + 10, top}, {x + band_width - 10, bottom}, {200, 140, 60}, cv::FILLED);
    std::snprintf(text, sizeof(text), "%.0f %%", 100.0 * share);
    put(text, x + 14, top - 6);
  }
  put("share typed right per confidence band (grey: calibrated)", left, 20);
  return cv::imwrite(path, image);
}

}  // namespace evaluation
}  // namespace reflection_classifier
