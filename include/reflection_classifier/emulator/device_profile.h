// The Hokuyo models the emulator can be: what PP and VV report and which commands the model
// knows. Values from the models' SCIP specifications.
#pragma once

#include <string>
#include <vector>

#include "reflection_classifier/scip/device.h"

namespace reflection_classifier {
namespace emulator {

struct DeviceProfile {
  scip::DeviceParameters parameters;  // PP, MODL included
  std::string product;                // VV PROD
  bool multi_echo = true;             // HD HE ND NE
  bool intensity = true;              // GE ME (and HE NE)
  bool high_sensitivity = true;       // HS
  bool motor_speed = false;           // CR
};

// UTM-30LX-EW, URG-04LX-UG01, UST-10LX.
const std::vector<DeviceProfile>& deviceProfiles();
// The profile of `model`; false with `error` listing the known models.
bool findDeviceProfile(const std::string& model, DeviceProfile& profile, std::string& error);

}  // namespace emulator
}  // namespace reflection_classifier
