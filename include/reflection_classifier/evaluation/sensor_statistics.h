// The sensor statistics the classifier's thresholds rest on, measured from a recording's scans
// alone (no truth, no poses), so that the real scanner and the emulator can be held side by
// side: how often a diffuse surface returns a beam against incidence and range, the range
// noise, the intensities, mixed pixels at depth edges and the echoes per beam. The surface
// geometry comes from local line fits through neighbouring beams' first returns. ROS-free.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "reflection_classifier/scan.h"

namespace reflection_classifier {
namespace evaluation {

// Bin edges shared by every recording, so two recordings compare bin by bin.
struct Bins {
  std::vector<double> edges;  // ascending; bin b is [edges[b], edges[b + 1])

  size_t size() const { return edges.size() - 1; }
  int find(double value) const;         // -1 outside every bin
  std::string label(size_t bin) const;  // "60-65"
  double centre(size_t bin) const { return 0.5 * (edges[bin] + edges[bin + 1]); }
};
const Bins& incidenceBins();  // deg between beam and surface normal, 5 deg wide, 0 to 90
const Bins& rangeBins();      // m, finer near by where most returns are

struct ReturnShare {
  size_t expected = 0;   // beams that cross a fitted diffuse line between returning neighbours
  size_t returned = 0;   // of them with a return on that line
  double share() const;  // NaN without expected beams
};

struct Spread {
  size_t count = 0;
  double q1 = 0.0, median = 0.0, q3 = 0.0;  // NaN without samples
};

struct RangeNoise {
  size_t count = 0;
  double std = 0.0;     // m, along the beam; NaN without samples
  double robust = 0.0;  // m, 1.4826 times the median absolute residual: blind to outliers
};

// Intensity as I = c * s^range_exponent * cos(theta)^cos_exponent, least squares in logs. The
// marginal curves mix the two laws (in a building the near walls are seen head-on, the far ones
// at an angle); the fit holds them apart.
struct IntensityLaw {
  size_t count = 0;
  double range_exponent = 0.0;  // NaN without enough spread in range and incidence
  double cos_exponent = 0.0;
};

// The measurement's tolerances, in one place so the tool and the tests document the same.
constexpr int kNeighbourBeams = 4;       // beams each side of a beam whose returns fit its line
constexpr size_t kMinNeighbourSide = 2;  // returns needed on each side
constexpr double kSeenThrough = 0.3;     // m: a return this far behind marks a surface see-through
constexpr double kDepthJump = 0.3;       // m between the two sides of a depth edge
// deg: beyond, a beam's footprint stretches over depths on the surface, which adds to the noise.
constexpr double kNoiseMaxIncidence = 60.0;
// Half width (m), along the beam, of the band around a fitted line that counts as on it, at
// range r: a few cm near by, widening with the noise far away.
inline double lineBand(double range) { return 0.04 + 0.003 * range; }
// The intensity law is fitted between these ranges (m; nearer, receivers flatten the law) and
// up to this incidence (deg; beyond, log cos runs away with a few returns).
constexpr double kLawMinRange = 1.0;
constexpr double kLawMaxRange = 10.0;
constexpr double kLawMaxIncidence = 85.0;

class SensorStatistics {
 public:
  SensorStatistics();

  void add(const EchoScan& scan);

  size_t scans() const { return scans_; }
  size_t beams() const { return beams_; }
  const std::vector<ReturnShare>& returnShareByIncidence() const { return share_by_incidence_; }
  const std::vector<ReturnShare>& returnShareByRange() const { return share_by_range_; }
  RangeNoise rangeNoise(size_t range_bin) const;
  Spread intensityByRange(size_t range_bin) const;
  Spread intensityByIncidence(size_t incidence_bin) const;
  IntensityLaw intensityLaw() const;
  size_t depthEdges() const { return depth_edges_; }
  size_t mixedPixels() const { return mixed_pixels_; }
  double mixedPixelShare() const;  // NaN without depth edges
  // Beams with 0, 1, 2 and 3 or more measured returns.
  const std::array<size_t, 4>& echoHistogram() const { return echo_histogram_; }

 private:
  struct BeamPoints;
  void addLineStatistics(const EchoScan& scan, const BeamPoints& points);
  void addDepthEdges(const EchoScan& scan, const BeamPoints& points);

  size_t scans_ = 0;
  size_t beams_ = 0;
  std::vector<ReturnShare> share_by_incidence_;
  std::vector<ReturnShare> share_by_range_;
  std::vector<std::vector<float>> noise_by_range_;  // residuals along the beam, m
  std::vector<std::vector<float>> intensity_by_range_;
  std::vector<std::vector<float>> intensity_by_incidence_;
  // Normal equations of log I = a + b log s + c log cos(theta).
  Eigen::Matrix3d law_normal_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d law_right_ = Eigen::Vector3d::Zero();
  size_t law_count_ = 0;
  size_t depth_edges_ = 0;
  size_t mixed_pixels_ = 0;
  std::array<size_t, 4> echo_histogram_{};
};

// A return that counts: measured and short of range_max, which the real recording's driver
// writes (60.0) for a beam without an echo.
bool usableReturn(const EchoScan& scan, size_t k);

}  // namespace evaluation
}  // namespace reflection_classifier
