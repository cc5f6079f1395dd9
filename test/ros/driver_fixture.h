// The fixture of the driver rostests: an emulator the test runs in-process (so that it can stop,
// restart and corrupt the device at will) and a recording of what the driver publishes.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "reflection_classifier/emulator/emulator.h"

class EmulatedDriverTest : public ::testing::Test {
 protected:
  // Starts the emulator as `options.device` on experiment1 and subscribes to the driver.
  void start(const reflection_classifier::emulator::EmulatorOptions& options) {
    options_ = options;
    model_ = std::make_shared<reflection_classifier::emulator::ScannerModel>(
        reflection_classifier::emulator::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"),
        1, options.device.parameters);
    startEmulator();
    sub_ = nh_.subscribe("echoes", 100, &EmulatedDriverTest::onScan, this);
    first_sub_ = nh_.subscribe("first", 100, &EmulatedDriverTest::onFirst, this);
    diag_sub_ = nh_.subscribe("diagnostics", 100, &EmulatedDriverTest::onDiagnostics, this);
  }
  // The emulator's observer and the subscriptions end before the members they use go.
  void TearDown() override {
    if (emulator_) emulator_->stop();
    sub_.shutdown();
    first_sub_.shutdown();
    diag_sub_.shutdown();
  }

  void startEmulator() {
    emulator_ = std::make_unique<reflection_classifier::emulator::ScipEmulator>(model_, options_);
    emulator_->setObserver([this](const reflection_classifier::emulator::SimulatedScan& scan,
                                  const reflection_classifier::scip::DataRequest&) {
      std::lock_guard<std::mutex> lock(mutex_);
      served_poses_.push_back(scan.sensor_pose);
    });
    std::string error;
    ASSERT_TRUE(emulator_->start(error)) << error;
  }

  size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return scans_.size();
  }
  bool waitFor(size_t scans, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      if (count() >= scans) return true;
      ros::WallDuration(0.005).sleep();
    }
    return false;
  }
  void clearRecording() {
    std::lock_guard<std::mutex> lock(mutex_);
    scans_.clear();
    arrivals_.clear();
    served_poses_.clear();
  }

  ros::NodeHandle nh_;
  reflection_classifier::emulator::EmulatorOptions options_;
  std::shared_ptr<reflection_classifier::emulator::ScannerModel> model_;
  std::unique_ptr<reflection_classifier::emulator::ScipEmulator> emulator_;
  std::mutex mutex_;  // guards the recording below
  std::vector<sensor_msgs::MultiEchoLaserScan::ConstPtr> scans_;
  std::vector<ros::WallTime> arrivals_;
  std::vector<reflection_classifier::Pose2D> served_poses_;
  std::string device_message_;  // the driver's "Device" diagnostic
  std::atomic<int> dropped_reported_{0};
  std::atomic<int> first_count_{0};

 private:
  void onScan(const sensor_msgs::MultiEchoLaserScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    scans_.push_back(msg);
    arrivals_.push_back(ros::WallTime::now());
  }
  void onFirst(const sensor_msgs::LaserScan::ConstPtr&) { ++first_count_; }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& status : msg->status) {
      if (status.name.find("Device") != std::string::npos) device_message_ = status.message;
      for (const auto& kv : status.values) {
        if (kv.key == "Scans dropped")
          dropped_reported_ = std::max(dropped_reported_.load(), std::stoi(kv.value));
      }
    }
  }

  ros::Subscriber sub_, first_sub_, diag_sub_;
};
