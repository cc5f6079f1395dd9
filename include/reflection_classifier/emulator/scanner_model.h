// The UTM-30LX-EW as the emulator shows it: ray tracing a World with the material physics of
// docs/DESIGN.md section 7, multi-echo, mixed pixels, noise, and the truth label of every return.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/scip/device.h"
#include "reflection_classifier/scip/protocol.h"

namespace reflection_classifier {
namespace emulator {

struct SimulatedScan {
  uint64_t index = 0;
  double time = 0.0;  // simulation seconds
  Pose2D base_pose;   // base_link in map
  Pose2D sensor_pose;
  scip::EchoRecord record;      // what goes over the wire, all steps
  std::vector<uint8_t> labels;  // truth per return, beam-major like record.distance_mm
  // Per return: index of the reflective segment it lies on or behind (the first one along the
  // beam), -1 for ordinary returns. For evaluations in tests and tools.
  std::vector<int> surfaces;
};

class ScannerModel {
 public:
  ScannerModel(World world, uint32_t seed, scip::DeviceParameters spec = scip::DeviceParameters());

  // Scan number `index` at the trajectory pose of its time. Deterministic in (seed, index).
  void scan(uint64_t index, SimulatedScan& out) const;
  // A scan from an explicit sensor pose, with its own noise seed.
  void scanFrom(const Pose2D& sensor_pose, uint64_t noise_seed, SimulatedScan& out) const;

  Pose2D basePoseAt(double time) const;
  // Seconds for the trajectory once (a loop's one lap).
  double duration() const { return cycle_time_; }
  Pose2D sensorPoseOf(const Pose2D& base_pose) const;
  const World& world() const { return world_; }
  const scip::DeviceParameters& spec() const { return spec_; }

 private:
  struct Hit;
  // A trajectory piece: a straight drive or a turn in place.
  struct Piece {
    Eigen::Vector2d from;
    Eigen::Vector2d to;
    double yaw_from;
    double yaw_to;
    double duration;
  };
  static std::vector<Piece> buildPieces(const Trajectory& trajectory);
  struct Candidate {
    double range;
    double intensity;  // what the device reports
    uint8_t label;
    int surface;
    // What decides whether the receiver sees the pulse at all; the reported intensity for all
    // but diffuse surfaces, whose detection follows the received power (Lambert, cos theta)
    // while their reported intensity follows the narrower cos^n lobe.
    double detection;
  };
  bool firstHit(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, int skip,
                Hit& hit) const;
  void trace(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction, double path,
             double energy, uint8_t inherited, int responsible, int skip, int depth,
             std::mt19937& rng, std::vector<Candidate>& out) const;
  double diffuseIntensity(double reflectance, double exponent, double cos_theta,
                          double range) const;

  World world_;
  uint32_t seed_;
  scip::DeviceParameters spec_;
  std::vector<Piece> pieces_;
  std::vector<double> leg_start_time_;
  double cycle_time_ = 0.0;
};

// Odometry with drift: integrates the true motion increments with scale and heading errors.
class OdometryModel {
 public:
  explicit OdometryModel(uint32_t seed, double translation_noise = 0.02,
                         double rotation_noise = 0.02);
  // Feed consecutive true poses; returns the odometry pose (starts at the first true pose).
  Pose2D update(const Pose2D& truth);

 private:
  std::mt19937 rng_;
  double translation_noise_;
  double rotation_noise_;
  bool initialised_ = false;
  Pose2D last_truth_;
  Pose2D odom_;
};

}  // namespace emulator
}  // namespace reflection_classifier
