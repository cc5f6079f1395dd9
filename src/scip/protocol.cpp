#include "reflection_classifier/scip/protocol.h"

#include <array>
#include <cstdio>
#include <cstring>

#include "reflection_classifier/scip/codec.h"

namespace reflection_classifier {
namespace scip {

namespace {

constexpr size_t kMaxTagLength = 16;
constexpr size_t kOneShotArgs = 10;     // start(4) end(4) cluster(2)
constexpr size_t kContinuousArgs = 13;  // + interval(1) count(2)

bool parseDigits(std::string_view text, int& value) {
  if (text.empty()) return false;
  int result = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    result = result * 10 + (c - '0');
  }
  value = result;
  return true;
}

// Status codes the SCIP 2.0 specification defines for the commands we speak.
bool isKnownStatus(std::string_view status) {
  static const std::array<const char*, 21> kKnown = {"00", "99", "01", "02", "03", "04", "05",
                                                     "06", "07", "10", "98", "0A", "0B", "0C",
                                                     "0D", "0E", "0F", "0G", "0H", "0I", "0L"};
  for (const char* known : kKnown) {
    if (status == known) return true;
  }
  return false;
}

std::string describeLine(size_t index) { return "line " + std::to_string(index + 1); }

}  // namespace

bool DataRequest::withIntensity() const { return name.size() == 2 && name[1] == 'E'; }
bool DataRequest::multiEcho() const { return !name.empty() && (name[0] == 'H' || name[0] == 'N'); }
bool DataRequest::continuous() const { return !name.empty() && (name[0] == 'M' || name[0] == 'N'); }

bool isDataCommand(std::string_view name) {
  return name == "GD" || name == "GE" || name == "HD" || name == "HE" || name == "MD" ||
         name == "ME" || name == "ND" || name == "NE";
}

std::string formatDataCommand(const DataRequest& request, int remaining) {
  char buffer[32];
  if (request.continuous()) {
    std::snprintf(buffer, sizeof(buffer), "%.2s%04d%04d%02d%01d%02d", request.name.c_str(),
                  request.start, request.end, request.cluster_zero ? 0 : request.cluster,
                  request.interval, remaining < 0 ? request.count : remaining);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.2s%04d%04d%02d", request.name.c_str(), request.start,
                  request.end, request.cluster_zero ? 0 : request.cluster);
  }
  std::string out(buffer);
  if (!request.tag.empty()) out += ";" + request.tag;
  return out;
}

void EchoRecord::clear() {
  timestamp_ms = 0;
  offsets.clear();
  distance_mm.clear();
  intensity.clear();
}

Command splitCommand(std::string_view line) {
  Command command;
  const size_t semicolon = line.find(';');
  if (semicolon != std::string_view::npos) {
    const std::string_view tag = line.substr(semicolon + 1);
    command.tag = std::string(tag);
    command.tag_too_long = tag.size() > kMaxTagLength;
    for (char c : tag) {
      if (c < 0x21 || c > 0x7E) command.tag_invalid = true;
    }
    line = line.substr(0, semicolon);
  }
  command.name = std::string(line.substr(0, 2));
  if (line.size() > 2) command.arguments = std::string(line.substr(2));
  return command;
}

bool parseDataRequest(const Command& command, int max_step, DataRequest& request,
                      std::string& status) {
  request = DataRequest();
  request.name = command.name;
  request.tag = command.tag;
  const std::string_view args = command.arguments;
  const size_t expected = request.continuous() ? kContinuousArgs : kOneShotArgs;
  if (args.size() != expected) {
    status = status::kInsufficientParameters;
    return false;
  }
  if (!parseDigits(args.substr(0, 4), request.start)) {
    status = status::kStartNotNumeric;
    return false;
  }
  if (!parseDigits(args.substr(4, 4), request.end)) {
    status = status::kEndNotNumeric;
    return false;
  }
  if (!parseDigits(args.substr(8, 2), request.cluster)) {
    status = status::kClusterNotNumeric;
    return false;
  }
  request.cluster_zero = request.cluster == 0;
  if (request.cluster_zero) request.cluster = 1;
  if (request.end > max_step || request.start > max_step) {
    status = status::kEndOutOfRange;
    return false;
  }
  if (request.end < request.start) {
    status = status::kEndBeforeStart;
    return false;
  }
  if (request.continuous()) {
    if (!parseDigits(args.substr(10, 1), request.interval)) {
      status = status::kIntervalNotNumeric;
      return false;
    }
    if (!parseDigits(args.substr(11, 2), request.count)) {
      status = status::kScanCountNotNumeric;
      return false;
    }
  }
  status = status::kOk;
  return true;
}

std::string formatStatusReply(std::string_view echo, const char* status,
                              const std::vector<std::string>& body) {
  std::string out(echo);
  out.push_back('\n');
  out += withChecksum(status);
  out.push_back('\n');
  for (const std::string& line : body) {
    out += line;
    out.push_back('\n');
  }
  out.push_back('\n');
  return out;
}

std::string formatParameterLine(std::string_view key, std::string_view value) {
  std::string line(key);
  line.push_back(':');
  line.append(value);
  const char sum = checksum(line);
  line.push_back(';');
  line.push_back(sum);
  return line;
}

std::string formatDataReply(const DataRequest& request, int remaining, const char* status,
                            const EchoRecord& record) {
  const int width = request.withIntensity() ? 6 : 3;
  std::string payload;
  payload.reserve(record.distance_mm.size() * (width + 1));
  const bool with_intensity = request.withIntensity() && !record.intensity.empty();
  for (size_t step = 0; step < record.steps(); ++step) {
    for (uint32_t k = record.offsets[step]; k < record.offsets[step + 1]; ++k) {
      if (k != record.offsets[step]) payload.push_back('&');
      encodeTo(record.distance_mm[k], 3, payload);
      if (request.withIntensity()) encodeTo(with_intensity ? record.intensity[k] : 0, 3, payload);
    }
  }
  std::string out = formatDataCommand(request, remaining);
  out.push_back('\n');
  out += withChecksum(status);
  out.push_back('\n');
  out += withChecksum(encode(record.timestamp_ms & 0xFFFFFF, 4));
  out.push_back('\n');
  appendDataBlocks(payload, out);
  out.push_back('\n');
  return out;
}

bool splitReply(std::string_view block, Reply& reply, std::string& error) {
  reply.echo.clear();
  reply.status.clear();
  reply.body.clear();
  if (block.size() < 2 || block.substr(block.size() - 2) != "\n\n") {
    error = "reply does not end with an empty line";
    return false;
  }
  size_t pos = 0;
  size_t index = 0;
  const size_t end = block.size() - 1;  // the final LF closes the empty last line
  while (pos < end) {
    const size_t lf = block.find('\n', pos);
    const std::string_view line = block.substr(pos, lf - pos);
    if (index == 0) {
      reply.echo = std::string(line);
    } else if (index == 1) {
      if (line.size() != 3) {
        error = "status line has " + std::to_string(line.size()) + " characters, expected 3";
        return false;
      }
      if (checksum(line.substr(0, 2)) != line[2]) {
        error = "status line checksum mismatch";
        return false;
      }
      reply.status = std::string(line.substr(0, 2));
    } else {
      reply.body.push_back(line);
    }
    pos = lf + 1;
    ++index;
  }
  if (index < 2) {
    error = "reply has no status line";
    return false;
  }
  return true;
}

namespace {

// Three SCIP characters to an 18-bit value; false when one lies outside the alphabet.
inline bool decode3(const char* p, uint32_t& value) {
  const uint32_t a = static_cast<unsigned char>(p[0]) - 0x30u;
  const uint32_t b = static_cast<unsigned char>(p[1]) - 0x30u;
  const uint32_t c = static_cast<unsigned char>(p[2]) - 0x30u;
  value = (a << 12) | (b << 6) | c;
  return (a | b | c) <= 0x3F;
}

}  // namespace

bool parseDataReply(std::string_view block, const DataRequest& request, EchoRecord& record,
                    std::string& status, std::string& error) {
  record.clear();
  if (block.size() < 2 || block.substr(block.size() - 2) != "\n\n") {
    error = "reply does not end with an empty line";
    return false;
  }
  // Echo, status and time stamp lines, then data lines up to the closing empty line. The
  // scan is decoded line by line, in one pass, without copying the payload.
  const char* p = block.data();
  const char* const block_end = block.data() + block.size() - 1;  // the closing LF
  const auto nextLine = [&](std::string_view& line) {
    if (p >= block_end) return false;
    const char* lf = static_cast<const char*>(std::memchr(p, '\n', block_end - p + 1));
    line = std::string_view(p, lf - p);
    p = lf + 1;
    return true;
  };
  std::string_view echo, status_line, stamp_line;
  if (!nextLine(echo) || !nextLine(status_line)) {
    error = "reply has no status line";
    return false;
  }
  if (status_line.size() != 3) {
    error = "status line has " + std::to_string(status_line.size()) + " characters, expected 3";
    return false;
  }
  if (checksum(status_line.substr(0, 2)) != status_line[2]) {
    error = "status line checksum mismatch";
    return false;
  }
  status = std::string(status_line.substr(0, 2));

  // The echo of a continuous data reply carries the remaining scan count instead of the
  // requested one; everything else must match byte for byte.
  const std::string expected = formatDataCommand(request, request.continuous() ? 0 : -1);
  bool echo_ok = echo.size() == expected.size();
  for (size_t i = 0; echo_ok && i < expected.size(); ++i) {
    const bool count_digit = request.continuous() && (i == 11 || i == 12);
    if (count_digit ? (echo[i] < '0' || echo[i] > '9') : echo[i] != expected[i]) echo_ok = false;
  }
  if (!echo_ok) {
    error = "echo '" + std::string(echo) + "' does not match command '" + expected + "'";
    return false;
  }
  if (!isKnownStatus(status)) {
    error = "unknown status '" + status + "'";
    return false;
  }
  const char* data_status = request.continuous() ? status::kStreaming : status::kOk;
  if (status != data_status) {
    error = status == status::kOk ? "acknowledgement without data" : "device status " + status;
    return false;
  }
  if (!nextLine(stamp_line) || stamp_line.size() != 5) {
    error = "time stamp line missing or not 5 characters";
    return false;
  }
  if (checksum(stamp_line.substr(0, 4)) != stamp_line[4] ||
      !decode(stamp_line.data(), 4, record.timestamp_ms)) {
    error = "time stamp line checksum mismatch";
    return false;
  }

  const int steps = request.steps();
  const bool with_intensity = request.withIntensity();
  const bool multi_echo = request.multiEcho();
  const size_t width = with_intensity ? 6 : 3;
  record.offsets.reserve(steps + 1);
  record.distance_mm.reserve(steps * 2);
  if (with_intensity) record.intensity.reserve(steps * 2);

  // A value may straddle two data lines: `carry` holds its first characters.
  char carry[8];
  size_t carried = 0;
  int step = 0;
  bool step_open = false;  // the current step may still receive '&' echoes
  size_t line_number = 3;
  std::string_view line;
  const auto takeValue = [&](const char* v) -> bool {
    uint32_t distance = 0, intensity = 0;
    if (!decode3(v, distance) || (with_intensity && !decode3(v + 3, intensity))) {
      error = "invalid character in data at step " + std::to_string(step);
      return false;
    }
    record.distance_mm.push_back(distance);
    if (with_intensity) record.intensity.push_back(intensity);
    return true;
  };
  bool expect_echo = false;  // an '&' was read: the next value belongs to the open step
  while (nextLine(line)) {
    ++line_number;
    if (line.size() < 2) {
      error = "data line " + std::to_string(line_number) + " is too short";
      return false;
    }
    if (line.size() > kDataBlockSize + 1) {
      error = "data line " + std::to_string(line_number) + " is longer than 65 characters";
      return false;
    }
    const std::string_view data = line.substr(0, line.size() - 1);
    if (checksum(data) != line.back()) {
      error = "data line " + std::to_string(line_number) + " checksum mismatch";
      return false;
    }
    const char* q = data.data();
    const char* const end = q + data.size();
    while (q < end) {
      if (carried == 0 && *q == '&') {
        if (!multi_echo || !step_open) {
          error = "unexpected '&' at step " + std::to_string(step);
          return false;
        }
        expect_echo = true;
        ++q;
        continue;
      }
      if (!expect_echo) {
        if (carried == 0) {
          if (step == steps) {
            error = "data holds more values than the " + std::to_string(steps) + " requested steps";
            return false;
          }
          record.offsets.push_back(static_cast<uint32_t>(record.distance_mm.size()));
          ++step;
          step_open = multi_echo;
        }
      }
      // Complete a value, possibly from a carried prefix.
      const size_t available = static_cast<size_t>(end - q);
      if (carried > 0 || available < width) {
        const size_t take = std::min(width - carried, available);
        std::memcpy(carry + carried, q, take);
        carried += take;
        q += take;
        if (carried < width) break;
        if (!takeValue(carry)) return false;
        carried = 0;
      } else {
        if (!takeValue(q)) return false;
        q += width;
      }
      expect_echo = false;
    }
  }
  if (carried > 0 || expect_echo || step < steps) {
    error = "data ends at step " + std::to_string(step) + " of " + std::to_string(steps) +
            " requested steps";
    return false;
  }
  record.offsets.push_back(static_cast<uint32_t>(record.distance_mm.size()));
  return true;
}

bool parseParameters(const Reply& reply, std::map<std::string, std::string>& values,
                     std::string& error) {
  for (size_t i = 0; i < reply.body.size(); ++i) {
    const std::string_view line = reply.body[i];
    const size_t colon = line.find(':');
    if (line.size() < 4 || colon == std::string_view::npos || line[line.size() - 2] != ';') {
      error = "parameter " + describeLine(i + 2) + " is not KEY:value;sum";
      return false;
    }
    // Firmware differs in whether the ';' is summed; both forms occur on real devices.
    const char sum = line.back();
    if (checksum(line.substr(0, line.size() - 2)) != sum &&
        checksum(line.substr(0, line.size() - 1)) != sum) {
      error = "parameter " + describeLine(i + 2) + " checksum mismatch";
      return false;
    }
    values[std::string(line.substr(0, colon))] =
        std::string(line.substr(colon + 1, line.size() - 2 - colon - 1));
  }
  return true;
}

bool parseTimeReply(const Reply& reply, uint32_t& timestamp_ms, std::string& error) {
  if (reply.body.empty() || reply.body[0].size() != 5) {
    error = "time reply has no 5-character time stamp line";
    return false;
  }
  if (checksum(reply.body[0].substr(0, 4)) != reply.body[0][4] ||
      !decode(reply.body[0].data(), 4, timestamp_ms)) {
    error = "time stamp checksum mismatch";
    return false;
  }
  return true;
}

}  // namespace scip
}  // namespace reflection_classifier
