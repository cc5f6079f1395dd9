#include "reflection_classifier/surface_geometry.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace reflection_classifier {

LineFit fitLine(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& indices) {
  LineFit fit;
  for (int i : indices) fit.centroid += points[i];
  fit.centroid /= static_cast<double>(indices.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int i : indices) {
    const Eigen::Vector2d d = points[i] - fit.centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  fit.direction = solver.eigenvectors().col(1);
  fit.normal = solver.eigenvectors().col(0);
  if (fit.normal.dot(fit.centroid) < 0) fit.normal = -fit.normal;
  fit.offset = fit.normal.dot(fit.centroid);
  return fit;
}

void segmentEnds(const LineFit& line, const std::vector<Eigen::Vector2d>& points,
                 const std::vector<int>& indices, Eigen::Vector2d& start, Eigen::Vector2d& end) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i : indices) {
    const double s = line.direction.dot(points[i] - line.centroid);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  start = line.centroid + lo * line.direction;
  end = line.centroid + hi * line.direction;
}

bool beamAnglesUsable(double angle_min, double angle_increment) {
  constexpr double kMaxAngle = 8.0 * M_PI;
  constexpr double kMinIncrement = 1e-7;
  return std::isfinite(angle_min) && std::isfinite(angle_increment) &&
         std::abs(angle_min) <= kMaxAngle && std::abs(angle_increment) >= kMinIncrement;
}

bool beamSector(double angle_min, double angle_increment, size_t beams, const Eigen::Vector2d& a,
                const Eigen::Vector2d& b, int64_t& begin, int64_t& end) {
  if (beams == 0 || !beamAnglesUsable(angle_min, angle_increment)) return false;
  const double step = std::abs(angle_increment);
  double lo = std::atan2(a.y(), a.x()), hi = std::atan2(b.y(), b.x());
  if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo > M_PI) return false;
  double first = (lo - 0.5 * step - angle_min) / angle_increment;
  double last = (hi + 0.5 * step - angle_min) / angle_increment;
  if (first > last) std::swap(first, last);
  const double top = static_cast<double>(beams) - 1.0;
  if (last < 0.0 || first > top) return false;
  begin = static_cast<int64_t>(std::ceil(std::max(first, 0.0)));
  end = static_cast<int64_t>(std::floor(std::min(last, top)));
  return begin <= end;
}

}  // namespace reflection_classifier
