// Options of the UrgDriver: connection (TCP or serial), field of view, echoes and timing. Their
// numeric ranges are in the core's table (parameters.h); the nodelet reads them through it.
// Plain data beside the other options structs, so the parameter tables need nothing of the SCIP
// library. ROS-free.
#pragma once

#include <cmath>
#include <string>

namespace reflection_classifier {

struct UrgDriverOptions {
  std::string ip_address = "192.168.0.10";
  int ip_port = 10940;
  std::string serial_port;   // a serial or USB device (/dev/ttyACM0); empty: TCP
  int serial_baud = 115200;  // RS-232 rate; USB devices ignore it
  std::string frame_id = "laser";
  double angle_min = -3.0 * M_PI / 4.0;  // rad, clipped to the device's steps
  double angle_max = 3.0 * M_PI / 4.0;
  int cluster = 1;  // adjacent steps merged into one beam
  int skip = 0;     // scans skipped between two sent
  bool publish_intensity = true;
  bool publish_multiecho = true;
  double time_offset = 0.0;  // s added to every stamp
  bool calibrate_time = false;
  // Stamps from the sensor's clock: a scan delivered late (the network held it back) keeps the
  // time it was taken, where a stamp on receipt puts it beside the odometry of a later pose.
  bool synchronize_time = true;
  double connect_timeout = 1.0;  // s
  double read_timeout = 1.0;     // s
  int max_consecutive_errors = 10;
  double diagnostics_tolerance = 0.05;  // relative deviation of the scan rate
};

}  // namespace reflection_classifier
