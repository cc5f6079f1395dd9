// Writes the fuzz targets' seed corpora, made by the project's own encoder and emulator:
// SCIP replies the emulator sends, command sessions a driver sends, the shipped worlds and
// parameter files, and emulated scans in the scan-path target's byte form.
//
//   make_seeds OUT_DIR   (one directory per target below it)
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "reflection_classifier/emulator/emulator.h"
#include "reflection_classifier/ros/conversions.h"
#include "scan_bytes.h"

namespace rc = reflection_classifier;
namespace em = reflection_classifier::emulator;

namespace {

void write(const std::string& dir, const std::string& name, const std::string& bytes) {
  mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every `stride`-th beam of an emulated scan, as the scan path's input.
rc::fuzzing::FuzzScan emulatedScan(const em::ScannerModel& model, uint64_t index, int stride) {
  em::SimulatedScan simulated;
  model.scan(index, simulated);
  rc::scip::DataRequest full;
  full.name = "HE";
  sensor_msgs::MultiEchoLaserScan msg;
  rc::toMultiEchoScan(simulated.record, model.spec(), full, msg);
  rc::fuzzing::FuzzScan s;
  s.scan = msg;
  s.scan.ranges.clear();
  s.scan.intensities.clear();
  s.scan.angle_increment = msg.angle_increment * stride;
  for (size_t i = 0; i < msg.ranges.size(); i += stride) {
    s.scan.ranges.push_back(msg.ranges[i]);
    s.scan.intensities.push_back(msg.intensities[i]);
  }
  s.pose = simulated.sensor_pose;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds OUT_DIR\n");
    return 2;
  }
  const std::string out = argv[1];
  mkdir(out.c_str(), 0755);
  const std::string worlds = WORLDS_DIR, config = SOURCE_DIR "/config";

  auto model =
      std::make_shared<const em::ScannerModel>(em::loadWorld(worlds + "/drive_by.yaml"), 1);
  em::ScipEmulator emulator(model, em::EmulatorOptions());

  // What a driver sends, one session per file, and the replies it gets.
  const std::vector<std::string> sessions = {
      "SCIP2.0\nVV\nPP\nII\n",     "BM\nGE0000108001\nQT\n", "BM\nHE0000108002;tag\n",
      "BM\nGD0100050003\n",        "BM\nHD0000108001\n",     "ME0000108001000\nQT\n",
      "MD0000108001105;a\n",       "TM0\nTM1\nTM2\n",        "RS\nRT\n",
      "BM\nGE0540054001\nII\nQT\n"};
  int n = 0;
  for (const std::string& session : sessions) {
    write(out + "/emulator_commands", std::to_string(n++), session);
    std::istringstream lines(session);
    for (std::string line; std::getline(lines, line);) {
      const std::string reply = emulator.reply(line);
      write(out + "/scip_reply", std::to_string(n++) + "_" + line.substr(0, 2), reply);
    }
  }
  const char* world_files[] = {"drive_by",    "drive_by_mirror", "museum",
                               "experiment1", "corridor",        "hall"};
  for (const char* w : world_files) write(out + "/world", w, readFile(worlds + "/" + w + ".yaml"));
  // fuzz_params' first byte names the file (1, 2, 3: the components' own).
  const char* components[] = {"prefilter", "postfilter", "tsd_mapper"};
  for (int c = 0; c < 3; ++c)
    write(out + "/params", components[c],
          std::string(1, static_cast<char>(c + 1)) +
              readFile(config + "/" + components[c] + ".yaml"));

  // Scans along the drive-by: with tf poses, with odometry for the mapper, thinned and full.
  const std::vector<std::pair<int, int>> shapes = {{16, 4}, {8, 2}, {2, 1}};
  for (const auto& [scans, stride] : shapes) {
    for (const bool mapping : {false, true}) {
      std::string bytes(1, mapping ? '\1' : '\0');
      rc::Pose2D previous;
      for (int i = 0; i < scans; ++i) {
        rc::fuzzing::FuzzScan s = emulatedScan(*model, 20 * i, stride);
        if (mapping) {
          const rc::Pose2D pose = *s.pose;
          s.odometry = previous.inverse().compose(pose);
          s.pose.reset();
          previous = pose;
        }
        bytes += rc::fuzzing::encodeScan(s);
      }
      write(out + "/scan_path",
            std::to_string(scans) + "x" + std::to_string(stride) + (mapping ? "_map" : "_tf"),
            bytes);
    }
  }
  std::printf("make_seeds: corpora in %s\n", out.c_str());
  return 0;
}
