#include "reflection_classifier/emulator/emulator.h"

#include <cmath>
#include <cstdio>

#include "reflection_classifier/scip/codec.h"
#include "reflection_classifier/scip/serial.h"

namespace reflection_classifier {
namespace emulator {

struct ScipEmulator::Session {
  bool streaming = false;
  scip::DataRequest request;
  uint64_t next_index = 0;  // next scan index eligible for sending
  int sent_in_request = 0;
  int scans_in_session = 0;
  uint64_t data_lines = 0;
  bool hang_up = false;  // after this reply (a reboot)
};

namespace {

// SS and CR statuses of the SCIP 2.0 specification; HS answers 02 for the mode it is in.
constexpr const char* kSettingNotNumeric = "01";
constexpr const char* kSettingInvalid = "02";
constexpr const char* kSettingUnchanged = "03";
constexpr const char* kSettingIncompatible = "04";
constexpr const char* kSensitivityUnchanged = "02";
constexpr const char* kRebootArmed = "01";

bool allDigits(const std::string& text, size_t length) {
  if (text.size() != length) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

}  // namespace

void selectSteps(const SimulatedScan& full, const scip::DataRequest& request, int min_step,
                 SimulatedScan& served) {
  served.index = full.index;
  served.time = full.time;
  served.base_pose = full.base_pose;
  served.sensor_pose = full.sensor_pose;
  scip::EchoRecord& out = served.record;
  out.clear();
  out.timestamp_ms = full.record.timestamp_ms;
  served.labels.clear();
  served.surfaces.clear();
  const scip::EchoRecord& in = full.record;
  for (int first = request.start; first <= request.end; first += request.cluster) {
    const int last = std::min(first + request.cluster - 1, request.end);
    int chosen = first;
    for (int step = first; step <= last; ++step) {
      const uint32_t d = in.distance_mm[in.offsets[step - min_step]];
      const uint32_t best = in.distance_mm[in.offsets[chosen - min_step]];
      if (d >= 23 && (best < 23 || d < best)) chosen = step;
    }
    out.offsets.push_back(static_cast<uint32_t>(out.distance_mm.size()));
    const size_t begin = in.offsets[chosen - min_step];
    const size_t end = in.offsets[chosen - min_step + 1];
    const size_t echoes = request.multiEcho() ? end - begin : 1;
    for (size_t k = begin; k < begin + echoes; ++k) {
      out.distance_mm.push_back(in.distance_mm[k]);
      out.intensity.push_back(in.intensity[k]);
      served.labels.push_back(full.labels[k]);
      served.surfaces.push_back(full.surfaces[k]);
    }
  }
  out.offsets.push_back(static_cast<uint32_t>(out.distance_mm.size()));
}

ScipEmulator::ScipEmulator(std::shared_ptr<const ScannerModel> model, EmulatorOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  start_ = std::chrono::steady_clock::now();
}

ScipEmulator::~ScipEmulator() { stop(); }

bool ScipEmulator::start(std::string& error) {
  if (options_.serial_port.empty()) {
    if (!listener_.listen(options_.host, options_.port, error)) return false;
  } else {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pty_.open(options_.serial_port, error)) return false;
  }
  connected_over_tcp_ = options_.serial_port.empty();
  powerUp();
  start_ = std::chrono::steady_clock::now();
  running_ = true;
  thread_ = std::thread([this] { acceptLoop(); });
  return true;
}

void ScipEmulator::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  listener_.close();
  std::lock_guard<std::mutex> lock(mutex_);
  pty_.close();
}

std::string ScipEmulator::slaveName() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pty_.slaveName();
}

void ScipEmulator::powerUp() {
  laser_on_ = false;
  time_adjust_ = false;
  high_sensitivity_ = false;
  motor_level_ = 0;
  baud_ = options_.serial_baud;
  reboot_armed_ = {};
}

void ScipEmulator::setObserver(ScanObserver observer) {
  std::lock_guard<std::mutex> lock(mutex_);
  observer_ = std::move(observer);
}

void ScipEmulator::setFaults(const FaultInjection& faults) {
  std::lock_guard<std::mutex> lock(mutex_);
  options_.faults = faults;
}

EmulatorStatistics ScipEmulator::statistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

double ScipEmulator::simTime() const {
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
  return elapsed.count() * options_.rate;
}

double ScipEmulator::motionTime(double sim_time) const {
  const uint64_t start = motion_start_index_;
  if (start == std::numeric_limits<uint64_t>::max()) return 0.0;
  return std::max(0.0, sim_time - start * model_->spec().scanPeriod());
}

uint32_t ScipEmulator::sensorClockMs() const {
  return (static_cast<uint32_t>(simTime() * 1000.0) + options_.clock_offset_ms) & 0xFFFFFF;
}

void ScipEmulator::acceptLoop() {
  while (running_) {
    std::unique_ptr<scip::Connection> connection;
    if (connected_over_tcp_) {
      connection = listener_.accept(100);
    } else {
      std::string error;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        connection = pty_.accept(error);
      }
      if (!connection) {
        std::fprintf(stderr, "ScipEmulator: %s\n", error.c_str());
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    if (!connection) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.sessions;
    }
    serve(*connection);
    // A new client finds the device as after power-up (a serial device was unplugged).
    powerUp();
  }
}

std::string ScipEmulator::scanReply(const scip::DataRequest& request, int remaining,
                                    uint64_t index) {
  // The scan of the world at the robot's pose of this moment (motionTime), stamped with the
  // sensor's own time.
  const uint64_t start = motion_start_index_;
  SimulatedScan full;
  model_->scan(start != std::numeric_limits<uint64_t>::max() && index > start ? index - start : 0,
               full);
  full.index = index;
  full.time = index * model_->spec().scanPeriod();
  full.record.timestamp_ms =
      (static_cast<uint32_t>(std::llround(full.time * 1000.0)) + options_.clock_offset_ms) &
      0xFFFFFF;
  SimulatedScan served;
  selectSteps(full, request, model_->spec().min_step, served);
  const char* status = request.continuous() ? scip::status::kStreaming : scip::status::kOk;
  std::string bytes = scip::formatDataReply(request, remaining, status, served.record);
  ScanObserver observer;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    observer = observer_;
    ++stats_.scans_served;
  }
  if (observer) observer(served, request);
  return bytes;
}

void ScipEmulator::applyFaults(std::string& bytes, int every, Session& session) const {
  if (every <= 0) return;
  // Data lines follow echo, status and time stamp lines; each ends with its checksum.
  size_t pos = 0;
  int line = 0;
  while (pos < bytes.size()) {
    const size_t lf = bytes.find('\n', pos);
    if (lf == std::string::npos) break;
    if (line >= 3 && lf > pos + 1) {
      if (++session.data_lines % static_cast<uint64_t>(every) == 0) bytes[lf - 1] ^= 0x01;
    }
    pos = lf + 1;
    ++line;
  }
}

std::string ScipEmulator::reply(const std::string& line) {
  Session session;
  return handle(line, session);
}

std::string ScipEmulator::handle(const std::string& line, Session& session) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.commands;
  }
  const auto reject = [&](const char* code) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.rejected_commands;
    return scip::formatStatusReply(line, code);
  };
  if (line == "SCIP2.0") return scip::formatStatusReply(line, scip::status::kOk);
  const scip::Command command = scip::splitCommand(line);
  if (command.tag_too_long) return reject(scip::status::kStringTooLong);
  if (command.tag_invalid) return reject(scip::status::kStringInvalid);
  const scip::DeviceParameters& spec = model_->spec();

  if (command.name == "VV" || command.name == "PP" || command.name == "II") {
    if (!command.arguments.empty()) return reject(scip::status::kUndefinedCommand);
    std::vector<std::string> body;
    if (command.name == "VV") {
      body = {scip::formatParameterLine("VEND", "Hokuyo Automatic Co.,Ltd."),
              scip::formatParameterLine("PROD", options_.device.product),
              scip::formatParameterLine("FIRM", "1.1.0(reflection_classifier emulator)"),
              scip::formatParameterLine("PROT", "SCIP 2.0"),
              scip::formatParameterLine("SERI", options_.serial)};
    } else if (command.name == "PP") {
      body = {scip::formatParameterLine("MODL", spec.model),
              scip::formatParameterLine("DMIN", std::to_string(spec.min_range_mm)),
              scip::formatParameterLine("DMAX", std::to_string(spec.max_range_mm)),
              scip::formatParameterLine("ARES", std::to_string(spec.resolution)),
              scip::formatParameterLine("AMIN", std::to_string(spec.min_step)),
              scip::formatParameterLine("AMAX", std::to_string(spec.max_step)),
              scip::formatParameterLine("AFRT", std::to_string(spec.front_step)),
              scip::formatParameterLine("SCAN", std::to_string(spec.rpm))};
    } else {
      char clock[16];
      std::snprintf(clock, sizeof(clock), "%06X", sensorClockMs());
      const std::string speed = motor_level_ == 0
                                    ? "Initial(" + std::to_string(spec.rpm) + "[rpm])"
                                    : "Lower(level " + std::to_string(motor_level_) + ")";
      const std::string link = connected_over_tcp_ ? "Ethernet 100 [Mbps]"
                               : options_.serial_link == SerialLink::kRs232
                                   ? std::to_string(baud_) + "[bps]"
                                   : "USB Full Speed [12Mbps]";
      body = {
          scip::formatParameterLine("MODL", spec.model),
          scip::formatParameterLine("LASR", laser_on_ ? "ON" : "OFF"),
          scip::formatParameterLine("SCSP", speed),
          scip::formatParameterLine("MESM", high_sensitivity_ ? "Measuring by High Sensitive Mode"
                                                              : "Measuring by Normal Mode"),
          scip::formatParameterLine("SBPS", link),
          scip::formatParameterLine("TIME", clock),
          scip::formatParameterLine("STAT", "Sensor works well.")};
    }
    return scip::formatStatusReply(line, scip::status::kOk, body);
  }
  if (command.name == "BM") {
    if (laser_on_) return reject(scip::status::kLaserAlreadyOn);
    laser_on_ = true;
    return scip::formatStatusReply(line, scip::status::kOk);
  }
  if (command.name == "QT") {
    session.streaming = false;
    laser_on_ = false;
    return scip::formatStatusReply(line, scip::status::kOk);
  }
  if (command.name == "RS") {
    // Every setting back to power-up: laser, time adjustment, motor speed, bit rate.
    session.streaming = false;
    powerUp();
    return scip::formatStatusReply(line, scip::status::kOk);
  }
  if (command.name == "RB") {
    if (!command.arguments.empty()) return reject(scip::status::kUndefinedCommand);
    // A reboot takes two RB within a second: the first arms it, the second reboots.
    const auto now = std::chrono::steady_clock::now();
    if (reboot_armed_ != std::chrono::steady_clock::time_point{} &&
        now - reboot_armed_ <= std::chrono::seconds(1)) {
      session.streaming = false;
      session.hang_up = true;
      powerUp();
      return scip::formatStatusReply(line, scip::status::kOk);
    }
    reboot_armed_ = now;
    return scip::formatStatusReply(line, kRebootArmed);
  }
  if (command.name == "SS" || command.name == "HS" || command.name == "CR")
    return settingReply(line, command);
  if (command.name == "TM") {
    if (command.arguments == "0") {
      if (time_adjust_) return reject(scip::status::kTimeAlreadyAdjusting);
      time_adjust_ = true;
      return scip::formatStatusReply(line, scip::status::kOk);
    }
    if (command.arguments == "1") {
      if (!time_adjust_) return reject(scip::status::kTimeRequestOutsideAdjust);
      return scip::formatStatusReply(line, scip::status::kOk,
                                     {scip::withChecksum(scip::encode(sensorClockMs(), 4))});
    }
    if (command.arguments == "2") {
      if (!time_adjust_) return reject(scip::status::kTimeNotAdjusting);
      time_adjust_ = false;
      return scip::formatStatusReply(line, scip::status::kOk);
    }
    return reject(scip::status::kTimeInvalidCode);
  }
  if (scip::isDataCommand(command.name)) {
    scip::DataRequest request;
    const bool multi_echo = command.name[0] == 'H' || command.name[0] == 'N';
    const bool intensity = command.name[1] == 'E';
    if ((multi_echo && !options_.device.multi_echo) || (intensity && !options_.device.intensity))
      return reject(scip::status::kUndefinedCommand);
    std::string code;
    if (!scip::parseDataRequest(command, spec.max_step, request, code)) return reject(code.c_str());
    if (!request.continuous()) {
      if (!laser_on_) return reject(scip::status::kLaserOff);
      const uint64_t index = static_cast<uint64_t>(simTime() / spec.scanPeriod());
      return scanReply(request, -1, index);
    }
    laser_on_ = true;
    session.streaming = true;
    session.request = request;
    session.sent_in_request = 0;
    session.next_index = static_cast<uint64_t>(simTime() / spec.scanPeriod()) + 1;
    uint64_t not_started = std::numeric_limits<uint64_t>::max();
    motion_start_index_.compare_exchange_strong(not_started, session.next_index);
    return scip::formatStatusReply(line, scip::status::kOk);
  }
  return reject(scip::status::kUndefinedCommand);
}

std::string ScipEmulator::settingReply(const std::string& line, const scip::Command& command) {
  const auto answer = [&](const char* code) {
    if (std::string(code) != scip::status::kOk) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.rejected_commands;
    }
    return scip::formatStatusReply(line, code);
  };
  const std::string& value = command.arguments;
  if (command.name == "SS") {
    if (!allDigits(value, 6)) return answer(kSettingNotNumeric);
    if (connected_over_tcp_) return answer(kSettingIncompatible);
    const int baud = std::stoi(value);
    if (!scip::isScipBaudRate(baud)) return answer(kSettingInvalid);
    if (baud == baud_) return answer(kSettingUnchanged);
    // The new rate holds from the next command on; over USB it is only remembered.
    baud_ = baud;
    return answer(scip::status::kOk);
  }
  if (command.name == "HS") {
    if (value != "0" && value != "1") return answer(kSettingNotNumeric);
    if (!options_.device.high_sensitivity) return answer(kSettingIncompatible);
    if ((value == "1") == high_sensitivity_) return answer(kSensitivityUnchanged);
    high_sensitivity_ = value == "1";
    return answer(scip::status::kOk);
  }
  // CR: 00 default speed, 01..10 ten slower levels, 99 back to the initial speed.
  if (!allDigits(value, 2)) return answer(kSettingNotNumeric);
  if (!options_.device.motor_speed) return answer(kSettingIncompatible);
  int level = std::stoi(value);
  if (level == 99) level = 0;
  if (level > 10) return answer(kSettingInvalid);
  if (level == motor_level_) return answer(kSettingUnchanged);
  motor_level_ = level;
  return answer(scip::status::kOk);
}

void ScipEmulator::serve(scip::Connection& connection) {
  Session session;
  const double period = model_->spec().scanPeriod();
  std::string line;
  std::string error;
  while (running_ && connection.isOpen()) {
    int timeout_ms = 100;
    if (session.streaming) {
      // Scan k is complete at simulation time (k + 1) * period.
      const double due = (session.next_index + 1) * period;
      timeout_ms = std::max(0, static_cast<int>((due - simTime()) / options_.rate * 1000.0));
      timeout_ms = std::min(timeout_ms, 100);
    }
    if (connection.readLine(line, timeout_ms, error)) {
      if (!connected_over_tcp_ && options_.serial_link == SerialLink::kRs232 &&
          scip::serialBaud(connection.fd()) != baud_) {
        // Sent at another rate, the line reaches the device as noise it does not answer.
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.unheard_lines;
        continue;
      }
      FaultInjection faults;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        faults = options_.faults;
      }
      std::string bytes = handle(line, session);
      if (faults.reply_delay_ms > 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(faults.reply_delay_ms));
      if (!connection.send(bytes, error)) return;
      if (session.hang_up) return;
      continue;
    }
    if (error.find("timed out") == std::string::npos) return;  // closed or failed
    if (!session.streaming || simTime() < (session.next_index + 1) * period) continue;

    const uint64_t index = session.next_index;
    session.next_index += 1 + session.request.interval;
    const scip::DataRequest& request = session.request;
    ++session.sent_in_request;
    const int remaining = request.count == 0 ? 0 : request.count - session.sent_in_request;
    std::string bytes = scanReply(request, remaining, index);
    FaultInjection faults;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      faults = options_.faults;
    }
    ++session.scans_in_session;
    if (faults.garbage_every_scans > 0 &&
        session.scans_in_session % faults.garbage_every_scans == 0)
      bytes = "\x01\x7f#garbage that is no SCIP reply\n\n";
    applyFaults(bytes, faults.corrupt_every_lines, session);
    if (faults.reply_delay_ms > 0 &&
        (faults.delay_every_scans <= 0 || session.scans_in_session % faults.delay_every_scans == 0))
      std::this_thread::sleep_for(std::chrono::milliseconds(faults.reply_delay_ms));
    if (!connection.send(bytes, error)) return;
    if (request.count > 0 && remaining <= 0) session.streaming = false;
    if (faults.drop_after_scans > 0 && session.scans_in_session >= faults.drop_after_scans) {
      connection.close();
      return;
    }
  }
}

}  // namespace emulator
}  // namespace reflection_classifier
