#include "reflection_classifier/intensity_noise.h"

#include <algorithm>
#include <cmath>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {

namespace {

constexpr double kContinuous = 0.05;  // m between the two ranges
constexpr size_t kMinPairs = 100;
// The median of |x - y| for x, y unit Gaussians: sqrt(2) times 0.6745.
constexpr double kMedianOfTwo = 0.9539;

}  // namespace

double intensityNoise(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                      const std::vector<std::vector<uint8_t>>& labels, size_t max_scans) {
  std::vector<double> differences;
  const size_t step = std::max<size_t>(1, scans.size() / std::max<size_t>(1, max_scans));
  for (size_t i = 0; i < scans.size() && i < labels.size(); i += step) {
    const StoredScan& scan = *scans[i];
    if (labels[i].size() != scan.returns()) continue;
    // The single VALID return of a beam, or -1.
    const auto single = [&](size_t beam, uint32_t first) {
      return scan.echoes(beam) == 1 && scan.measured(first) && labels[i][first] == kValid &&
                     scan.intensity[first] > 0
                 ? static_cast<int64_t>(first)
                 : int64_t{-1};
    };
    uint32_t first = 0;
    int64_t previous = -1;
    for (size_t b = 0; b < scan.beams(); ++b) {
      const int64_t k = single(b, first);
      if (k >= 0 && previous >= 0 &&
          std::abs(scan.range(static_cast<size_t>(k)) - scan.range(static_cast<size_t>(previous))) <
              kContinuous)
        differences.push_back(std::abs(std::log(static_cast<double>(scan.intensity[k])) -
                                       std::log(static_cast<double>(scan.intensity[previous]))));
      previous = k;
      first += scan.echoes(b);
    }
  }
  if (differences.size() < kMinPairs) return 0.0;
  const auto middle = differences.begin() + static_cast<std::ptrdiff_t>(differences.size() / 2);
  std::nth_element(differences.begin(), middle, differences.end());
  return *middle / kMedianOfTwo;
}

}  // namespace reflection_classifier
