#include "reflection_classifier/evaluation/sensor_statistics.h"

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {
namespace evaluation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Below this cosine between beam and normal a line's crossing is too uncertain to place.
constexpr double kMinCrossingCos = 1e-3;
// A depth edge's sides are extrapolated one beam; at this cosine (84 deg) that still holds.
constexpr double kMinEdgeCos = 0.1;
constexpr int kEdgeSideBeams = 3;

double quantile(std::vector<float>& values, double q) {
  if (values.empty()) return kNaN;
  const double position = q * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const double low = values[lo];
  if (lo + 1 >= values.size()) return low;
  const double high = *std::min_element(values.begin() + lo + 1, values.end());
  return low + (position - lo) * (high - low);
}

Spread spreadOf(std::vector<float> values) {
  Spread spread;
  spread.count = values.size();
  spread.q1 = quantile(values, 0.25);
  spread.median = quantile(values, 0.5);
  spread.q3 = quantile(values, 0.75);
  return spread;
}

// Whether sensor-frame point p lies on the line, measured along its beam: the range noise is
// along the beam, so this holds a surface to the same few cm at every incidence, and points on
// a line nearly along the beams (a post before a wall) are far off it.
bool onLine(const LineFit& line, const Eigen::Vector2d& p) {
  const double range = p.norm();
  const double cos_theta = line.normal.dot(p) / range;
  if (cos_theta < kMinCrossingCos) return false;
  return std::abs(line.normal.dot(p) - line.offset) <= lineBand(range) * cos_theta;
}

// Total least squares through `points` (in beam order), false unless every point lies on the
// line and the beams sweep along it in order, as they do over a surface.
bool fitTight(const std::vector<Eigen::Vector2d>& points, std::vector<int>& indices,
              LineFit& line) {
  indices.resize(points.size());
  for (size_t k = 0; k < points.size(); ++k) indices[k] = static_cast<int>(k);
  line = fitLine(points, indices);
  for (const Eigen::Vector2d& p : points)
    if (!onLine(line, p)) return false;
  int order = 0;
  for (size_t k = 1; k < points.size(); ++k) {
    const double step = line.direction.dot(points[k] - points[k - 1]);
    const int sign = step > 0.0 ? 1 : -1;
    if (step == 0.0 || (order != 0 && sign != order)) return false;
    order = sign;
  }
  return true;
}

// As fitTight, but one point off the line (a post in front, a mixed pixel) may be left out
// when the others, still at least kMinNeighbourSide on each side of the beam (`left_of`), fit.
// Each point is tried in turn: a point far off pulls a least-squares line towards itself, so
// the worst residual need not be the odd one.
bool fitNeighbours(std::vector<Eigen::Vector2d>& points, std::vector<bool>& left_of,
                   std::vector<int>& indices, LineFit& line) {
  if (fitTight(points, indices, line)) return true;
  const size_t left = std::count(left_of.begin(), left_of.end(), true);
  std::vector<Eigen::Vector2d> rest;
  for (size_t out = 0; out < points.size(); ++out) {
    const size_t rest_left = left - left_of[out];
    if (rest_left < kMinNeighbourSide || points.size() - 1 - rest_left < kMinNeighbourSide)
      continue;
    rest.clear();
    for (size_t k = 0; k < points.size(); ++k)
      if (k != out) rest.push_back(points[k]);
    if (!fitTight(rest, indices, line)) continue;
    points.swap(rest);
    left_of.erase(left_of.begin() + out);
    return true;
  }
  return false;
}

}  // namespace

int Bins::find(double value) const {
  if (!(value >= edges.front() && value < edges.back())) return -1;
  return static_cast<int>(std::upper_bound(edges.begin(), edges.end(), value) - edges.begin()) - 1;
}

std::string Bins::label(size_t bin) const {
  char text[32];
  std::snprintf(text, sizeof(text), "%g-%g", edges[bin], edges[bin + 1]);
  return text;
}

const Bins& incidenceBins() {
  static const Bins bins = [] {
    Bins b;
    for (int deg = 0; deg <= 90; deg += 5) b.edges.push_back(deg);
    return b;
  }();
  return bins;
}

const Bins& rangeBins() {
  static const Bins bins{
      {0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 15.0, 20.0, 30.0, 60.0}};
  return bins;
}

double ReturnShare::share() const {
  return expected ? static_cast<double>(returned) / expected : kNaN;
}

bool usableReturn(const EchoScan& scan, size_t k) {
  return scan.measured(k) && scan.ranges[k] < scan.range_max;
}

// The first usable return of every beam as a sensor-frame point, and whether the beam saw
// through it: diffuse surfaces do not, glass and the edges of objects do.
struct SensorStatistics::BeamPoints {
  std::vector<int> first;  // return index, -1 without one
  std::vector<Eigen::Vector2d> point;
  std::vector<Eigen::Vector2d> direction;
  std::vector<bool> seen_through;

  explicit BeamPoints(const EchoScan& scan) {
    const size_t n = scan.beams();
    first.assign(n, -1);
    point.assign(n, Eigen::Vector2d::Zero());
    direction.resize(n);
    seen_through.assign(n, false);
    for (size_t i = 0; i < n; ++i) {
      const double a = scan.angle(i);
      direction[i] = {std::cos(a), std::sin(a)};
      for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
        if (!usableReturn(scan, k)) continue;
        if (first[i] < 0 || scan.ranges[k] < scan.ranges[first[i]]) first[i] = static_cast<int>(k);
      }
      if (first[i] < 0) continue;
      const double r = scan.ranges[first[i]];
      point[i] = r * direction[i];
      for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k)
        if (usableReturn(scan, k) && scan.ranges[k] > r + kSeenThrough) seen_through[i] = true;
    }
  }
};

SensorStatistics::SensorStatistics()
    : share_by_incidence_(incidenceBins().size()),
      share_by_range_(rangeBins().size()),
      noise_by_range_(rangeBins().size()),
      intensity_by_range_(rangeBins().size()),
      intensity_by_incidence_(incidenceBins().size()) {}

void SensorStatistics::add(const EchoScan& scan) {
  if (scan.beams() == 0 || scan.offsets.back() != scan.returns() ||
      (scan.hasIntensities() && scan.intensities.size() != scan.returns()))
    return;  // not a scan fromMultiEchoScan or toEchoScan would give
  ++scans_;
  beams_ += scan.beams();
  const BeamPoints points(scan);
  for (size_t i = 0; i < scan.beams(); ++i) {
    size_t echoes = 0;
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k)
      echoes += usableReturn(scan, k);
    ++echo_histogram_[std::min<size_t>(echoes, 3)];
  }
  addLineStatistics(scan, points);
  addDepthEdges(scan, points);
}

// Every beam between neighbours whose first returns lie on one line: expected to return on
// it. Its return's offset along the beam from the line is the range noise (the line is fitted
// without it, so nothing of its own error is fitted away).
void SensorStatistics::addLineStatistics(const EchoScan& scan, const BeamPoints& beams) {
  const int n = static_cast<int>(scan.beams());
  std::vector<Eigen::Vector2d> fit_points;
  std::vector<bool> left_of;
  std::vector<int> indices;
  for (int i = 0; i < n; ++i) {
    fit_points.clear();
    left_of.clear();
    size_t left = 0;
    bool diffuse = true;
    for (int j = std::max(0, i - kNeighbourBeams); j <= std::min(n - 1, i + kNeighbourBeams); ++j) {
      if (j == i || beams.first[j] < 0) continue;  // a neighbour's drop-out is allowed
      if (beams.seen_through[j]) diffuse = false;
      fit_points.push_back(beams.point[j]);
      left_of.push_back(j < i);
      left += j < i;
    }
    if (!diffuse || left < kMinNeighbourSide || fit_points.size() - left < kMinNeighbourSide)
      continue;
    LineFit line;
    if (!fitNeighbours(fit_points, left_of, indices, line)) continue;
    const Eigen::Vector2d& d = beams.direction[i];
    const double cos_theta = line.normal.dot(d);
    if (cos_theta < kMinCrossingCos) continue;
    const double crossing = line.offset / cos_theta;
    if (crossing <= scan.range_min || crossing >= scan.range_max) continue;

    int on = -1;
    bool in_front = false;
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!usableReturn(scan, k)) continue;
      const Eigen::Vector2d p = scan.ranges[k] * d;
      if (onLine(line, p)) {
        if (on < 0 || std::abs(scan.ranges[k] - crossing) < std::abs(scan.ranges[on] - crossing))
          on = static_cast<int>(k);
      } else if (scan.ranges[k] < crossing) {
        in_front = true;
      }
    }
    if (on < 0 && in_front) continue;  // occluded: the surface had no chance to answer

    const double theta = std::acos(std::min(cos_theta, 1.0)) * 180.0 / M_PI;
    const int incidence_bin = incidenceBins().find(theta);
    const int range_bin = rangeBins().find(crossing);
    if (incidence_bin < 0 || range_bin < 0) continue;
    ++share_by_incidence_[incidence_bin].expected;
    ++share_by_range_[range_bin].expected;
    if (on < 0) continue;
    ++share_by_incidence_[incidence_bin].returned;
    ++share_by_range_[range_bin].returned;
    if (theta < kNoiseMaxIncidence) {
      // The line's own error at its centroid adds 1/n of the noise's variance.
      const double m = static_cast<double>(fit_points.size());
      noise_by_range_[range_bin].push_back(
          static_cast<float>((scan.ranges[on] - crossing) * std::sqrt(m / (m + 1.0))));
    }
    if (scan.hasIntensities()) {
      const int bin = rangeBins().find(scan.ranges[on]);
      if (bin >= 0) intensity_by_range_[bin].push_back(scan.intensities[on]);
      intensity_by_incidence_[incidence_bin].push_back(scan.intensities[on]);
      const double r = scan.ranges[on];
      if (scan.intensities[on] > 0.0f && r >= kLawMinRange && r <= kLawMaxRange &&
          theta <= kLawMaxIncidence) {
        const Eigen::Vector3d x(1.0, std::log(r), std::log(cos_theta));
        law_normal_ += x * x.transpose();
        law_right_ += x * std::log(scan.intensities[on]);
        ++law_count_;
      }
    }
  }
}

// A depth edge at beam i: the lines through the three beams on either side cross beam i more
// than kDepthJump apart. Beam i is a mixed pixel when a return of it lies between the two, and
// clean when its first return is on the nearer one (the beam beyond, on the farther surface,
// sees the same edge from the other side and is not counted again). Edges found on adjacent
// beams are one edge: a mixed pixel can make the line beside it pass as a surface.
void SensorStatistics::addDepthEdges(const EchoScan& scan, const BeamPoints& beams) {
  const int n = static_cast<int>(scan.beams());
  std::vector<Eigen::Vector2d> side(kEdgeSideBeams);
  std::vector<int> indices;
  int last_edge_beam = -10;
  bool last_mixed = false;
  const auto sideCrossing = [&](int from, const Eigen::Vector2d& d, double& crossing) {
    for (int s = 0; s < kEdgeSideBeams; ++s) {
      if (beams.first[from + s] < 0) return false;
      side[s] = beams.point[from + s];
    }
    LineFit line;
    if (!fitTight(side, indices, line)) return false;
    const double c = line.normal.dot(d);
    if (c < kMinEdgeCos) return false;
    crossing = line.offset / c;
    return true;
  };
  for (int i = kEdgeSideBeams; i + kEdgeSideBeams < n; ++i) {
    const Eigen::Vector2d& d = beams.direction[i];
    double left, right;
    if (!sideCrossing(i - kEdgeSideBeams, d, left) || !sideCrossing(i + 1, d, right)) continue;
    const double near = std::min(left, right), far = std::max(left, right);
    if (far - near <= kDepthJump) continue;
    bool mixed = false;
    for (uint32_t k = scan.offsets[i]; k < scan.offsets[i + 1]; ++k) {
      if (!usableReturn(scan, k)) continue;
      const double r = scan.ranges[k];
      if (r > near + lineBand(near) && r < far - lineBand(far)) mixed = true;
    }
    const bool clean = !mixed && beams.first[i] >= 0 &&
                       std::abs(scan.ranges[beams.first[i]] - near) <= lineBand(near);
    if (!mixed && !clean) continue;
    if (i - last_edge_beam <= 1) {
      // The same edge: it is mixed when any of its beams is.
      if (mixed && !last_mixed) ++mixed_pixels_;
      last_mixed = last_mixed || mixed;
    } else {
      ++depth_edges_;
      mixed_pixels_ += mixed;
      last_mixed = mixed;
    }
    last_edge_beam = i;
  }
}

RangeNoise SensorStatistics::rangeNoise(size_t range_bin) const {
  RangeNoise noise;
  const std::vector<float>& residuals = noise_by_range_[range_bin];
  noise.count = residuals.size();
  if (residuals.size() < 2) {
    noise.std = noise.robust = kNaN;
    return noise;
  }
  double sum = 0.0, square = 0.0;
  for (float e : residuals) sum += e;
  const double mean = sum / residuals.size();
  for (float e : residuals) square += (e - mean) * (e - mean);
  noise.std = std::sqrt(square / (residuals.size() - 1));
  std::vector<float> deviations;
  deviations.reserve(residuals.size());
  for (float e : residuals) deviations.push_back(static_cast<float>(std::abs(e - mean)));
  noise.robust = 1.4826 * quantile(deviations, 0.5);
  return noise;
}

Spread SensorStatistics::intensityByRange(size_t range_bin) const {
  return spreadOf(intensity_by_range_[range_bin]);
}

Spread SensorStatistics::intensityByIncidence(size_t incidence_bin) const {
  return spreadOf(intensity_by_incidence_[incidence_bin]);
}

IntensityLaw SensorStatistics::intensityLaw() const {
  IntensityLaw law;
  law.count = law_count_;
  law.range_exponent = law.cos_exponent = kNaN;
  // Without spread in range or incidence one exponent is not determined.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(law_normal_);
  const Eigen::Vector3d singular = svd.singularValues();
  if (law_count_ < 10 || singular(2) <= 1e-9 * singular(0)) return law;
  const Eigen::Vector3d solution = law_normal_.ldlt().solve(law_right_);
  law.range_exponent = solution(1);
  law.cos_exponent = solution(2);
  return law;
}

double SensorStatistics::mixedPixelShare() const {
  return depth_edges_ ? static_cast<double>(mixed_pixels_) / depth_edges_ : kNaN;
}

}  // namespace evaluation
}  // namespace reflection_classifier
