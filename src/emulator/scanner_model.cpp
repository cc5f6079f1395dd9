#include "reflection_classifier/emulator/scanner_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reflection_classifier/labels.h"

namespace reflection_classifier {
namespace emulator {

namespace {

// Intensity scale: a diffuse wall (k = 1) seen head-on from 1 m reads about 8000.
constexpr double kReferenceIntensity = 8000.0;
// The receiver flattens the 1/s^2 law below about 0.7 m and saturates near 22 000.
constexpr double kNearFlatRange = 0.7;
constexpr double kSaturation = 21500.0;
constexpr double kDetectionThreshold = 30.0;
// With grazing_returns a diffuse surface is seen while k cos(theta) / s^2, in the intensity's
// units, reaches this: a head-on white wall out to the UTM-30LX-EW's 60 m.
constexpr double kGrazingDetectionPower = 2.0;
// A specular surface answers on its own only while its cos^n lobe is this strong.
constexpr double kSpecularThreshold = 400.0;
// Two returns closer than this along one beam merge into one pulse.
constexpr double kPulseSeparation = 0.05;
constexpr int kMaxEchoes = 3;
constexpr int kMaxBounces = 3;
// Half the beam footprint: rays at this offset decide whether a beam straddles an edge.
constexpr double kBeamHalfWidth = 0.1 * M_PI / 180.0;
constexpr double kEdgeJump = 0.1;
constexpr double kTurnRate = 0.6;  // rad/s when turning in place between legs

}  // namespace

std::vector<ScannerModel::Piece> ScannerModel::buildPieces(const Trajectory& trajectory) {
  std::vector<Piece> pieces;
  const auto& w = trajectory.waypoints;
  std::vector<size_t> order;
  for (size_t i = 0; i < w.size(); ++i) order.push_back(i);
  if (trajectory.loop && w.size() > 1) order.push_back(0);

  const auto legHeading = [&](size_t a, size_t b) {
    const Eigen::Vector2d d = w[b].position - w[a].position;
    return std::atan2(d.y(), d.x());
  };
  double yaw = w[0].has_yaw ? w[0].yaw : (w.size() > 1 ? legHeading(0, 1) : 0.0);
  const double initial_yaw = yaw;
  const auto turnTo = [&](const Eigen::Vector2d& at, double target) {
    const double delta = normalizeAngle(target - yaw);
    if (std::abs(delta) > 1e-6)
      pieces.push_back({at, at, yaw, yaw + delta, std::abs(delta) / kTurnRate});
    yaw = normalizeAngle(target);
  };
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    const Waypoint& a = w[order[k]];
    const Waypoint& b = w[order[k + 1]];
    const double length = (b.position - a.position).norm();
    if (length > 1e-6) {
      turnTo(a.position, legHeading(order[k], order[k + 1]));
      pieces.push_back({a.position, b.position, yaw, yaw, length / trajectory.speed});
    }
    if (b.has_yaw) turnTo(b.position, b.yaw);
  }
  if (trajectory.loop) turnTo(w[0].position, initial_yaw);
  if (pieces.empty()) pieces.push_back({w[0].position, w[0].position, yaw, yaw, 1.0});
  return pieces;
}

struct ScannerModel::Hit {
  double t;
  int segment;
  Eigen::Vector2d point;
  Eigen::Vector2d normal;  // facing the incoming ray
  double cos_theta;
};

ScannerModel::ScannerModel(World world, uint32_t seed, scip::DeviceParameters spec)
    : world_(std::move(world)), seed_(seed), spec_(spec) {
  pieces_ = buildPieces(world_.trajectory);
  double time = 0.0;
  for (const Piece& piece : pieces_) {
    leg_start_time_.push_back(time);
    time += piece.duration;
  }
  cycle_time_ = time;
}

Pose2D ScannerModel::basePoseAt(double time) const {
  if (world_.trajectory.loop) {
    time = std::fmod(std::max(time, 0.0), cycle_time_);
  } else {
    time = std::clamp(time, 0.0, cycle_time_);
  }
  size_t i = std::upper_bound(leg_start_time_.begin(), leg_start_time_.end(), time) -
             leg_start_time_.begin();
  i = i == 0 ? 0 : i - 1;
  const Piece& piece = pieces_[i];
  const double alpha = std::clamp((time - leg_start_time_[i]) / piece.duration, 0.0, 1.0);
  const Eigen::Vector2d p = piece.from + alpha * (piece.to - piece.from);
  return {p.x(), p.y(), normalizeAngle(piece.yaw_from + alpha * (piece.yaw_to - piece.yaw_from))};
}

Pose2D ScannerModel::sensorPoseOf(const Pose2D& base_pose) const {
  return base_pose.compose({world_.sensor.x, world_.sensor.y, world_.sensor.yaw});
}

double ScannerModel::diffuseIntensity(double reflectance, double exponent, double cos_theta,
                                      double range) const {
  const double s = std::max(range, kNearFlatRange);
  return kReferenceIntensity * reflectance * std::pow(std::max(cos_theta, 0.0), exponent) / (s * s);
}

bool ScannerModel::firstHit(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                            int skip, Hit& hit) const {
  hit.t = std::numeric_limits<double>::infinity();
  hit.segment = -1;
  for (size_t i = 0; i < world_.segments.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    const Segment& seg = world_.segments[i];
    const Eigen::Vector2d e = seg.to - seg.from;
    const double denom = direction.x() * e.y() - direction.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Eigen::Vector2d w = seg.from - origin;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
    const double u = (w.x() * direction.y() - w.y() * direction.x()) / denom;
    if (t > 1e-6 && u >= 0.0 && u <= 1.0 && t < hit.t) {
      hit.t = t;
      hit.segment = static_cast<int>(i);
    }
  }
  if (hit.segment < 0) return false;
  const Segment& seg = world_.segments[hit.segment];
  const Eigen::Vector2d e = (seg.to - seg.from).normalized();
  hit.normal = {-e.y(), e.x()};
  if (hit.normal.dot(direction) > 0) hit.normal = -hit.normal;
  hit.cos_theta = -hit.normal.dot(direction);
  hit.point = origin + hit.t * direction;
  return true;
}

void ScannerModel::trace(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                         double path, double energy, uint8_t inherited, int responsible, int skip,
                         int depth, std::mt19937& rng, std::vector<Candidate>& out) const {
  Hit hit;
  if (depth > kMaxBounces || !firstHit(origin, direction, skip, hit)) return;
  const double s = path + hit.t;
  if (s * 1000.0 > spec_.max_range_mm) return;
  const MaterialPhysics& m = world_.segments[hit.segment].material;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // The first reflective surface along the beam is the one its later returns are blamed on.
  const int surface =
      responsible >= 0 || m.kind == MaterialKind::kDiffuse ? responsible : hit.segment;

  const auto reflect = [&](uint8_t surface_label, bool erratic_surface) {
    const Eigen::Vector2d mirrored = direction - 2.0 * direction.dot(hit.normal) * hit.normal;
    std::vector<Candidate> behind;
    trace(hit.point, mirrored, s, energy * m.pass_on, kMirrorAffected, surface, hit.segment,
          depth + 1, rng, behind);
    if (uniform(rng) < m.surface_return_probability) {
      double intensity;
      if (m.kind == MaterialKind::kMirror && !behind.empty()) {
        std::lognormal_distribution<double> mix(0.0, 0.25);
        intensity = behind.front().intensity * m.surface_return_factor * mix(rng);
      } else if (erratic_surface) {
        intensity = energy * diffuseIntensity(m.surface_return_factor, 0.0, 1.0, s) *
                    (0.2 + 1.6 * uniform(rng));
      } else {
        intensity = energy * diffuseIntensity(m.surface_return_factor, 1.0, hit.cos_theta, s);
      }
      out.push_back({s, intensity, surface_label, surface, intensity});
    }
    out.insert(out.end(), behind.begin(), behind.end());
  };

  switch (m.kind) {
    case MaterialKind::kDiffuse: {
      // The paper's cos^n describes the intensity a wall reports; with grazing_returns the
      // received power, falling as cos, decides whether it is seen at all.
      const double reported =
          energy * diffuseIntensity(m.reflectance, m.phong_exponent, hit.cos_theta, s);
      out.push_back({s, reported, inherited, surface,
                     world_.scanner.grazing_returns
                         ? energy * diffuseIntensity(m.reflectance, 1.0, hit.cos_theta, s) *
                               (kDetectionThreshold / kGrazingDetectionPower)
                         : reported});
      return;
    }
    case MaterialKind::kMetal:
    case MaterialKind::kMirror: {
      const uint8_t surface_label = inherited == kValid ? uint8_t{kMirror} : inherited;
      const double specular =
          energy * diffuseIntensity(m.reflectance, m.phong_exponent, hit.cos_theta, s);
      if (specular >= kSpecularThreshold) {
        out.push_back({s, specular, surface_label, surface, specular});
        return;
      }
      reflect(surface_label, false);
      return;
    }
    case MaterialKind::kTransparent: {
      const uint8_t surface_label = inherited == kValid ? uint8_t{kTransparent} : inherited;
      const double theta_deg = std::acos(std::clamp(hit.cos_theta, -1.0, 1.0)) * 180.0 / M_PI;
      if (theta_deg > m.grazing_angle_deg) {
        reflect(surface_label, true);
        return;
      }
      if (uniform(rng) < m.surface_return_probability) {
        const double intensity =
            energy * diffuseIntensity(m.reflectance, 0.0, 1.0, s) * (0.2 + 1.6 * uniform(rng));
        out.push_back({s, intensity, surface_label, surface, intensity});
      }
      const uint8_t through =
          inherited == kMirrorAffected ? uint8_t{kMirrorAffected} : uint8_t{kTransparentAffected};
      trace(hit.point, direction, s, energy * m.pass_on, through, surface, hit.segment, depth + 1,
            rng, out);
      return;
    }
  }
}

void ScannerModel::scan(uint64_t index, SimulatedScan& out) const {
  const double time = index * spec_.scanPeriod();
  out.base_pose = basePoseAt(time);
  scanFrom(sensorPoseOf(out.base_pose), index, out);
  out.index = index;
  out.time = time;
}

void ScannerModel::scanFrom(const Pose2D& sensor_pose, uint64_t noise_seed,
                            SimulatedScan& out) const {
  std::seed_seq seq{seed_, static_cast<uint32_t>(noise_seed),
                    static_cast<uint32_t>(noise_seed >> 32)};
  std::mt19937 rng(seq);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  out.sensor_pose = sensor_pose;
  scip::EchoRecord& record = out.record;
  record.clear();
  out.labels.clear();
  out.surfaces.clear();
  record.timestamp_ms = 0;
  const Eigen::Vector2d origin = sensor_pose.translation();
  std::vector<Candidate> candidates;
  for (int step = spec_.min_step; step <= spec_.max_step; ++step) {
    record.offsets.push_back(static_cast<uint32_t>(record.distance_mm.size()));
    const double angle = sensor_pose.yaw + spec_.stepAngle(step);
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    candidates.clear();
    trace(origin, direction, 0.0, 1.0, kValid, -1, -1, 0, rng, candidates);
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.range < b.range; });

    // Beams straddling a jump edge return a mixed pixel between the two ranges.
    // With grazing_returns a wall seen at grazing incidence spreads the beam's footprint along
    // itself: one surface, no edge, however far apart its ranges lie.
    if (!candidates.empty() && candidates.front().label == kValid) {
      Hit centre;
      const bool one_surface =
          world_.scanner.grazing_returns && firstHit(origin, direction, -1, centre);
      for (double offset : {-kBeamHalfWidth, kBeamHalfWidth}) {
        Hit side;
        const Eigen::Vector2d side_dir(std::cos(angle + offset), std::sin(angle + offset));
        if (!firstHit(origin, side_dir, -1, side) ||
            (one_surface && side.segment == centre.segment))
          continue;
        const double jump = side.t - candidates.front().range;
        if (std::abs(jump) > kEdgeJump && uniform(rng) < world_.scanner.mixed_pixel_probability) {
          candidates.front().range += (0.2 + 0.6 * uniform(rng)) * jump;
          candidates.front().intensity *= 0.5;
          candidates.front().detection *= 0.5;
          candidates.front().label = kNoise;
          break;
        }
      }
    }

    int echoes = 0;
    double last_range = -1.0;
    for (const Candidate& c : candidates) {
      const double noise = 1.0 + world_.scanner.intensity_noise * gauss(rng);
      if (c.detection * noise < kDetectionThreshold) continue;
      double intensity = std::clamp(c.intensity * noise, 1.0, kSaturation);
      const double sigma =
          c.range <= 10.0 ? world_.scanner.range_noise : world_.scanner.range_noise_far;
      const double range = c.range + sigma * gauss(rng);
      if (echoes > 0 && range - last_range < kPulseSeparation) {
        // Merged pulses: the stronger one decides range and label.
        const size_t k = record.distance_mm.size() - 1;
        if (intensity > record.intensity[k]) {
          record.distance_mm[k] = static_cast<uint32_t>(std::lround(range * 1000.0));
          record.intensity[k] = static_cast<uint32_t>(intensity);
          out.labels[k] = c.label;
          out.surfaces[k] = c.surface;
        }
        continue;
      }
      if (echoes == kMaxEchoes) break;
      const long mm = std::lround(range * 1000.0);
      if (mm < spec_.min_range_mm || mm > spec_.max_range_mm) continue;
      record.distance_mm.push_back(static_cast<uint32_t>(mm));
      record.intensity.push_back(static_cast<uint32_t>(intensity));
      out.labels.push_back(c.label);
      out.surfaces.push_back(c.surface);
      last_range = range;
      ++echoes;
    }
    if (echoes == 0) {
      record.distance_mm.push_back(scip::kNoObjectCode);
      record.intensity.push_back(0);
      out.labels.push_back(kValid);
      out.surfaces.push_back(-1);
    }
  }
  record.offsets.push_back(static_cast<uint32_t>(record.distance_mm.size()));
}

OdometryModel::OdometryModel(uint32_t seed, double translation_noise, double rotation_noise)
    : rng_(seed), translation_noise_(translation_noise), rotation_noise_(rotation_noise) {}

Pose2D OdometryModel::update(const Pose2D& truth) {
  if (!initialised_) {
    initialised_ = true;
    last_truth_ = truth;
    odom_ = truth;
    return odom_;
  }
  Pose2D delta = last_truth_.inverse().compose(truth);
  last_truth_ = truth;
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double distance = std::hypot(delta.x, delta.y);
  delta.x *= 1.0 + translation_noise_ * gauss(rng_);
  delta.y *= 1.0 + translation_noise_ * gauss(rng_);
  delta.yaw += rotation_noise_ * (std::abs(delta.yaw) + 0.1 * distance) * gauss(rng_);
  odom_ = odom_.compose(delta);
  return odom_;
}

}  // namespace emulator
}  // namespace reflection_classifier
