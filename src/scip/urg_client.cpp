#include "reflection_classifier/scip/urg_client.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "reflection_classifier/scip/serial.h"

namespace reflection_classifier {
namespace scip {

namespace {

bool toInt(const std::map<std::string, std::string>& values, const char* key, int& out,
           std::string& error) {
  const auto it = values.find(key);
  if (it == values.end()) {
    error = std::string("PP reply lacks ") + key;
    return false;
  }
  try {
    size_t used = 0;
    out = std::stoi(it->second, &used);
    if (used != it->second.size()) throw std::invalid_argument(key);
  } catch (const std::exception&) {
    error = std::string("PP ") + key + " is not a number: '" + it->second + "'";
    return false;
  }
  return true;
}

}  // namespace

bool toDeviceParameters(const std::map<std::string, std::string>& pp, DeviceParameters& p,
                        std::string& error) {
  if (pp.count("MODL")) p.model = pp.at("MODL");
  if (!toInt(pp, "DMIN", p.min_range_mm, error) || !toInt(pp, "DMAX", p.max_range_mm, error) ||
      !toInt(pp, "ARES", p.resolution, error) || !toInt(pp, "AMIN", p.min_step, error) ||
      !toInt(pp, "AMAX", p.max_step, error) || !toInt(pp, "AFRT", p.front_step, error) ||
      !toInt(pp, "SCAN", p.rpm, error))
    return false;
  if (p.resolution <= 0 || p.rpm <= 0 || p.max_step < p.min_step) {
    error = "PP values are inconsistent (ARES, SCAN or AMIN/AMAX)";
    return false;
  }
  return true;
}

bool UrgClient::connect(const std::string& host, int port, int timeout_ms, std::string& error) {
  connection_ = connectTcp(host, port, timeout_ms, error);
  detected_baud_ = 0;
  return connection_ != nullptr;
}

bool UrgClient::connectSerial(const std::string& path, int baud, int probe_timeout_ms,
                              std::string& error) {
  detected_baud_ = 0;
  connection_ = openSerial(path, baud, error);
  if (!connection_) return false;
  std::vector<int> rates = {baud};
  for (int rate : scipBaudRates())
    if (rate != baud) rates.push_back(rate);
  const int saved_timeout = read_timeout_ms;
  read_timeout_ms = probe_timeout_ms;
  std::string ignored;
  for (int rate : rates) {
    if (!setSerialBaud(connection_->fd(), rate, ignored)) continue;
    connection_->discardInput();
    // QT also stops a stream a previous session left running.
    if (command("QT", ignored)) {
      detected_baud_ = rate;
      break;
    }
    if (!connected()) break;  // the device went away, not a wrong rate
  }
  read_timeout_ms = saved_timeout;
  if (detected_baud_ == 0) {
    error = "no SCIP reply from " + path + " at any bit rate the host can set";
    disconnect();
    return false;
  }
  if (detected_baud_ == baud) return true;
  char ss[16];
  std::snprintf(ss, sizeof(ss), "SS%06d", baud);
  // 03: already at that rate; 04: a device whose link has no bit rate.
  std::string status;
  if (!command(ss, status, error, "03") && status != "04") {
    error = "cannot switch " + path + " from " + std::to_string(detected_baud_) + " to " +
            std::to_string(baud) + " baud: " + error;
    disconnect();
    return false;
  }
  if (!setSerialBaud(connection_->fd(), baud, error)) {
    disconnect();
    return false;
  }
  connection_->discardInput();
  return true;
}

void UrgClient::disconnect() { connection_.reset(); }

bool UrgClient::exchange(const std::string& line, Reply& reply, std::string& block,
                         std::string& error) {
  if (!connected()) {
    error = "not connected";
    return false;
  }
  if (!connection_->send(line + "\n", error)) return false;
  // A streaming session may still deliver scans before the answer to this command.
  for (int skipped = 0; skipped < 100; ++skipped) {
    if (!connection_->readBlock(block, read_timeout_ms, error)) return false;
    if (!splitReply(block, reply, error)) continue;
    if (reply.echo == line) return true;
  }
  error = "no reply to " + line;
  return false;
}

bool UrgClient::query(const std::string& command, std::map<std::string, std::string>& values,
                      std::string& error) {
  Reply reply;
  std::string block;
  if (!exchange(command, reply, block, error)) return false;
  if (reply.status != "00") {
    error = command + " answered status " + reply.status;
    return false;
  }
  return parseParameters(reply, values, error);
}

bool UrgClient::command(const std::string& line, std::string& error, const std::string& accepted) {
  std::string status;
  return command(line, status, error, accepted);
}

bool UrgClient::command(const std::string& line, std::string& status, std::string& error,
                        const std::string& accepted) {
  Reply reply;
  std::string block;
  status.clear();
  if (!exchange(line, reply, block, error)) return false;
  status = reply.status;
  if (reply.status != "00" && reply.status != accepted) {
    error = line + " answered status " + reply.status;
    return false;
  }
  return true;
}

bool UrgClient::startStreaming(const DataRequest& request, std::string& error) {
  std::string status;
  return startStreaming(request, status, error);
}

bool UrgClient::startStreaming(const DataRequest& request, std::string& status,
                               std::string& error) {
  request_ = request;
  return command(formatDataCommand(request), status, error, "00");
}

bool UrgClient::readScan(EchoRecord& record, Clock::time_point& received, bool& fatal,
                         std::string& error) {
  fatal = false;
  if (!connected() || !connection_->readBlock(block_, read_timeout_ms, error)) {
    fatal = true;
    return false;
  }
  received = Clock::now();
  std::string status;
  return parseDataReply(block_, request_, record, status, error);
}

bool UrgClient::measureClockOffset(int samples, double& offset_ms, double& round_trip_ms,
                                   std::string& error) {
  if (!command("TM0", error)) return false;
  const Clock::time_point epoch = Clock::now();
  double best_rtt = std::numeric_limits<double>::infinity();
  for (int i = 0; i < samples; ++i) {
    Reply reply;
    std::string block;
    const Clock::time_point sent = Clock::now();
    if (!exchange("TM1", reply, block, error)) return false;
    const Clock::time_point back = Clock::now();
    uint32_t sensor_ms = 0;
    if (reply.status != "00" || !parseTimeReply(reply, sensor_ms, error)) {
      if (error.empty()) error = "TM1 answered status " + reply.status;
      return false;
    }
    const double rtt = std::chrono::duration<double, std::milli>(back - sent).count();
    const double mid = std::chrono::duration<double, std::milli>(sent - epoch).count() + rtt / 2;
    // The fastest round trip bounds the offset most tightly.
    if (rtt < best_rtt) {
      best_rtt = rtt;
      offset_ms = sensor_ms - mid;
    }
  }
  round_trip_ms = best_rtt;
  return command("TM2", error);
}

double SensorClockFilter::update(uint32_t sensor_ms, double host_seconds) {
  sensor_ms &= 0xFFFFFF;
  if (started_ && sensor_ms < last_raw_ && last_raw_ - sensor_ms > 0x800000) ++wraps_;
  last_raw_ = sensor_ms;
  const double sensor_seconds = (static_cast<double>(wraps_) * 0x1000000 + sensor_ms) / 1000.0;
  const double offset = host_seconds - sensor_seconds;
  if (!started_) {
    started_ = true;
    offset_ = offset;
    window_min_ = offset;
  }
  // A new window starts from the last minimum, so the estimate follows slow clock drift.
  window_min_ = std::min(window_min_, offset);
  offset_ = std::min(offset_, offset);
  if (++count_ >= window_) {
    offset_ = window_min_;
    window_min_ = offset;
    count_ = 0;
  }
  return sensor_seconds + offset_;
}

void SensorClockFilter::reset() { *this = SensorClockFilter(window_); }

}  // namespace scip
}  // namespace reflection_classifier
