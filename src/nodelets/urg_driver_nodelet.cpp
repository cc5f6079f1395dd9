// UrgDriver: a Hokuyo scanner over SCIP 2.0, by TCP or a serial line (RS-232, USB). All device
// I/O runs on the nodelet's own thread, never on the manager's callback threads; the thread
// reconnects with back-off.
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <pluginlib/class_list_macros.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include "reflection_classifier/parameters.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/parameters.h"
#include "reflection_classifier/ros/topics.h"
#include "reflection_classifier/scip/codec.h"
#include "reflection_classifier/scip/scan_clock.h"
#include "reflection_classifier/scip/serial.h"
#include "reflection_classifier/scip/step_selection.h"
#include "reflection_classifier/scip/urg_client.h"
#include "reflection_classifier/urg_driver_options.h"

namespace reflection_classifier {

// Reads the options: strings and switches from the parameter server, numbers through the core's
// table; false with `error` naming every bad value.
bool loadUrgDriverOptions(const ros::NodeHandle& pnh, UrgDriverOptions& o, std::string& error) {
  pnh.param("ip_address", o.ip_address, o.ip_address);
  pnh.param("serial_port", o.serial_port, o.serial_port);
  pnh.param("frame_id", o.frame_id, o.frame_id);
  pnh.param("publish_intensity", o.publish_intensity, o.publish_intensity);
  pnh.param("publish_multiecho", o.publish_multiecho, o.publish_multiecho);
  pnh.param("calibrate_time", o.calibrate_time, o.calibrate_time);
  pnh.param("synchronize_time", o.synchronize_time, o.synchronize_time);
  std::vector<std::string> errors;
  loadParameters(lookupIn(pnh), o, errors);
  std::string cross;
  if (!validate(o, cross)) errors.push_back(cross);
  if (!scip::isScipBaudRate(o.serial_baud))
    errors.push_back("serial_baud " + std::to_string(o.serial_baud) +
                     " is no SCIP bit rate (19200, 38400, 57600, 115200, 250000, 500000, 750000)");
  error = joinErrors(errors);
  return errors.empty();
}

class UrgDriverNodelet : public nodelet::Nodelet {
 public:
  ~UrgDriverNodelet() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string error;
    if (!loadUrgDriverOptions(pnh, options_, error)) {
      NODELET_FATAL("UrgDriver: bad parameters: %s", error.c_str());
      return;
    }
    if (options_.publish_multiecho) {
      echoes_pub_ = nh.advertise<sensor_msgs::MultiEchoLaserScan>(topics::kEchoes, 10);
      first_pub_ = nh.advertise<sensor_msgs::LaserScan>(topics::kFirst, 10);
      last_pub_ = nh.advertise<sensor_msgs::LaserScan>(topics::kLast, 10);
      most_intense_pub_ = nh.advertise<sensor_msgs::LaserScan>(topics::kMostIntense, 10);
    } else {
      scan_pub_ = nh.advertise<sensor_msgs::LaserScan>(topics::kSingleScan, 10);
    }

    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID(address());
    diagnostics_->add("Connection", this, &UrgDriverNodelet::connectionStatus);
    diagnostics_->add("Device", this, &UrgDriverNodelet::deviceStatus);
    diagnostics_->add("Scan errors", this, &UrgDriverNodelet::errorStatus);
    expected_rate_ = 1.0 / (scip::DeviceParameters().scanPeriod() * (options_.skip + 1));
    rate_diagnostic_ = std::make_unique<diagnostic_updater::HeaderlessTopicDiagnostic>(
        options_.publish_multiecho ? topics::kEchoes : topics::kSingleScan, *diagnostics_,
        diagnostic_updater::FrequencyStatusParam(&expected_rate_, &expected_rate_,
                                                 options_.diagnostics_tolerance, 10));
    diagnostics_timer_ = nh.createWallTimer(
        ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    running_ = true;
    thread_ = std::thread([this] { run(); });
  }

  void run() {
    double backoff = 0.1;
    while (running_ && ros::ok()) {
      if (session()) backoff = 0.1;
      if (!running_) break;
      // Back off, but never so long that a restarted device waits for us.
      ros::WallDuration(backoff).sleep();
      backoff = std::min(backoff * 2.0, 0.8);
    }
  }

  std::string address() const {
    return options_.serial_port.empty()
               ? options_.ip_address + ":" + std::to_string(options_.ip_port)
               : options_.serial_port + " at " + std::to_string(options_.serial_baud) + " baud";
  }

  bool connect(scip::UrgClient& client, std::string& error) {
    const int timeout_ms = static_cast<int>(options_.connect_timeout * 1000);
    if (options_.serial_port.empty())
      return client.connect(options_.ip_address, options_.ip_port, timeout_ms, error);
    // Each bit rate is probed for at most a fifth of the connect time-out.
    if (!client.connectSerial(options_.serial_port, options_.serial_baud,
                              std::max(50, timeout_ms / 5), error))
      return false;
    if (client.detectedBaud() != options_.serial_baud)
      NODELET_INFO("UrgDriver: %s answered at %d baud, switched to %d",
                   options_.serial_port.c_str(), client.detectedBaud(), options_.serial_baud);
    return true;
  }

  // Starts the stream with the richest command the device knows: a device without multi-echo
  // (or without intensities) answers 0E to ND/NE (ME), and gets MD/ME (MD) instead.
  bool startStreaming(scip::UrgClient& client, scip::DataRequest& request, std::string& error) {
    std::vector<std::string> names;
    const auto add = [&](bool multi_echo, bool intensity) {
      const std::string name = multi_echo ? (intensity ? "NE" : "ND") : (intensity ? "ME" : "MD");
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    };
    const bool multi = options_.publish_multiecho, intensity = options_.publish_intensity;
    add(multi, intensity);
    add(false, intensity);
    add(multi, false);
    add(false, false);
    for (const std::string& name : names) {
      request.name = name;
      std::string status;
      if (client.startStreaming(request, status, error)) return true;
      if (status != scip::status::kUndefinedCommand) return false;
    }
    return false;
  }

  // One connection: initialise, stream, return when it fails. True if scans were received.
  bool session() {
    scip::UrgClient client;
    client.read_timeout_ms = static_cast<int>(options_.read_timeout * 1000);
    std::string error;
    if (!connect(client, error)) {
      setConnection(false, error);
      NODELET_WARN_THROTTLE(10.0, "UrgDriver: %s", error.c_str());
      return false;
    }
    std::map<std::string, std::string> vv, pp, ii;
    scip::DeviceParameters device;
    std::string ignored;
    client.command("QT", ignored);  // a previous session may have left the device streaming
    if (!client.query("VV", vv, error) || !client.query("PP", pp, error) ||
        !toDeviceParameters(pp, device, error) || !client.query("II", ii, error)) {
      setConnection(false, "initialisation failed: " + error);
      NODELET_ERROR_THROTTLE(5.0, "UrgDriver: initialisation of %s failed: %s", address().c_str(),
                             error.c_str());
      return false;
    }
    std::optional<double> clock_offset_ms;
    if (options_.calibrate_time) {
      double offset_ms = 0.0, round_trip_ms = 0.0;
      if (!client.measureClockOffset(10, offset_ms, round_trip_ms, error)) {
        NODELET_WARN("UrgDriver: time calibration failed (%s), using receive time", error.c_str());
      } else {
        clock_offset_ms = offset_ms;
        NODELET_INFO("UrgDriver: sensor clock offset %.1f ms (best round trip %.2f ms)", offset_ms,
                     round_trip_ms);
      }
    }
    // The stream's epoch: the host's steady clock and ROS time at once.
    const scip::UrgClient::Clock::time_point epoch = scip::UrgClient::Clock::now();
    const ros::Time epoch_ros = ros::Time::now();
    const auto since_epoch = [epoch](scip::UrgClient::Clock::time_point t) {
      return std::chrono::duration<double>(t - epoch).count();
    };

    const std::optional<scip::StepRange> steps =
        scip::selectSteps(device, options_.angle_min, options_.angle_max);
    if (!steps) {
      setConnection(false, "angle_min/angle_max select no step of this device");
      NODELET_ERROR_THROTTLE(10.0, "UrgDriver: angle_min/angle_max select no step");
      return false;
    }
    scip::DataRequest request;
    request.start = steps->start;
    request.end = steps->end;
    request.cluster = options_.cluster;
    request.interval = options_.skip;
    request.count = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      device_info_ = {{"VV", vv}, {"PP", pp}, {"II", ii}};
      device_ = device;
    }
    expected_rate_ = 1.0 / (device.scanPeriod() * (options_.skip + 1));
    diagnostics_->setHardwareID(device.model + " " + address());
    if (!startStreaming(client, request, error)) {
      setConnection(false, "cannot start streaming: " + error);
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      streaming_command_ = request.name;
    }
    if (request.multiEcho() != options_.publish_multiecho ||
        request.withIntensity() != options_.publish_intensity)
      NODELET_WARN(
          "UrgDriver: the %s has %s; streaming %s, so every beam carries %s", device.model.c_str(),
          request.multiEcho() == options_.publish_multiecho ? "no intensities" : "no multi-echo",
          request.name.c_str(),
          request.multiEcho() ? "all echoes without intensities" : "one echo");
    setConnection(true, "streaming " + scip::formatDataCommand(request));
    NODELET_INFO("UrgDriver: %s at %s streaming %s", device.model.c_str(), address().c_str(),
                 scip::formatDataCommand(request).c_str());

    const scip::StampOptions stamps{options_.synchronize_time, options_.calibrate_time,
                                    options_.time_offset};
    scip::ScanClock clock(stamps, device.scanPeriod(), clock_offset_ms);
    scip::EchoRecord record;
    int consecutive_errors = 0;
    bool received_any = false;
    while (running_ && ros::ok()) {
      scip::UrgClient::Clock::time_point received;
      bool fatal = false;
      if (!client.readScan(record, received, fatal, error)) {
        if (fatal) {
          setConnection(false, error);
          NODELET_WARN("UrgDriver: connection lost: %s; reconnecting", error.c_str());
          countReconnect();
          return received_any;
        }
        countError(error);
        NODELET_WARN_THROTTLE(1.0, "UrgDriver: dropped a scan from %s: %s", address().c_str(),
                              error.c_str());
        if (++consecutive_errors >= options_.max_consecutive_errors) {
          NODELET_ERROR("UrgDriver: %d consecutive bad scans, re-initialising the device",
                        consecutive_errors);
          client.command("RS", ignored);
          countReconnect();
          return received_any;
        }
        continue;
      }
      consecutive_errors = 0;
      received_any = true;
      const double stamp = clock.stamp(record.timestamp_ms, since_epoch(received),
                                       since_epoch(scip::UrgClient::Clock::now()));
      publish(record, device, request, epoch_ros + ros::Duration(stamp));
    }
    client.command("QT", ignored);
    return received_any;
  }

  void publish(const scip::EchoRecord& record, const scip::DeviceParameters& device,
               const scip::DataRequest& request, const ros::Time& stamp) {
    auto echoes = boost::make_shared<sensor_msgs::MultiEchoLaserScan>();
    echoes->header.stamp = stamp;
    echoes->header.frame_id = options_.frame_id;
    toMultiEchoScan(record, device, request, *echoes);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++scans_published_;
    }
    rate_diagnostic_->tick();
    if (!options_.publish_multiecho) {
      auto scan = boost::make_shared<sensor_msgs::LaserScan>();
      toLaserScan(*echoes, EchoSelection::kFirst, *scan);
      scan_pub_.publish(boost::shared_ptr<const sensor_msgs::LaserScan>(scan));
      return;
    }
    const auto publishSelection = [&](ros::Publisher& pub, EchoSelection selection) {
      if (pub.getNumSubscribers() == 0) return;
      auto scan = boost::make_shared<sensor_msgs::LaserScan>();
      toLaserScan(*echoes, selection, *scan);
      pub.publish(boost::shared_ptr<const sensor_msgs::LaserScan>(scan));
    };
    publishSelection(first_pub_, EchoSelection::kFirst);
    publishSelection(last_pub_, EchoSelection::kLast);
    publishSelection(most_intense_pub_, EchoSelection::kMostIntense);
    echoes_pub_.publish(boost::shared_ptr<const sensor_msgs::MultiEchoLaserScan>(echoes));
  }

  void setConnection(bool connected, const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    connected_ = connected;
    connection_message_ = message;
  }
  void countError(const std::string& error) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++scan_errors_;
    last_error_ = error;
  }
  void countReconnect() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++reconnects_;
  }

  void connectionStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.summary(connected_ ? diagnostic_msgs::DiagnosticStatus::OK
                              : diagnostic_msgs::DiagnosticStatus::ERROR,
                   connected_ ? "streaming" : "not connected");
    status.add("Address", address());
    status.add("State", connection_message_);
    status.add("Reconnects", reconnects_);
  }
  void deviceStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool one_echo = !streaming_command_.empty() && streaming_command_[0] == 'M';
    if (device_info_.empty())
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no device information yet");
    else if (one_echo && options_.publish_multiecho)
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     device_.model + ": no multi-echo, one echo per beam");
    else
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, device_.model);
    status.add("Command", streaming_command_);
    status.add("Echoes per beam", streaming_command_.empty() ? "" : one_echo ? "1" : "up to 3");
    for (const auto& command : device_info_) {
      for (const auto& value : command.second)
        status.add(command.first + " " + value.first, value.second);
    }
  }
  void errorStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t total = scans_published_ + scan_errors_;
    const double share = total > 0 ? static_cast<double>(scan_errors_) / total : 0.0;
    status.summary(share > 0.1 ? diagnostic_msgs::DiagnosticStatus::WARN
                               : diagnostic_msgs::DiagnosticStatus::OK,
                   scan_errors_ == 0 ? "no errors" : "dropped scans with errors");
    status.add("Scans published", scans_published_);
    status.add("Scans dropped", scan_errors_);
    status.add("Last error", last_error_);
  }

  UrgDriverOptions options_;
  ros::Publisher echoes_pub_, first_pub_, last_pub_, most_intense_pub_, scan_pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<diagnostic_updater::HeaderlessTopicDiagnostic> rate_diagnostic_;
  double expected_rate_ = 40.0;
  ros::WallTimer diagnostics_timer_;
  std::thread thread_;
  std::atomic<bool> running_{false};

  std::mutex mutex_;  // guards the diagnostics state below
  bool connected_ = false;
  std::string connection_message_ = "starting";
  std::map<std::string, std::map<std::string, std::string>> device_info_;
  scip::DeviceParameters device_;
  std::string streaming_command_;  // MD ME ND NE, as the device accepted it
  uint64_t scans_published_ = 0;
  uint64_t scan_errors_ = 0;
  uint64_t reconnects_ = 0;
  std::string last_error_;
};

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::UrgDriverNodelet, nodelet::Nodelet)
