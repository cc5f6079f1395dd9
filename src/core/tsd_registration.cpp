#include "reflection_classifier/tsd_registration.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

namespace reflection_classifier {

namespace {

// A scan fixes the position when its weakest direction has at least this share of the
// strongest's information: a room. With a tenth, stretches of corridor counted too, and the
// odometry calibration learnt the fits' own slide there (0.6 to 1 % of scale against a perfect
// odometry, development seed 72).
constexpr double kRoomShare = 0.4;

// Whether the scan's information `h` fixes the position. The position's information is taken
// with the yaw left free (the Schur complement): the yaw's, in m^2 of lever, dwarfs it and is
// not comparable.
bool positionConstrained(const Eigen::Matrix3d& h) {
  if (!(h(2, 2) > 0.0)) return false;
  const Eigen::Matrix2d position =
      h.topLeftCorner<2, 2>() - h.topRightCorner<2, 1>() * h.bottomLeftCorner<1, 2>() / h(2, 2);
  const Eigen::Vector2d strength =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(position).eigenvalues();
  return strength(0) >= kRoomShare * strength(1);
}

}  // namespace

RegistrationResult registerScan(const TsdGrid& grid, const RangeScan& scan,
                                const Pose2D& prediction, const RegistrationOptions& o,
                                double give_up_rms) {
  // The beams' cosines and sines, kept per thread for the scan geometry of the last call: a
  // sensor's scans share theirs, and a scan in a turn is fitted twice.
  thread_local std::vector<float> angles, cosines, sines;
  if (angles != scan.angles) {
    angles = scan.angles;
    cosines.resize(angles.size());
    sines.resize(angles.size());
    for (size_t i = 0; i < angles.size(); ++i) {
      cosines[i] = std::cos(angles[i]);
      sines[i] = std::sin(angles[i]);
    }
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  for (size_t i = 0; i < scan.ranges.size() && i < angles.size(); ++i) {
    const float r = scan.ranges[i];
    if (std::isfinite(r) && r > 0.05f && r <= grid.options().max_range)
      points.emplace_back(r * cosines[i], r * sines[i]);
  }
  RegistrationResult result;
  result.pose = prediction;
  if (points.size() < 10) return result;
  Eigen::Vector3d xi(prediction.x, prediction.y, prediction.yaw);
  const double band = grid.options().truncation_cells * grid.options().cell_size;
  size_t valid = 0;
  double sq = 0.0;
  bool gave_up = false;
  Eigen::Matrix3d scan_information = Eigen::Matrix3d::Zero();
  Eigen::Vector3d pulled = Eigen::Vector3d::Zero();  // the prior's share of the last gradient
  // A level's points placed at the current pose, and the field there.
  std::vector<Eigen::Vector2d> placed, gradients;
  std::vector<double> distances;
  std::vector<uint8_t> in_field;
  placed.reserve(points.size());
  for (int stride : {4, 2, 1}) {
    for (int iteration = 0; iteration < o.iterations; ++iteration) {
      // The normal equations' sums in plain arrays, which the compiler keeps in registers: an
      // Eigen matrix summed point by point stayed on the stack, stored and reloaded at every
      // point (half of this function's profile). Each entry is summed as (w j_r) j_c, as the
      // matrix form did, so the fit is the same bit for bit.
      double hs[3][3] = {}, gs[3] = {};
      const double c = std::cos(xi.z()), s = std::sin(xi.z());
      valid = 0;
      sq = 0.0;
      placed.clear();
      for (size_t i = 0; i < points.size(); i += stride) {
        const Eigen::Vector2d& p = points[i];
        placed.emplace_back(xi.x() + c * p.x() - s * p.y(), xi.y() + s * p.x() + c * p.y());
      }
      grid.distancesAt(placed, distances, gradients, in_field);
      for (size_t i = 0, k = 0; i < points.size(); i += stride, ++k) {
        const Eigen::Vector2d& p = points[i];
        const double d = distances[k];
        const Eigen::Vector2d& grad = gradients[k];
        if (!in_field[k] || std::abs(d) >= 0.95 * band) continue;
        ++valid;
        sq += d * d;
        const double j[3] = {
            grad.x(), grad.y(),
            grad.x() * (-s * p.x() - c * p.y()) + grad.y() * (c * p.x() - s * p.y())};
        const double w = std::abs(d) <= o.huber ? 1.0 : o.huber / std::abs(d);
        for (int r = 0; r < 3; ++r) {
          const double wj = w * j[r];
          for (int col = 0; col < 3; ++col) hs[r][col] += wj * j[col];
          gs[r] += wj * d;
        }
      }
      Eigen::Matrix3d h;
      h << hs[0][0], hs[0][1], hs[0][2], hs[1][0], hs[1][1], hs[1][2], hs[2][0], hs[2][1], hs[2][2];
      Eigen::Vector3d g(gs[0], gs[1], gs[2]);
      ++result.iterations;
      if (valid < 10) break;
      // The pull toward the prediction: the odometry's information against the scan's.
      const Eigen::Vector3d pull =
          Eigen::Vector3d(o.prediction_weight_position, o.prediction_weight_position,
                          o.prediction_weight_yaw) /
          stride;
      const Eigen::Vector3d offset(xi.x() - prediction.x, xi.y() - prediction.y,
                                   normalizeAngle(xi.z() - prediction.yaw));
      scan_information = h;
      pulled = pull.cwiseProduct(offset);
      h.diagonal() += pull;
      g += pulled;
      const Eigen::Vector3d delta = -(h + 1e-6 * Eigen::Matrix3d::Identity()).ldlt().solve(g);
      xi += delta;
      if (delta.head<2>().norm() < 1e-5 && std::abs(delta.z()) < 1e-6) break;
    }
    gave_up = stride == 4 && valid > 0 && std::sqrt(sq / valid) > give_up_rms;
    if (gave_up) break;
  }
  const size_t considered = points.size();
  result.pose = {xi.x(), xi.y(), normalizeAngle(xi.z())};
  // At the fit's minimum the scan's gradient balances the pull; a step on the scan's own
  // information undoes the pull.
  result.constrained = positionConstrained(scan_information);
  const Eigen::Vector3d scan_only =
      xi + (scan_information + 1e-6 * Eigen::Matrix3d::Identity()).ldlt().solve(pulled);
  result.scan_pose = {scan_only.x(), scan_only.y(), normalizeAngle(scan_only.z())};
  result.scan_yaw = normalizeAngle(
      xi.z() + (scan_information(2, 2) > 0.0 ? pulled.z() / scan_information(2, 2) : 0.0));
  result.inlier_share = static_cast<double>(valid) / considered;
  result.rms = valid ? std::sqrt(sq / valid) : std::numeric_limits<double>::infinity();
  const double jump = std::hypot(result.pose.x - prediction.x, result.pose.y - prediction.y);
  const double turn = std::abs(normalizeAngle(result.pose.yaw - prediction.yaw));
  result.accepted = !gave_up && result.inlier_share >= o.min_inlier_share &&
                    result.rms <= o.max_rms && jump <= o.max_jump && turn <= o.max_turn;
  return result;
}

}  // namespace reflection_classifier
