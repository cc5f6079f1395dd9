#include "reflection_classifier/emulator/device_profile.h"

namespace reflection_classifier {
namespace emulator {

namespace {

DeviceProfile profile(const char* model, const char* product, int dmin, int dmax, int ares,
                      int amin, int amax, int afrt, int rpm, bool multi_echo, bool intensity,
                      bool high_sensitivity, bool motor_speed) {
  DeviceProfile p;
  p.parameters.model = model;
  p.parameters.min_range_mm = dmin;
  p.parameters.max_range_mm = dmax;
  p.parameters.resolution = ares;
  p.parameters.min_step = amin;
  p.parameters.max_step = amax;
  p.parameters.front_step = afrt;
  p.parameters.rpm = rpm;
  p.product = product;
  p.multi_echo = multi_echo;
  p.intensity = intensity;
  p.high_sensitivity = high_sensitivity;
  p.motor_speed = motor_speed;
  return p;
}

}  // namespace

const std::vector<DeviceProfile>& deviceProfiles() {
  static const std::vector<DeviceProfile> profiles = {
      // 1081 steps of 0.25 deg over 270 deg, 40 Hz, 30 m rated (60 m reported), 3 echoes.
      profile("UTM-30LX-EW", "SOKUIKI Sensor TOP-URG UTM-30LX-EW", 23, 60000, 1440, 0, 1080, 540,
              2400, true, true, true, false),
      // 682 steps of 0.352 deg over 240 deg, 10 Hz, 5.6 m, one echo, no intensity; its motor
      // speed can be adjusted (CR) so that several units do not interfere.
      profile("URG-04LX-UG01", "SOKUIKI Sensor URG-04LX-UG01", 20, 5600, 1024, 44, 725, 384, 600,
              false, false, false, true),
      // 1081 steps over 270 deg, 40 Hz, 10 m, one echo with intensity.
      profile("UST-10LX", "SOKUIKI Sensor UST-10LX", 20, 10000, 1440, 0, 1080, 540, 2400, false,
              true, false, false),
  };
  return profiles;
}

bool findDeviceProfile(const std::string& model, DeviceProfile& out, std::string& error) {
  std::string known;
  for (const DeviceProfile& p : deviceProfiles()) {
    if (p.parameters.model == model) {
      out = p;
      return true;
    }
    known += (known.empty() ? "" : ", ") + p.parameters.model;
  }
  error = "unknown device '" + model + "' (known: " + known + ")";
  return false;
}

}  // namespace emulator
}  // namespace reflection_classifier
