#include "reflection_classifier/emulator/world.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace reflection_classifier {
namespace emulator {

namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& reason) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw WorldError(source_ + ":" + std::to_string(line) + ": " + reason);
  }

  void requireMap(const YAML::Node& node, const std::string& what,
                  const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, what + " must be a mapping");
    for (const auto& entry : node) {
      const std::string key = text(entry.first, "a key in " + what);
      if (!allowed.count(key)) fail(entry.first, "unknown key '" + key + "' in " + what);
    }
  }

  // A scalar as text. Every conversion goes through here, number() and flag(): yaml-cpp's own
  // as<>() throws a conversion error that named no file and escaped the callers.
  std::string text(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a name, not a list or a mapping");
    return node.Scalar();
  }

  bool flag(const YAML::Node& node, const std::string& what) const {
    bool value;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value))
      fail(node, what + " must be true or false");
    return value;
  }

  double number(const YAML::Node& node, const std::string& what) const {
    double value;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value))
      fail(node, what + " must be a finite number");
    return value;
  }

  double numberInRange(const YAML::Node& node, const std::string& what, double min,
                       double max) const {
    const double value = number(node, what);
    if (value < min || value > max) {
      std::ostringstream reason;
      reason << what << " = " << value << " is outside [" << min << ", " << max << "]";
      fail(node, reason.str());
    }
    return value;
  }

  Eigen::Vector2d point(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence() || node.size() != 2) fail(node, what + " must be [x, y]");
    return {number(node[0], what + " x"), number(node[1], what + " y")};
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

MaterialPhysics parseMaterial(const Reader& reader, const YAML::Node& node, const std::string& name,
                              const std::map<std::string, MaterialPhysics>& known) {
  reader.requireMap(node, "material '" + name + "'",
                    {"base", "kind", "reflectance", "phong_exponent", "pass_on",
                     "surface_return_probability", "surface_return_factor", "grazing_angle_deg"});
  MaterialPhysics material;
  if (node["base"]) {
    const std::string base = reader.text(node["base"], "base");
    const auto it = known.find(base);
    if (it == known.end()) reader.fail(node["base"], "unknown base material '" + base + "'");
    material = it->second;
  } else if (known.count(name)) {
    material = known.at(name);
  }
  if (node["kind"]) {
    const std::string kind = reader.text(node["kind"], "kind");
    if (kind == "diffuse") {
      material.kind = MaterialKind::kDiffuse;
    } else if (kind == "metal") {
      material.kind = MaterialKind::kMetal;
    } else if (kind == "mirror") {
      material.kind = MaterialKind::kMirror;
    } else if (kind == "transparent") {
      material.kind = MaterialKind::kTransparent;
    } else {
      reader.fail(node["kind"],
                  "kind must be diffuse, metal, mirror or transparent, not '" + kind + "'");
    }
  }
  const auto set = [&](const char* key, double& field, double min, double max) {
    if (node[key]) field = reader.numberInRange(node[key], key, min, max);
  };
  set("reflectance", material.reflectance, 0.0, 100.0);
  set("phong_exponent", material.phong_exponent, 0.0, 1e6);
  set("pass_on", material.pass_on, 0.0, 1.0);
  set("surface_return_probability", material.surface_return_probability, 0.0, 1.0);
  set("surface_return_factor", material.surface_return_factor, 0.0, 100.0);
  set("grazing_angle_deg", material.grazing_angle_deg, 0.0, 90.0);
  return material;
}

}  // namespace

const std::map<std::string, MaterialPhysics>& builtinMaterials() {
  static const std::map<std::string, MaterialPhysics> kMaterials = [] {
    std::map<std::string, MaterialPhysics> m;
    m["wall"] = {MaterialKind::kDiffuse, 1.0, 2.0, 0.0, 0.0, 0.0, 90.0};
    m["paper"] = {MaterialKind::kDiffuse, 1.1, 5.0, 0.0, 0.0, 0.0, 90.0};
    m["aluminium"] = {MaterialKind::kMetal, 2.5, 4000.0, 0.75, 0.8, 0.1, 90.0};
    m["mirror"] = {MaterialKind::kMirror, 2.5, 3000.0, 0.92, 0.85, 1.0, 90.0};
    m["glass"] = {MaterialKind::kTransparent, 0.08, 0.0, 0.92, 0.5, 0.08, 72.0};
    m["plastic"] = {MaterialKind::kTransparent, 0.1, 0.0, 0.88, 0.6, 0.1, 70.0};
    return m;
  }();
  return kMaterials;
}

const char* materialKindName(MaterialKind kind) {
  switch (kind) {
    case MaterialKind::kDiffuse:
      return "diffuse";
    case MaterialKind::kMetal:
      return "metal";
    case MaterialKind::kMirror:
      return "mirror";
    case MaterialKind::kTransparent:
      return "transparent";
  }
  return "?";
}

World parseWorld(const std::string& yaml_text, const std::string& source_name) {
  const Reader reader(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw WorldError(source_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw WorldError(source_name + ":1: a world must be a YAML mapping");
  reader.requireMap(root, "world",
                    {"name", "segments", "materials", "sensor", "trajectory", "scanner", "seed"});

  World world;
  world.source = source_name;
  world.name = root["name"] ? reader.text(root["name"], "name") : source_name;

  std::map<std::string, MaterialPhysics> materials = builtinMaterials();
  if (root["materials"] && !root["materials"].IsNull()) {
    if (!root["materials"].IsMap()) reader.fail(root["materials"], "materials must be a mapping");
    for (const auto& entry : root["materials"]) {
      const std::string name = reader.text(entry.first, "a material's name");
      materials[name] = parseMaterial(reader, entry.second, name, materials);
    }
  }

  const YAML::Node segments = root["segments"];
  if (!segments || !segments.IsSequence() || segments.size() == 0)
    reader.fail(segments ? segments : root, "segments must be a non-empty list");
  for (const auto& node : segments) {
    reader.requireMap(node, "segment", {"from", "to", "material"});
    if (!node["from"] || !node["to"] || !node["material"])
      reader.fail(node, "a segment needs from, to and material");
    Segment segment;
    segment.from = reader.point(node["from"], "from");
    segment.to = reader.point(node["to"], "to");
    if ((segment.to - segment.from).norm() < 1e-6) reader.fail(node, "segment has zero length");
    segment.material_name = reader.text(node["material"], "material");
    const auto it = materials.find(segment.material_name);
    if (it == materials.end())
      reader.fail(node["material"], "unknown material '" + segment.material_name + "'");
    segment.material = it->second;
    world.segments.push_back(segment);
  }

  if (const YAML::Node sensor = root["sensor"]) {
    reader.requireMap(sensor, "sensor", {"x", "y", "yaw"});
    if (sensor["x"]) world.sensor.x = reader.number(sensor["x"], "sensor x");
    if (sensor["y"]) world.sensor.y = reader.number(sensor["y"], "sensor y");
    if (sensor["yaw"]) world.sensor.yaw = reader.number(sensor["yaw"], "sensor yaw");
  }

  if (const YAML::Node scanner = root["scanner"]) {
    reader.requireMap(scanner, "scanner",
                      {"range_noise", "range_noise_far", "mixed_pixel_probability",
                       "intensity_noise", "grazing_returns"});
    ScannerPhysics& physics = world.scanner;
    const auto set = [&](const char* key, double& field, double max) {
      if (scanner[key]) field = reader.numberInRange(scanner[key], key, 0.0, max);
    };
    set("range_noise", physics.range_noise, 1.0);
    set("range_noise_far", physics.range_noise_far, 1.0);
    set("mixed_pixel_probability", physics.mixed_pixel_probability, 1.0);
    set("intensity_noise", physics.intensity_noise, 1.0);
    if (scanner["grazing_returns"])
      physics.grazing_returns = reader.flag(scanner["grazing_returns"], "grazing_returns");
  }

  const YAML::Node trajectory = root["trajectory"];
  if (!trajectory) reader.fail(root, "a world needs a trajectory");
  reader.requireMap(trajectory, "trajectory", {"speed", "waypoints", "loop"});
  if (trajectory["speed"])
    world.trajectory.speed = reader.numberInRange(trajectory["speed"], "speed", 0.001, 10.0);
  if (trajectory["loop"]) world.trajectory.loop = reader.flag(trajectory["loop"], "loop");
  const YAML::Node waypoints = trajectory["waypoints"];
  if (!waypoints || !waypoints.IsSequence() || waypoints.size() == 0)
    reader.fail(waypoints ? waypoints : trajectory, "waypoints must be a non-empty list");
  for (const auto& node : waypoints) {
    if (!node.IsSequence() || (node.size() != 2 && node.size() != 3))
      reader.fail(node, "a waypoint is [x, y] or [x, y, yaw]");
    Waypoint waypoint;
    waypoint.position = {reader.number(node[0], "waypoint x"),
                         reader.number(node[1], "waypoint y")};
    if (node.size() == 3) {
      waypoint.has_yaw = true;
      waypoint.yaw = reader.number(node[2], "waypoint yaw");
    }
    world.trajectory.waypoints.push_back(waypoint);
  }
  if (root["seed"])
    world.seed = static_cast<uint32_t>(reader.numberInRange(root["seed"], "seed", 0, 4294967295.0));
  return world;
}

std::string formatWorld(const World& world) {
  std::ostringstream out;
  out.precision(9);
  YAML::Emitter name;
  name << YAML::DoubleQuoted << world.name;
  out << "name: " << name.c_str() << "\nmaterials:\n";
  std::map<std::string, MaterialPhysics> used;
  for (const Segment& segment : world.segments) used[segment.material_name] = segment.material;
  for (const auto& [name, m] : used) {
    out << "  " << name << ": {kind: " << materialKindName(m.kind)
        << ", reflectance: " << m.reflectance << ", phong_exponent: " << m.phong_exponent
        << ", pass_on: " << m.pass_on
        << ", surface_return_probability: " << m.surface_return_probability
        << ", surface_return_factor: " << m.surface_return_factor
        << ", grazing_angle_deg: " << m.grazing_angle_deg << "}\n";
  }
  out << "segments:\n";
  for (const Segment& s : world.segments) {
    out << "  - {from: [" << s.from.x() << ", " << s.from.y() << "], to: [" << s.to.x() << ", "
        << s.to.y() << "], material: " << s.material_name << "}\n";
  }
  out << "sensor: {x: " << world.sensor.x << ", y: " << world.sensor.y
      << ", yaw: " << world.sensor.yaw << "}\n";
  const ScannerPhysics& p = world.scanner;
  out << "scanner: {range_noise: " << p.range_noise << ", range_noise_far: " << p.range_noise_far
      << ", mixed_pixel_probability: " << p.mixed_pixel_probability
      << ", intensity_noise: " << p.intensity_noise
      << ", grazing_returns: " << (p.grazing_returns ? "true" : "false") << "}\n";
  out << "trajectory:\n  speed: " << world.trajectory.speed
      << "\n  loop: " << (world.trajectory.loop ? "true" : "false") << "\n  waypoints:\n";
  for (const Waypoint& w : world.trajectory.waypoints) {
    out << "    - [" << w.position.x() << ", " << w.position.y();
    if (w.has_yaw) out << ", " << w.yaw;
    out << "]\n";
  }
  out << "seed: " << world.seed << "\n";
  return out.str();
}

World loadWorld(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw WorldError(path + ":0: cannot open world file");
  std::stringstream text;
  text << file.rdbuf();
  return parseWorld(text.str(), path);
}

}  // namespace emulator
}  // namespace reflection_classifier
