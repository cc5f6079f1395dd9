// The SCIP 2.0 client side of a Hokuyo session: device queries, streaming and time calibration
// over TCP or a serial line. ROS-free; the UrgDriver nodelet runs it on its own thread.
#pragma once

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "reflection_classifier/scip/connection.h"
#include "reflection_classifier/scip/device.h"
#include "reflection_classifier/scip/protocol.h"

namespace reflection_classifier {
namespace scip {

// Fills `parameters` from a PP key/value map; false with `error` on a missing or bad value.
bool toDeviceParameters(const std::map<std::string, std::string>& pp, DeviceParameters& parameters,
                        std::string& error);

class UrgClient {
 public:
  using Clock = std::chrono::steady_clock;

  bool connect(const std::string& host, int port, int timeout_ms, std::string& error);
  // Opens a serial device (RS-232 or USB CDC-ACM) and finds the device's bit rate: `baud`
  // first, then every SCIP rate the host can set, each probed with QT. A device found at
  // another rate is switched to `baud` with SS; USB devices answer at any rate.
  bool connectSerial(const std::string& path, int baud, int probe_timeout_ms, std::string& error);
  // The rate the device answered at in connectSerial (0 over TCP).
  int detectedBaud() const { return detected_baud_; }
  void disconnect();
  bool connected() const { return connection_ && connection_->isOpen(); }

  // VV, PP or II: key/value pairs of the reply.
  bool query(const std::string& command, std::map<std::string, std::string>& values,
             std::string& error);
  // Sends a command without data and checks the status is one of `accepted` ("00" by default).
  bool command(const std::string& line, std::string& error, const std::string& accepted = "00");
  // As command(), and the status the device answered (empty when it did not answer).
  bool command(const std::string& line, std::string& status, std::string& error,
               const std::string& accepted);

  bool startStreaming(const DataRequest& request, std::string& error);
  // As above; `status` is the device's answer ("0E": it does not know the command).
  bool startStreaming(const DataRequest& request, std::string& status, std::string& error);
  // Reads the next scan. A reply that fails to parse is reported with `error` and returns
  // false with `fatal` false: the stream goes on. Time-outs and closed sockets are fatal.
  bool readScan(EchoRecord& record, Clock::time_point& received, bool& fatal, std::string& error);
  const DataRequest& request() const { return request_; }

  // TM0/TM1/TM2: estimates sensor clock minus host clock in ms from `samples` round trips.
  // Returns the round-trip time of the best sample in `round_trip_ms`.
  bool measureClockOffset(int samples, double& offset_ms, double& round_trip_ms,
                          std::string& error);

  int read_timeout_ms = 1000;

 private:
  bool exchange(const std::string& line, Reply& reply, std::string& block, std::string& error);

  std::unique_ptr<Connection> connection_;
  DataRequest request_;
  int detected_baud_ = 0;
  std::string block_;
};

// Maps the 24-bit sensor clock onto the host clock: unwraps it and keeps the smallest
// receive-minus-sensor offset over a window, which tracks the link's lowest latency.
class SensorClockFilter {
 public:
  explicit SensorClockFilter(size_t window = 200) : window_(window) {}
  // Returns the host time (seconds) of a sensor time stamp received at `host_seconds`.
  double update(uint32_t sensor_ms, double host_seconds);
  void reset();
  double offset() const { return offset_; }

 private:
  size_t window_;
  bool started_ = false;
  uint32_t last_raw_ = 0;
  int64_t wraps_ = 0;
  size_t count_ = 0;
  double offset_ = 0.0;
  double window_min_ = 0.0;
};

}  // namespace scip
}  // namespace reflection_classifier
