#include "reflection_classifier/ros/parameters.h"

#include <XmlRpcValue.h>

namespace reflection_classifier {

ParameterLookup lookupIn(const ros::NodeHandle& private_nh) {
  return [private_nh](const std::string& key) {
    ParameterValue value;
    XmlRpc::XmlRpcValue xml;
    if (!private_nh.getParam(key, xml)) return value;
    switch (xml.getType()) {
      case XmlRpc::XmlRpcValue::TypeInt:
        value.state = ParameterValue::State::kNumber;
        value.number = static_cast<int>(xml);
        break;
      case XmlRpc::XmlRpcValue::TypeDouble:
        value.state = ParameterValue::State::kNumber;
        value.number = static_cast<double>(xml);
        break;
      case XmlRpc::XmlRpcValue::TypeBoolean:
        value.state = ParameterValue::State::kNumber;
        value.number = static_cast<bool>(xml) ? 1.0 : 0.0;
        break;
      case XmlRpc::XmlRpcValue::TypeString:
        value.state = ParameterValue::State::kNotANumber;
        value.error = "'" + static_cast<std::string>(xml) + "'";
        break;
      default:
        value.state = ParameterValue::State::kNotANumber;
        value.error = "not a scalar: " + xml.toXml();
        break;
    }
    return value;
  };
}

std::string joinErrors(const std::vector<std::string>& errors) {
  std::string joined;
  for (const std::string& e : errors) joined += (joined.empty() ? "" : "; ") + e;
  return joined;
}

}  // namespace reflection_classifier
