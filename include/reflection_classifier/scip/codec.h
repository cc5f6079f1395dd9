// SCIP 2.0 character encoding, checksums and line framing (Hokuyo "SCIP 2.0" specification).
// ROS-free; used by the driver and the emulator alike.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace reflection_classifier {
namespace scip {

// SCIP encodes integers in 6-bit groups, each offset by 0x30, most significant group first.
// `width` is 2, 3 or 4 characters. Values that do not fit are clamped to the largest code.
std::string encode(uint32_t value, int width);
void encodeTo(uint32_t value, int width, std::string& out);

// Decodes `width` characters at `text`. Returns false when a character lies outside the
// SCIP alphabet (0x30..0x6F).
bool decode(const char* text, int width, uint32_t& value);

// Checksum: the low six bits of the byte sum, plus 0x30.
char checksum(std::string_view bytes);

// A line with its checksum character appended, e.g. "00" -> "00P".
std::string withChecksum(std::string_view bytes);

// Data lines carry at most this many payload characters before their checksum.
constexpr size_t kDataBlockSize = 64;

// Appends `payload` as data lines of up to 64 characters, each followed by its checksum and LF.
void appendDataBlocks(std::string_view payload, std::string& out);

// Status codes shared by many commands (SCIP 2.0 section "Response to invalid commands").
namespace status {
constexpr const char* kOk = "00";
constexpr const char* kStreaming = "99";  // a data reply of MD/ME/ND/NE
constexpr const char* kUndefinedCommand = "0E";
constexpr const char* kInsufficientParameters = "0C";
constexpr const char* kStringTooLong = "0G";
constexpr const char* kStringInvalid = "0H";
constexpr const char* kStartNotNumeric = "01";
constexpr const char* kEndNotNumeric = "02";
constexpr const char* kClusterNotNumeric = "03";
constexpr const char* kEndOutOfRange = "04";
constexpr const char* kEndBeforeStart = "05";
constexpr const char* kIntervalNotNumeric = "06";
constexpr const char* kScanCountNotNumeric = "07";
constexpr const char* kLaserOff = "10";
constexpr const char* kLaserAlreadyOn = "02";
constexpr const char* kTimeInvalidCode = "01";
constexpr const char* kTimeAlreadyAdjusting = "02";
constexpr const char* kTimeNotAdjusting = "03";
constexpr const char* kTimeRequestOutsideAdjust = "04";
}  // namespace status

}  // namespace scip
}  // namespace reflection_classifier
