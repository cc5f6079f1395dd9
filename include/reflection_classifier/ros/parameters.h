// The core's parameter tables (parameters.h) read from ROS: the parameter server of a node, and
// a dynamic_reconfigure Config. Bad values are reported by name and leave the default.
#pragma once

#include <ros/node_handle.h>

#include <boost/any.hpp>
#include <string>
#include <vector>

#include "reflection_classifier/parameters.h"

namespace reflection_classifier {

// Values of the node's private parameters (int, double or bool); others are "not a number".
ParameterLookup lookupIn(const ros::NodeHandle& private_nh);

// Values of the fields of a dynamic_reconfigure Config, by parameter name.
template <typename Config>
ParameterLookup lookupIn(const Config& config) {
  return [config](const std::string& key) {
    ParameterValue value;
    for (const auto& description : Config::__getParamDescriptions__()) {
      if (description->name != key) continue;
      boost::any any;
      description->getValue(config, any);
      if (const double* d = boost::any_cast<double>(&any)) {
        value.state = ParameterValue::State::kNumber;
        value.number = *d;
      } else if (const int* i = boost::any_cast<int>(&any)) {
        value.state = ParameterValue::State::kNumber;
        value.number = *i;
      } else {
        value.state = ParameterValue::State::kNotANumber;
        value.error = "a " + description->type;
      }
    }
    return value;
  };
}

// "a, b; c" of the messages, for one log line.
std::string joinErrors(const std::vector<std::string>& errors);

}  // namespace reflection_classifier
