// Hostile inputs, each fed to the tool that reads it: damaged bags, absurd poses, malformed
// parameter and world files. Each must end in a clear error or a clean result that counts what
// it rejected: no abort, no signal, and peak memory under 500 MB.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "malformed_worlds.h"

namespace {

struct Outcome {
  bool exited = false;  // false: killed by a signal (an abort, a crash)
  int status = -1;
  long peak_kb = 0;
  std::string output;
};

// Runs a shell command line with its output in a file; the peak memory is the child's.
Outcome runTool(const std::string& command) {
  const std::string log = ::testing::TempDir() + "/tool_output.txt";
  Outcome o;
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string line = "exec " + command + " >" + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  o.exited = WIFEXITED(status);
  o.status = o.exited ? WEXITSTATUS(status) : -WTERMSIG(status);
  o.peak_kb = usage.ru_maxrss;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  o.output = text.str();
  return o;
}

const std::string kTools = TOOLS_DIR;
const std::string kTmp = ::testing::TempDir();
constexpr long kPeakLimitKb = 500 * 1024;

// The seven floats before the ranges: a byte pattern to find the scans in the bag file.
constexpr float kAngles[7] = {-1.5f, 1.5f, 0.01f, 0.0f, 0.025f, 0.1f, 30.0f};

// A bag of `count` scans of a room, 3 m around, with tf map -> laser; uncompressed, so every
// message's bytes lie in the file as they are serialized.
std::string writeScanBag(const std::string& name, int count) {
  const std::string path = kTmp + "/" + name;
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int i = 0; i < count; ++i) {
    const ros::Time stamp(1000.0 + 0.025 * i);
    sensor_msgs::MultiEchoLaserScan scan;
    scan.header.stamp = stamp;
    scan.header.frame_id = "laser";
    std::memcpy(&scan.angle_min, kAngles, sizeof(kAngles));
    for (int b = 0; b < 301; ++b) {
      sensor_msgs::LaserEcho range, intensity;
      range.echoes = {3.0f + 0.001f * b};
      intensity.echoes = {2000.0f};
      scan.ranges.push_back(range);
      scan.intensities.push_back(intensity);
    }
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = "map";
    t.child_frame_id = "laser";
    t.transform.translation.x = 0.01 * i;
    t.transform.rotation.w = 1.0;
    tf.transforms.push_back(t);
    bag.write("/tf", stamp, tf);
    bag.write("/echoes", stamp, scan);
  }
  return path;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Sets the ranges' length field of scan number `which` to `length`.
std::string withRangesLength(const std::string& bag, int which, uint32_t length) {
  std::string bytes = readBytes(bag);
  const std::string pattern(reinterpret_cast<const char*>(kAngles), sizeof(kAngles));
  size_t at = 0;
  for (int i = 0; i <= which; ++i) at = bytes.find(pattern, i == 0 ? 0 : at + 1);
  EXPECT_NE(at, std::string::npos);
  std::memcpy(&bytes[at + pattern.size()], &length, 4);
  const std::string out = bag + "." + std::to_string(length) + ".bag";
  writeBytes(out, bytes);
  return out;
}

Outcome classify(const std::string& in, const std::string& extra = "") {
  return runTool(kTools + "/classify_bag " + in + " " + kTmp + "/out.bag " + extra);
}

void expectClean(const Outcome& o, const std::string& what) {
  EXPECT_TRUE(o.exited) << what << ": killed by signal " << -o.status << "\n" << o.output;
  EXPECT_LT(o.peak_kb, kPeakLimitKb) << what;
  EXPECT_NE(o.output.find("classify_bag: "), std::string::npos) << what << ": " << o.output;
  const size_t said = std::min(o.output.find("classify_bag: "), o.output.size());
  const std::string first = o.output.substr(said, o.output.find('\n', said) - said);
  std::printf("%-44s exit %d, peak %5.1f MB: %s\n", what.c_str(), o.status, o.peak_kb / 1024.0,
              first.c_str());
}

}  // namespace

TEST(ToolInputs, ArrayLengthsNoScannerSendsAreRejectedBeforeAllocation) {
  const std::string bag = writeScanBag("lengths.bag", 30);
  const Outcome good = classify(bag);
  expectClean(good, "intact bag");
  EXPECT_EQ(good.status, 0);
  for (const uint32_t length : {0xffffffffu, 0x10000000u, 70000u}) {
    const Outcome o = classify(withRangesLength(bag, 7, length));
    expectClean(o, "ranges length " + std::to_string(length));
    EXPECT_EQ(o.status, 0) << o.output;  // the other 29 scans are classified
    EXPECT_NE(o.output.find("30 scans (0 without pose, 1 rejected)"), std::string::npos)
        << o.output;
  }
  // In every scan: the tool says why they were all rejected.
  std::string bytes = readBytes(bag);
  const std::string pattern(reinterpret_cast<const char*>(kAngles), sizeof(kAngles));
  const uint32_t huge = 0x10000000u;
  for (size_t at = bytes.find(pattern); at != std::string::npos; at = bytes.find(pattern, at + 1))
    std::memcpy(&bytes[at + pattern.size()], &huge, 4);
  writeBytes(kTmp + "/all_huge.bag", bytes);
  const Outcome all = classify(kTmp + "/all_huge.bag");
  expectClean(all, "every scan with ranges length 0x10000000");
  EXPECT_EQ(all.status, 1);
  EXPECT_NE(all.output.find("all 30 scans were rejected: ranges claims 268435456 elements"),
            std::string::npos)
      << all.output;
}

TEST(ToolInputs, DamagedAndCutBagsEndInAnError) {
  const std::string bag = writeScanBag("damaged.bag", 30);
  const std::string bytes = readBytes(bag);
  // Cut short at several places, from the header to the index.
  for (const double share : {0.05, 0.3, 0.6, 0.9, 0.99}) {
    const std::string cut = kTmp + "/cut.bag";
    writeBytes(cut, bytes.substr(0, static_cast<size_t>(share * bytes.size())));
    const Outcome o = classify(cut);
    expectClean(o, "cut at " + std::to_string(static_cast<int>(100 * share)) + " %");
    EXPECT_EQ(o.status, 1) << o.output;
  }
  // A damaged stretch of bytes at several places: record headers, lengths, message data.
  for (const double share : {0.001, 0.02, 0.25, 0.5, 0.75, 0.97}) {
    std::string damaged = bytes;
    const size_t at = static_cast<size_t>(share * damaged.size());
    for (size_t k = at; k < std::min(at + 64, damaged.size()); ++k) damaged[k] = '\xff';
    writeBytes(kTmp + "/damaged_chunk.bag", damaged);
    const Outcome o = classify(kTmp + "/damaged_chunk.bag");
    expectClean(o,
                "64 bytes 0xff at " + std::to_string(static_cast<int>(1000 * share)) + " permille");
    EXPECT_TRUE(o.status == 0 || o.status == 1) << o.output;
  }
}

TEST(ToolInputs, ScansOfTheWrongTypeNameTheReason) {
  const std::string path = kTmp + "/laserscan.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    sensor_msgs::LaserScan scan;
    scan.header.frame_id = "laser";
    for (int i = 0; i < 5; ++i) bag.write("/echoes", ros::Time(1000 + i), scan);
  }
  const Outcome o = classify(path, "--map " + kTmp + "/m");
  expectClean(o, "LaserScan on /echoes");
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.output.find("all 5 scans were rejected: not a sensor_msgs/MultiEchoLaserScan but "
                          "sensor_msgs/LaserScan"),
            std::string::npos)
      << o.output;
}

TEST(ToolInputs, InitialPosesOutsideTheGridAreRefused) {
  const std::string bag = writeScanBag("poses.bag", 5);
  for (const char* pose : {"[1e19, 0, 0]", "[1e16, 0, 0]", "[0, -2e5, 0]", "[.nan, 0, 0]"}) {
    const Outcome o = classify(bag, "--map " + kTmp + "/m --initial-pose '" + pose + "'");
    expectClean(o, std::string("--initial-pose ") + pose);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find("--initial-pose"), std::string::npos) << o.output;
  }
}

TEST(ToolInputs, MalformedParameterFilesAreNamed) {
  const std::string bag = writeScanBag("params.bag", 5);
  const std::pair<std::string, std::string> files[] = {
      {"- echo_difference\n- 0.05\n", "must hold a map"},
      {"0.05\n", "must hold a map"},
      {"? [a, b]\n: 1\n", ":1: a key must be a name"},
      {"keyframe_distance: -1\n", "keyframe_distance"},
      {"keyframe_angle: .nan\n", "keyframe_angle"},
      {"integrate_distance: .nan\n", "integrate_distance"},
      {"echo_difference: [0.05\n", "bad parameters"},
  };
  int n = 0;
  for (const auto& [text, expected] : files) {
    const std::string path = kTmp + "/params" + std::to_string(n++) + ".yaml";
    writeBytes(path, text);
    const Outcome o = classify(bag, "--params " + path);
    expectClean(o, "--params '" + text.substr(0, text.find('\n')) + "'");
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_NE(o.output.find(expected), std::string::npos) << text << " gave " << o.output;
  }
  const Outcome dir = classify(bag, "--params " + kTmp);
  expectClean(dir, "--params DIRECTORY");
  EXPECT_EQ(dir.status, 1);
  EXPECT_NE(dir.output.find("a directory, not a file"), std::string::npos) << dir.output;
}

TEST(ToolInputs, MalformedWorldFilesNameFileAndLine) {
  auto worlds = reflection_classifier::testing::malformedWorlds();
  worlds.emplace_back("segments: [\n", ":2: end of sequence flow not found");
  for (const auto& [text, expected] : worlds) {
    const std::string path = kTmp + "/world.yaml";
    writeBytes(path, text);
    const Outcome o = runTool(kTools + "/emulate_bag " + path + " " + kTmp + "/w.bag --scans 3");
    EXPECT_TRUE(o.exited) << o.output;
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_LT(o.peak_kb, kPeakLimitKb);
    EXPECT_NE(o.output.find(path + expected), std::string::npos) << text << " gave " << o.output;
  }
}
