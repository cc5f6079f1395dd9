#include "reflection_classifier/io/surface_file.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace reflection_classifier {

namespace {

void emitPoint(YAML::Emitter& out, const Eigen::Vector2d& p) {
  out << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq;
}

// Reads one surface entry; every problem goes to `errors` prefixed with `where`.
class EntryReader {
 public:
  EntryReader(const YAML::Node& node, std::string where, std::vector<std::string>& errors)
      : node_(node), where_(std::move(where)), errors_(errors) {}

  template <typename T>
  bool number(const YAML::Node& node, const std::string& key, T& value, double low, double high) {
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      return fail(key, "must be a number, not '" + text(node) + "'");
    }
    if (!std::isfinite(v) || v < low || v > high) {
      std::ostringstream range;
      range << "must be in [" << low << ", " << high << "], not " << text(node);
      return fail(key, range.str());
    }
    if (std::is_integral<T>::value && v != std::floor(v))
      return fail(key, "must be a whole number, not " + text(node));
    value = static_cast<T>(v);
    return true;
  }

  bool point(const std::string& key, Eigen::Vector2d& p) {
    const YAML::Node node = node_[key];
    if (!node) return fail(key, "missing");
    if (!node.IsSequence() || node.size() != 2)
      return fail(key, "must be [x, y], not '" + text(node) + "'");
    // Ends farther out than this are no building's.
    constexpr double kReach = 1e5;
    return number(node[0], key + "[0]", p.x(), -kReach, kReach) &&
           number(node[1], key + "[1]", p.y(), -kReach, kReach);
  }

  bool material(Material& m) {
    const YAML::Node node = node_["material"];
    if (!node) return fail("material", "missing");
    std::string name = text(node);
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    for (Material candidate :
         {Material::kUnknown, Material::kMirror, Material::kGlass, Material::kMetal}) {
      if (name == materialName(candidate)) {
        m = candidate;
        return true;
      }
    }
    return fail("material", "must be MIRROR, GLASS, METAL or UNKNOWN, not '" + text(node) + "'");
  }

  // Keys of `node` outside `known` are typos, not extensions.
  void onlyKeys(const YAML::Node& node, const std::string& prefix,
                const std::set<std::string>& known) {
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      if (!known.count(key)) fail(prefix + key, "unknown key");
    }
  }

  bool fail(const std::string& key, const std::string& what) {
    errors_.push_back(where_ + "." + key + ": " + what);
    return false;
  }

 private:
  static std::string text(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    YAML::Emitter out;
    out << YAML::Flow << node;
    return out.c_str();
  }

  const YAML::Node& node_;
  std::string where_;
  std::vector<std::string>& errors_;
};

void readEvidence(const YAML::Node& node, EntryReader& reader, MaterialEvidence& e) {
  reader.onlyKeys(node, "evidence.",
                  {"phong_exponent", "phong_residual", "phong_samples", "intensity_factor",
                   "intensity_factor_spread", "factor_scans", "law_residual", "law_beams",
                   "intensity_noise", "reflection_fit", "reflection_tested", "observations"});
  constexpr double kLarge = 1e9;
  const auto optional = [&](const char* key, auto& value, double low, double high) {
    if (node[key]) reader.number(node[key], std::string("evidence.") + key, value, low, high);
  };
  optional("phong_exponent", e.phong_exponent, -kLarge, kLarge);  // a fit, of any sign
  optional("phong_residual", e.phong_residual, 0.0, kLarge);
  optional("phong_samples", e.phong_samples, 0, kLarge);
  optional("intensity_factor", e.intensity_factor, 0.0, kLarge);
  optional("intensity_factor_spread", e.intensity_factor_spread, 0.0, kLarge);
  optional("factor_scans", e.factor_scans, 0, kLarge);
  optional("law_residual", e.law_residual, 0.0, kLarge);
  optional("law_beams", e.law_beams, 0, kLarge);
  optional("intensity_noise", e.intensity_noise, 0.0, kLarge);
  optional("reflection_fit", e.reflection_fit, 0.0, 1.0);
  optional("reflection_tested", e.reflection_tested, 0, kLarge);
  optional("observations", e.observations, 0, kLarge);
}

}  // namespace

void emitSurfaces(YAML::Emitter& out, const std::vector<GlobalSurface>& surfaces) {
  out << YAML::BeginSeq;
  for (const GlobalSurface& s : surfaces) {
    const MaterialEvidence& e = s.evidence;
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << s.id << YAML::Key << "material"
        << YAML::Value << materialName(s.material) << YAML::Key << "confidence" << YAML::Value
        << s.confidence << YAML::Key << "start" << YAML::Value;
    emitPoint(out, s.start);
    out << YAML::Key << "end" << YAML::Value;
    emitPoint(out, s.end);
    out << YAML::Key << "evidence" << YAML::Value << YAML::BeginMap << YAML::Key << "phong_exponent"
        << YAML::Value << e.phong_exponent << YAML::Key << "phong_residual" << YAML::Value
        << e.phong_residual << YAML::Key << "phong_samples" << YAML::Value << e.phong_samples
        << YAML::Key << "intensity_factor" << YAML::Value << e.intensity_factor << YAML::Key
        << "intensity_factor_spread" << YAML::Value << e.intensity_factor_spread << YAML::Key
        << "factor_scans" << YAML::Value << e.factor_scans << YAML::Key << "law_residual"
        << YAML::Value << e.law_residual << YAML::Key << "law_beams" << YAML::Value << e.law_beams
        << YAML::Key << "intensity_noise" << YAML::Value << e.intensity_noise << YAML::Key
        << "reflection_fit" << YAML::Value << e.reflection_fit << YAML::Key << "reflection_tested"
        << YAML::Value << e.reflection_tested << YAML::Key << "observations" << YAML::Value
        << e.observations << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

bool writeSurfacesFile(const std::string& path, const SurfacesFile& file, std::string& error) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "frame_id" << YAML::Value << file.frame_id << YAML::Key
      << "surfaces" << YAML::Value;
  emitSurfaces(out, file.surfaces);
  out << YAML::EndMap;
  const std::string temporary = path + ".part";
  {
    std::ofstream stream(temporary);
    stream << out.c_str() << "\n";
    if (!stream) {
      error = "cannot write " + temporary;
      return false;
    }
  }
  std::error_code code;
  std::filesystem::rename(temporary, path, code);
  if (code) {
    error = "cannot rename " + temporary + " to " + path + ": " + code.message();
    std::filesystem::remove(temporary, code);
    return false;
  }
  return true;
}

bool parseSurfacesFile(const std::string& yaml_text, const std::string& source, SurfacesFile& file,
                       std::vector<std::string>& errors) {
  const size_t errors_before = errors.size();
  file = SurfacesFile();
  // yaml-cpp throws on syntax errors and on keys looked up in nodes of the wrong kind; any of
  // it is the file's fault.
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap() || !root["surfaces"] || !root["surfaces"].IsSequence()) {
      errors.push_back(source +
                       ": must be a map with a list 'surfaces' (as classify_bag's "
                       "--report and the PostFilter's save_surfaces write it)");
      return false;
    }
    if (root["frame_id"] && root["frame_id"].IsScalar()) file.frame_id = root["frame_id"].Scalar();
    std::set<uint32_t> ids;
    const YAML::Node list = root["surfaces"];
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node node = list[i];
      const std::string where = source + ": surfaces[" + std::to_string(i) + "]";
      if (!node.IsMap()) {
        errors.push_back(where + ": must be a map (id, material, start, end, ...)");
        continue;
      }
      EntryReader reader(node, where, errors);
      reader.onlyKeys(node, "", {"id", "material", "confidence", "start", "end", "evidence"});
      GlobalSurface s;
      if (!node["id"])
        reader.fail("id", "missing");
      else if (reader.number(node["id"], "id", s.id, 1, 4294967295.0) && !ids.insert(s.id).second)
        reader.fail("id", std::to_string(s.id) + " is taken by an earlier surface");
      reader.material(s.material);
      if (node["confidence"]) reader.number(node["confidence"], "confidence", s.confidence, 0, 1);
      if (reader.point("start", s.start) && reader.point("end", s.end) && !(s.length() >= 0.01))
        reader.fail("end", "lies within 1 cm of start: no surface");
      if (node["evidence"]) {
        if (node["evidence"].IsMap())
          readEvidence(node["evidence"], reader, s.evidence);
        else
          reader.fail("evidence", "must be a map");
      }
      file.surfaces.push_back(s);
    }
  } catch (const YAML::Exception& e) {
    errors.push_back(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return errors.size() == errors_before;
}

bool readSurfacesFile(const std::string& path, SurfacesFile& file,
                      std::vector<std::string>& errors) {
  std::error_code code;
  if (std::filesystem::is_directory(path, code)) {
    errors.push_back("cannot read surfaces " + path + ": a directory, not a file");
    return false;
  }
  std::ifstream stream(path);
  if (!stream) {
    errors.push_back("cannot read surfaces " + path);
    return false;
  }
  std::stringstream text;
  text << stream.rdbuf();
  return parseSurfacesFile(text.str(), path, file, errors);
}

}  // namespace reflection_classifier
