// SCIP 2.0 commands and replies: formatting (emulator) and validating parsing (driver).
// ROS-free. Parsing never reads past the given buffer and names the reason of every rejection.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace reflection_classifier {
namespace scip {

// A distance/intensity request: GD GE HD HE (one scan) and MD ME ND NE (continuous).
struct DataRequest {
  std::string name = "ME";  // two letters
  int start = 0;
  int end = 1080;
  int cluster = 1;  // adjacent steps merged into one beam, at least 1
  // The request said cluster 00 ("do not merge", as urg_c sends it): the same as 01, but a
  // device echoes the request as it came.
  bool cluster_zero = false;
  int interval = 0;  // scans skipped between two sent (continuous commands only)
  int count = 0;     // scans to send, 0 = until QT (continuous commands only)
  std::string tag;   // optional ";tag" echoed by the device

  bool withIntensity() const;
  bool multiEcho() const;
  bool continuous() const;
  int steps() const { return (end - start) / cluster + 1; }
};

// True for the eight data command names above.
bool isDataCommand(std::string_view name);

// "MD0000108001000" (+ ";tag") without the line feed. `remaining` replaces the scan count in
// the echo of a continuous data reply; -1 keeps the requested count.
std::string formatDataCommand(const DataRequest& request, int remaining = -1);

// One scan as the wire carries it. Echoes of step i are [offsets[i], offsets[i+1]).
struct EchoRecord {
  uint32_t timestamp_ms = 0;  // 24-bit sensor clock
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> distance_mm;
  std::vector<uint32_t> intensity;  // empty when the command carries no intensity

  size_t steps() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  void clear();
};

// A received command, split for the server: name, arguments, and the optional tag.
struct Command {
  std::string name;
  std::string arguments;
  std::string tag;
  bool tag_too_long = false;
  bool tag_invalid = false;
};
Command splitCommand(std::string_view line);

// Parses the arguments of a data command. On failure `status` holds the SCIP error status.
bool parseDataRequest(const Command& command, int max_step, DataRequest& request,
                      std::string& status);

// Builds a complete data reply: echo, status, timestamp, data blocks, empty line.
std::string formatDataReply(const DataRequest& request, int remaining, const char* status,
                            const EchoRecord& record);
// A reply without data lines: echo, status, and `body` lines (already with checksums).
std::string formatStatusReply(std::string_view echo, const char* status,
                              const std::vector<std::string>& body = {});
// "KEY:value;c" with c the checksum of "KEY:value".
std::string formatParameterLine(std::string_view key, std::string_view value);

// A reply split into lines (without LF); `block` must end with the empty line.
struct Reply {
  std::string echo;
  std::string status;  // two characters
  std::vector<std::string_view> body;
};
bool splitReply(std::string_view block, Reply& reply, std::string& error);

// Validates and decodes a data reply for `request`. `record` buffers are reused.
bool parseDataReply(std::string_view block, const DataRequest& request, EchoRecord& record,
                    std::string& status, std::string& error);

// Parses VV/PP/II bodies into key/value pairs, checking each line's checksum.
bool parseParameters(const Reply& reply, std::map<std::string, std::string>& values,
                     std::string& error);

// Decodes a TM1 reply's time stamp line.
bool parseTimeReply(const Reply& reply, uint32_t& timestamp_ms, std::string& error);

}  // namespace scip
}  // namespace reflection_classifier
