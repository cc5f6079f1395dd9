// Emulator worlds (docs/DESIGN.md section 6): segments with materials, the laser mount and a
// trajectory. Loading validates every key and value and names file and line on error.
#pragma once

#include <Eigen/Core>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace reflection_classifier {
namespace emulator {

enum class MaterialKind { kDiffuse, kMetal, kMirror, kTransparent };

// How a surface answers a laser pulse (docs/DESIGN.md section 7). Intensities follow
// I = I_ref * reflectance * cos^n(theta) / s^2.
struct MaterialPhysics {
  MaterialKind kind = MaterialKind::kDiffuse;
  double reflectance = 1.0;     // k of the direct (diffuse or specular) return
  double phong_exponent = 2.0;  // n
  // Metal, mirror, glass: share of energy passed on along the reflected or transmitted ray.
  double pass_on = 0.0;
  // Chance of the weak surface return that precedes a reflected or transmitted path.
  double surface_return_probability = 0.0;
  // Metal and glass: reflectance of that weak return. Mirror: its mean ratio to the reflected
  // return (glass front over a metal back returns about as much as the path it reflects).
  double surface_return_factor = 0.0;
  // Transparent: beyond this angle of incidence (degrees) the surface reflects like a mirror.
  double grazing_angle_deg = 90.0;
};

const std::map<std::string, MaterialPhysics>& builtinMaterials();
const char* materialKindName(MaterialKind kind);

struct Segment {
  Eigen::Vector2d from;
  Eigen::Vector2d to;
  std::string material_name;
  MaterialPhysics material;
};

struct Waypoint {
  Eigen::Vector2d position;
  bool has_yaw = false;
  double yaw = 0.0;
};

struct Trajectory {
  double speed = 0.4;  // m/s
  bool loop = false;   // after the last waypoint drive back to the first and repeat
  std::vector<Waypoint> waypoints;
};

struct SensorMount {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// The scanner's own imperfections, which differ from unit to unit and with temperature: range
// noise (1 sigma) up to 10 m and beyond, the chance that a beam straddling a jump edge returns a
// mixed pixel, and the relative noise of intensities. The defaults are the UTM-30LX-EW's of
// docs/DESIGN.md section 7.
struct ScannerPhysics {
  double range_noise = 0.01;      // m, ranges up to 10 m
  double range_noise_far = 0.03;  // m, beyond 10 m
  double mixed_pixel_probability = 0.35;
  double intensity_noise = 0.03;
  // The real UTM-30LX-EW keeps returning painted walls at grazing incidence. With this on, a
  // diffuse surface is detected by its received power, which falls as cos(theta) (the reported
  // intensity follows the material's cos^n either way), out to 60 m head-on; and a wall seen at
  // grazing incidence is no depth edge for mixed pixels. Off, detection follows the reported
  // intensity: walls beyond about 50 degrees of incidence at 10 m return nothing. Off by default
  // while the classifier's material rule is held to the physics it was chosen under
  // (docs/DESIGN.md section 7).
  bool grazing_returns = false;
};

struct World {
  std::string name;
  std::string source;  // file it was loaded from
  std::vector<Segment> segments;
  SensorMount sensor;
  Trajectory trajectory;
  ScannerPhysics scanner;
  uint32_t seed = 1;
};

class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws WorldError "FILE:LINE: reason" on unknown keys, bad values or unknown materials.
World loadWorld(const std::string& path);
World parseWorld(const std::string& yaml_text, const std::string& source_name);
// The world in the file format, every material written out in full under its name, so that
// parseWorld gives it back (generated scenes are written this way for the emulator node).
std::string formatWorld(const World& world);

}  // namespace emulator
}  // namespace reflection_classifier
