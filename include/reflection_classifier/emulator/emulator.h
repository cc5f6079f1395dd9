// A SCIP 2.0 server that answers like a Hokuyo device (UTM-30LX-EW, URG-04LX-UG01, UST-10LX),
// over TCP or on a pseudo-terminal, serving scans of a ScannerModel in (scaled) real time, with
// fault injection for tests. ROS-free; the nodelet publishes the truth.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "reflection_classifier/emulator/device_profile.h"
#include "reflection_classifier/emulator/pty_endpoint.h"
#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/scip/connection.h"

namespace reflection_classifier {
namespace emulator {

struct FaultInjection {
  int drop_after_scans = 0;     // close the connection after this many scans (0 = never)
  int corrupt_every_lines = 0;  // break the checksum of every K-th data line (0 = never)
  int garbage_every_scans = 0;  // send garbage instead of every G-th scan (0 = never)
  int reply_delay_ms = 0;       // delay before a reply
  int delay_every_scans = 0;    // of streamed scans, delay only every D-th (0 = every reply)
};

// How the emulated device is connected, which decides how it answers SS.
enum class SerialLink {
  kUsb,    // CDC-ACM: SS is accepted and changes nothing
  kRs232,  // the device hears only lines sent at its bit rate; SS changes the rate
};

struct EmulatorOptions {
  std::string host = "127.0.0.1";
  int port = 10940;
  // Non-empty: serve on a pseudo-terminal linked at this path instead of TCP.
  std::string serial_port;
  SerialLink serial_link = SerialLink::kUsb;
  int serial_baud = 19200;  // the RS-232 rate at power-up
  // VV and the commands the model knows; PP comes from the ScannerModel's parameters, which
  // should be this profile's.
  DeviceProfile device = deviceProfiles().front();
  double rate = 1.0;  // simulation seconds per wall second
  uint32_t clock_offset_ms = 0;
  std::string serial = "H0000001";
  FaultInjection faults;
};

struct EmulatorStatistics {
  uint64_t sessions = 0;
  uint64_t scans_served = 0;
  uint64_t commands = 0;
  uint64_t rejected_commands = 0;
  uint64_t unheard_lines = 0;  // sent at another bit rate than the RS-232 device's
};

class ScipEmulator {
 public:
  // Called from the session thread for every scan sent; the scan holds only the served steps.
  using ScanObserver = std::function<void(const SimulatedScan&, const scip::DataRequest&)>;

  ScipEmulator(std::shared_ptr<const ScannerModel> model, EmulatorOptions options);
  ~ScipEmulator();

  bool start(std::string& error);
  void stop();
  void setObserver(ScanObserver observer);
  void setFaults(const FaultInjection& faults);

  double simTime() const;
  // Seconds the robot has driven along the world's trajectory at simulation time `sim_time`:
  // it starts with the first scan stream and stands at the trajectory's start before, so that
  // a chain started with the world's first pose (initial_pose) begins where the robot is,
  // however long the driver took to connect.
  double motionTime(double sim_time) const;
  uint32_t sensorClockMs() const;
  int port() const { return listener_.port(); }
  // The pty the serial port links to, empty over TCP.
  std::string slaveName() const;
  EmulatorStatistics statistics() const;

  // The reply to one command line (without its LF) when not streaming; exposed for tests.
  std::string reply(const std::string& line);

 private:
  struct Session;
  void acceptLoop();
  void serve(scip::Connection& connection);
  // The state after power-up or a reboot.
  void powerUp();
  std::string settingReply(const std::string& line, const scip::Command& command);
  std::string handle(const std::string& line, Session& session);
  std::string scanReply(const scip::DataRequest& request, int remaining, uint64_t index);
  void applyFaults(std::string& bytes, int every, Session& session) const;

  std::shared_ptr<const ScannerModel> model_;
  EmulatorOptions options_;
  scip::TcpListener listener_;
  PtyEndpoint pty_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;  // guards observer_, options_.faults, stats_
  ScanObserver observer_;
  EmulatorStatistics stats_;
  // Scan index at which the robot started driving; none before the first stream.
  std::atomic<uint64_t> motion_start_index_{std::numeric_limits<uint64_t>::max()};
  // Device state, touched only by the session thread (and by reply() in tests).
  bool laser_on_ = false;
  bool time_adjust_ = false;
  bool high_sensitivity_ = false;
  int motor_level_ = 0;  // CR: 0 default speed, 1..10 slower
  int baud_ = 19200;
  bool connected_over_tcp_ = true;
  std::chrono::steady_clock::time_point reboot_armed_{};  // the first RB of a pair
};

// Cuts a full scan to the request's steps; cluster > 1 keeps the step whose first echo is nearest.
void selectSteps(const SimulatedScan& full, const scip::DataRequest& request, int min_step,
                 SimulatedScan& served);

}  // namespace emulator
}  // namespace reflection_classifier
