#include "reflection_classifier/io/params_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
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

// Keys a component reads besides its options tables.
bool isComponentFlag(ChainComponent component, const std::string& key) {
  switch (component) {
    case ChainComponent::kPreFilter:
      return false;
    case ChainComponent::kPostFilter:
      return key == "pass_by_trigger";
    case ChainComponent::kTsdMapper:
      return key == "refine_from_history" || key == "calibrate_odometry";
  }
  return false;
}

bool isComponentKey(ChainComponent component, const std::string& key) {
  const ChainOptions o;
  switch (component) {
    case ChainComponent::kPreFilter:
      return hasKey(parameterSpecs(o.prefilter), key);
    case ChainComponent::kPostFilter:
      return hasKey(parameterSpecs(o.classifier.postfilter), key) ||
             hasKey(parameterSpecs(o.classifier.history), key) ||
             hasKey(parameterSpecs(o.classifier.pass_by), key) || isComponentFlag(component, key);
    case ChainComponent::kTsdMapper:
      return hasKey(parameterSpecs(o.mapper), key) || isComponentFlag(component, key);
  }
  return false;
}

const char* sectionName(ChainComponent component) {
  switch (component) {
    case ChainComponent::kPreFilter:
      return "prefilter";
    case ChainComponent::kPostFilter:
      return "postfilter";
    case ChainComponent::kTsdMapper:
      return "tsd_mapper";
  }
  return "";
}

constexpr ChainComponent kComponents[] = {ChainComponent::kPreFilter, ChainComponent::kPostFilter,
                                          ChainComponent::kTsdMapper};

bool isSectionName(const std::string& key) {
  return std::any_of(std::begin(kComponents), std::end(kComponents),
                     [&](ChainComponent c) { return key == sectionName(c); });
}

// Applies one map of keys to one component, naming every unknown key and bad value.
void applyKeys(const YAML::Node& map, const std::string& source, ChainComponent component,
               ChainOptions& o, std::vector<std::string>& errors) {
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) {
      errors.push_back(at(source, entry.first) + ": a key must be a name");
      continue;
    }
    const std::string key = entry.first.Scalar();
    if (isSectionName(key)) continue;  // read by parseChainParams as a section of its own
    if (!isComponentKey(component, key) && !kRosSideKeys.count(key))
      errors.push_back(at(source, entry.first) + ": unknown key '" + key + "' in section " +
                       sectionName(component));
  }
  loadComponentParameters(component, lookupIn(map, source), o, errors);
}

// The component a file's top-level keys belong to: the one the file is named after, as
// chain.launch loads config/prefilter.yaml into the pre-filter's namespace only.
std::optional<ChainComponent> componentOfFile(const std::string& source) {
  const std::string stem = std::filesystem::path(source).stem().string();
  for (const ChainComponent c : kComponents)
    if (stem == sectionName(c)) return c;
  return std::nullopt;
}

}  // namespace

void loadComponentParameters(ChainComponent component, const ParameterLookup& lookup,
                             ChainOptions& o, std::vector<std::string>& errors) {
  const auto flag = [&](const char* key, bool& field) {
    const ParameterValue value = lookup(key);
    if (value.state == ParameterValue::State::kNumber) field = value.number != 0.0;
    if (value.state == ParameterValue::State::kNotANumber)
      errors.push_back(std::string(key) + ": must be true or false, not " + value.error);
  };
  switch (component) {
    case ChainComponent::kPreFilter:
      loadParameters(lookup, o.prefilter, errors);
      break;
    case ChainComponent::kPostFilter:
      loadParameters(lookup, o.classifier.postfilter, errors);
      loadParameters(lookup, o.classifier.history, errors);
      loadParameters(lookup, o.classifier.pass_by, errors);
      flag("pass_by_trigger", o.classifier.pass_by_trigger);
      break;
    case ChainComponent::kTsdMapper:
      loadParameters(lookup, o.mapper, errors);
      flag("refine_from_history", o.refine_map);
      flag("calibrate_odometry", o.mapper.calibrate_odometry);
      break;
  }
}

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
    const std::optional<ChainComponent> own = componentOfFile(source);
    if (own) {
      applyKeys(root, source, *own, options, errors);
    } else {
      for (const auto& entry : root) {
        if (!entry.first.IsScalar()) {
          errors.push_back(at(source, entry.first) + ": a key must be a name");
        } else if (!isSectionName(entry.first.Scalar()) &&
                   !kRosSideKeys.count(entry.first.Scalar())) {
          errors.push_back(at(source, entry.first) + ": key '" + entry.first.Scalar() +
                           "' outside a section: name the file after its component "
                           "(prefilter.yaml, postfilter.yaml, tsd_mapper.yaml) or put the key "
                           "under prefilter:, postfilter: or tsd_mapper:");
        }
      }
    }
    for (const ChainComponent component : kComponents) {
      const YAML::Node node = root[sectionName(component)];
      if (!node) continue;
      if (!node.IsMap())
        errors.push_back(at(source, node) + ": section " + sectionName(component) +
                         " must be a map");
      else
        applyKeys(node, source, component, options, errors);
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
