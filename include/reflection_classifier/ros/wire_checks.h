// Checks of a serialized message before it is deserialized. roscpp's deserializer sizes every
// array from the length field in the bytes and only then finds the bytes missing, so a damaged
// bag whose length field reads 0x10000000 takes gigabytes before it fails. These walk the wire
// format and reject any length the remaining bytes cannot hold, and any scan no scanner sends.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace reflection_classifier {

// What a scan can hold and still come from a scanner (a UTM-30LX-EW sends 1081 beams of up to
// three echoes).
constexpr size_t kMaxScanBeams = 65536;
constexpr size_t kMaxEchoesPerBeam = 16;

// sensor_msgs/MultiEchoLaserScan: false, naming the field, unless every length fits.
bool checkMultiEchoScanBytes(const uint8_t* data, size_t size, std::string& error);
// tf2_msgs/TFMessage.
bool checkTfMessageBytes(const uint8_t* data, size_t size, std::string& error);

}  // namespace reflection_classifier
