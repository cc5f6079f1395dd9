#include "reflection_classifier/params_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "reflection_classifier/parameters.h"

namespace reflection_classifier {
namespace {

// Keys of the nodes' ROS side (frames, queues, services, timing): not the core's, ignored here.
const std::set<std::string> kRosSideKeys = {"fixed_frame", "odom_frame",  "tf_queue_size",
                                            "odom_wait",   "map_frame",   "base_frame",
                                            "map_period",  "save_prefix", "initial_pose"};

std::string at(const std::string& source, const YAML::Node& node) {
  return source + ":" + std::to_string(node.Mark().line + 1);
}

ParameterLookup lookupIn(const YAML::Node& map, const std::string& source) {
  return [map, source](const std::string& key) {
    ParameterValue value;
    const YAML::Node node = map[key];
    if (!node) return value;
    double number = 0.0;
    if (node.IsScalar() && YAML::convert<double>::decode(node, number)) {
      value.state = ParameterValue::State::kNumber;
      value.number = number;
    } else if (node.IsScalar() && (node.Scalar() == "true" || node.Scalar() == "false")) {
      value.state = ParameterValue::State::kNumber;
      value.number = node.Scalar() == "true" ? 1.0 : 0.0;
    } else {
      value.state = ParameterValue::State::kNotANumber;
      value.error = (node.IsScalar() ? "'" + node.Scalar() + "'" : std::string("not a scalar")) +
                    " at " + at(source, node);
    }
    return value;
  };
}

bool hasKey(const std::vector<ParameterSpec>& specs, const std::string& key) {
  return std::any_of(specs.begin(), specs.end(),
                     [&](const ParameterSpec& s) { return key == s.key; });
}

// Applies one map of keys to the components `section` names ("" for all), naming every unknown
// key and bad value.
void applyKeys(const YAML::Node& map, const std::string& source, const std::string& section,
               ChainOptions& o, std::vector<std::string>& errors) {
  const bool all = section.empty();
  const auto pre = parameterSpecs(o.prefilter), post = parameterSpecs(o.classifier.postfilter),
             history = parameterSpecs(o.classifier.history),
             pass_by = parameterSpecs(o.classifier.pass_by), mapper = parameterSpecs(o.mapper);
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) {
      errors.push_back(at(source, entry.first) + ": a key must be a name");
      continue;
    }
    const std::string key = entry.first.Scalar();
    if (all && (key == "prefilter" || key == "postfilter" || key == "tsd_mapper")) continue;
    const bool known = (all || section == "prefilter") && hasKey(pre, key);
    const bool known_post =
        (all || section == "postfilter") && (hasKey(post, key) || hasKey(history, key) ||
                                             hasKey(pass_by, key) || key == "pass_by_trigger");
    const bool known_mapper =
        (all || section == "tsd_mapper") &&
        (hasKey(mapper, key) || key == "refine_from_history" || key == "calibrate_odometry");
    if (!known && !known_post && !known_mapper && !kRosSideKeys.count(key))
      errors.push_back(at(source, entry.first) + ": unknown key '" + key + "'" +
                       (all ? "" : " in section " + section));
  }
  const ParameterLookup lookup = lookupIn(map, source);
  if (all || section == "prefilter") loadParameters(lookup, o.prefilter, errors);
  if (all || section == "postfilter") {
    loadParameters(lookup, o.classifier.postfilter, errors);
    loadParameters(lookup, o.classifier.history, errors);
    loadParameters(lookup, o.classifier.pass_by, errors);
    const ParameterValue pass_by = lookup("pass_by_trigger");
    if (pass_by.state == ParameterValue::State::kNumber)
      o.classifier.pass_by_trigger = pass_by.number != 0.0;
  }
  if (all || section == "tsd_mapper") {
    loadParameters(lookup, o.mapper, errors);
    const ParameterValue refine = lookup("refine_from_history");
    if (refine.state == ParameterValue::State::kNumber) o.refine_map = refine.number != 0.0;
    const ParameterValue calibrate = lookup("calibrate_odometry");
    if (calibrate.state == ParameterValue::State::kNumber)
      o.mapper.calibrate_odometry = calibrate.number != 0.0;
  }
}

}  // namespace

bool parseChainParams(const std::string& yaml_text, const std::string& source,
                      ChainOptions& options, std::vector<std::string>& errors) {
  const size_t errors_before = errors.size();
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    errors.push_back(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    return false;
  }
  // yaml-cpp throws for a key looked up in a node of the wrong kind, and for some corrupt
  // documents only while iterating: any of it is the file's fault, not the reader's.
  try {
    if (!root.IsMap()) {
      errors.push_back(source + ": must hold a map of key: value (see config/*.yaml)");
      return false;
    }
    applyKeys(root, source, "", options, errors);
    for (const char* section : {"prefilter", "postfilter", "tsd_mapper"}) {
      const YAML::Node node = root[section];
      if (!node) continue;
      if (!node.IsMap())
        errors.push_back(at(source, node) + ": section " + section + " must be a map");
      else
        applyKeys(node, source, section, options, errors);
    }
  } catch (const YAML::Exception& e) {
    errors.push_back(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return errors.size() == errors_before;
}

bool loadChainParams(const std::string& path, ChainOptions& options,
                     std::vector<std::string>& errors) {
  // A directory opens as a stream on Linux and then reads as nothing.
  std::error_code code;
  if (std::filesystem::is_directory(path, code)) {
    errors.push_back("cannot read parameters " + path + ": a directory, not a file");
    return false;
  }
  std::ifstream file(path);
  if (!file) {
    errors.push_back("cannot read parameters " + path);
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  return parseChainParams(text.str(), path, options, errors);
}

}  // namespace reflection_classifier
