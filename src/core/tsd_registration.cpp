#include "reflection_classifier/tsd_registration.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

namespace reflection_classifier {

RegistrationResult registerScan(const TsdGrid& grid, const RangeScan& scan,
                                const Pose2D& prediction, const RegistrationOptions& o,
                                double give_up_rms) {
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < scan.ranges.size() && i < scan.angles.size(); ++i) {
    const float r = scan.ranges[i];
    if (std::isfinite(r) && r > 0.05f && r <= grid.options().max_range)
      points.emplace_back(r * std::cos(scan.angles[i]), r * std::sin(scan.angles[i]));
  }
  RegistrationResult result;
  result.pose = prediction;
  if (points.size() < 10) return result;
  Eigen::Vector3d xi(prediction.x, prediction.y, prediction.yaw);
  const double band = grid.options().truncation_cells * grid.options().cell_size;
  size_t valid = 0;
  double sq = 0.0;
  bool gave_up = false;
  for (int stride : {4, 2, 1}) {
    for (int iteration = 0; iteration < o.iterations; ++iteration) {
      Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      const double c = std::cos(xi.z()), s = std::sin(xi.z());
      valid = 0;
      sq = 0.0;
      for (size_t i = 0; i < points.size(); i += stride) {
        const Eigen::Vector2d& p = points[i];
        const Eigen::Vector2d q(xi.x() + c * p.x() - s * p.y(), xi.y() + s * p.x() + c * p.y());
        double d;
        Eigen::Vector2d grad;
        if (!grid.distanceAt(q, d, &grad) || std::abs(d) >= 0.95 * band) continue;
        ++valid;
        sq += d * d;
        const Eigen::Vector3d j(
            grad.x(), grad.y(),
            grad.x() * (-s * p.x() - c * p.y()) + grad.y() * (c * p.x() - s * p.y()));
        const double w = std::abs(d) <= o.huber ? 1.0 : o.huber / std::abs(d);
        h += w * j * j.transpose();
        g += w * j * d;
      }
      ++result.iterations;
      if (valid < 10) break;
      // The pull toward the prediction, only along directions the scan constrains poorly
      // (less than a tenth of the best one): along a corridor, not across it, and not at all
      // in a room, where the scan alone recovers large offsets.
      const double prior = o.prediction_weight / stride;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> directions(h);
      const Eigen::Vector3d& strength = directions.eigenvalues();
      Eigen::Matrix3d pull = Eigen::Matrix3d::Zero();
      for (int d = 0; d < 3; ++d) {
        if (strength(d) < 0.1 * strength(2))
          pull += prior * directions.eigenvectors().col(d) *
                  directions.eigenvectors().col(d).transpose();
      }
      const Eigen::Vector3d offset(xi.x() - prediction.x, xi.y() - prediction.y,
                                   normalizeAngle(xi.z() - prediction.yaw));
      h += pull;
      g += pull * offset;
      const Eigen::Vector3d delta = -(h + 1e-6 * Eigen::Matrix3d::Identity()).ldlt().solve(g);
      xi += delta;
      if (delta.head<2>().norm() < 1e-5 && std::abs(delta.z()) < 1e-6) break;
    }
    gave_up = stride == 4 && valid > 0 && std::sqrt(sq / valid) > give_up_rms;
    if (gave_up) break;
  }
  const size_t considered = points.size();
  result.pose = {xi.x(), xi.y(), normalizeAngle(xi.z())};
  result.inlier_share = static_cast<double>(valid) / considered;
  result.rms = valid ? std::sqrt(sq / valid) : std::numeric_limits<double>::infinity();
  const double jump = std::hypot(result.pose.x - prediction.x, result.pose.y - prediction.y);
  const double turn = std::abs(normalizeAngle(result.pose.yaw - prediction.yaw));
  result.accepted = !gave_up && result.inlier_share >= o.min_inlier_share &&
                    result.rms <= o.max_rms && jump <= o.max_jump && turn <= o.max_turn;
  return result;
}

}  // namespace reflection_classifier
