// classify_bag end to end on bags written by emulate_bag, and its error exits.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/evaluation/trajectory_error.h"
#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/tsd_mapper.h"
#include "tool_run.h"

namespace rc = reflection_classifier;

namespace {

using Result = rc::testing::ToolResult;

Result run(const std::string& command) { return rc::testing::runTool(command); }

const std::string kTools = TOOLS_DIR;
const std::string kTmp = ::testing::TempDir();

std::string emulate(const std::string& world, int scans, const std::string& extra = "") {
  // One bag per world and options, named by both (options that hold paths included).
  std::string suffix = extra;
  for (char& c : suffix)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  const std::string bag = kTmp + "/" + world + suffix + ".bag";
  const Result r = rc::testing::emulateBag(kTools, std::string(WORLDS_DIR) + "/" + world + ".yaml",
                                           bag, scans, extra);
  EXPECT_EQ(r.status, 0) << r.output;
  return bag;
}

// The emulator's truth of every scan in a bag, by stamp.
std::map<uint64_t, rc::ClassifiedScan::ConstPtr> readTruth(const std::string& path) {
  rosbag::Bag bag(path);
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/ground_truth/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    truth[msg->header.stamp.toNSec()] = msg;
  }
  return truth;
}

}  // namespace

TEST(ClassifyBag, MirrorWorldEndToEnd) {
  const std::string in = emulate("drive_by_mirror", 1100);
  const std::string out = kTmp + "/drive_by_mirror_out.bag",
                    report = kTmp + "/drive_by_mirror.yaml";
  const Result r = run(kTools + "/classify_bag " + in + " " + out + " --report " + report);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("100%"), std::string::npos) << "no progress shown: " << r.output;

  rosbag::Bag out_bag(out);
  const std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth = readTruth(in);
  size_t pre = 0, post = 0;
  rc::evaluation::LabelScores scores;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/prefilter/classified"))) {
    ASSERT_TRUE(truth.count(m.instantiate<rc::ClassifiedScan>()->header.stamp.toNSec()));
    ++pre;
  }
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    const auto it = truth.find(msg->header.stamp.toNSec());
    ASSERT_NE(it, truth.end());
    ASSERT_EQ(it->second->labels.size(), msg->labels.size());
    for (size_t k = 0; k < msg->labels.size(); ++k)
      scores.add(it->second->labels[k], msg->labels[k]);
    ++post;
  }
  EXPECT_EQ(pre, truth.size());
  EXPECT_EQ(post, truth.size());
  ASSERT_GT(scores.phantoms_labelled.total, 1000u);
  const double phantoms_valid = 1.0 - scores.phantoms_labelled.value();
  std::printf("classify_bag: %zu scans, phantoms left VALID %.4f\n", post, phantoms_valid);
  EXPECT_LE(phantoms_valid, 0.005);

  size_t mirrors = 0;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/surfaces"))) {
    // The message is kept: a range-for over a temporary's member would outlive it.
    const auto surfaces = m.instantiate<rc::ReflectiveSurfaceArray>();
    for (const auto& s : surfaces->surfaces) mirrors += s.material == rc::ReflectiveSurface::MIRROR;
  }
  EXPECT_EQ(mirrors, 1u);
  std::ifstream file(report);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("material: MIRROR"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("reflection_fit"), std::string::npos);
}

// Phantoms the pre-filter types in the bag's first `scans` scans.
size_t typedEarly(const std::string& path, size_t scans) {
  rosbag::Bag bag(path);
  size_t typed = 0, seen = 0;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/prefilter/classified"))) {
    if (seen++ == scans) break;
    // The message is kept: a range-for over a temporary's member would outlive it.
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    for (uint8_t label : msg->labels) typed += label == rc::kMirrorAffected;
  }
  return typed;
}

// The report of one pass is the known surfaces of the next: the pre-filter then types the
// mirror's phantoms from the first scan on, and the mirror keeps its id.
TEST(ClassifyBag, KnownSurfacesFromAReport) {
  const std::string in = emulate("drive_by_mirror", 1100);
  const std::string first = kTmp + "/known_first.bag", second = kTmp + "/known_second.bag",
                    report = kTmp + "/known_first.yaml", again = kTmp + "/known_second.yaml";
  Result r = run(kTools + "/classify_bag " + in + " " + first + " --report " + report);
  ASSERT_EQ(r.status, 0) << r.output;
  r = run(kTools + "/classify_bag " + in + " " + second + " --surfaces " + report + " --report " +
          again);
  ASSERT_EQ(r.status, 0) << r.output;
  const size_t without = typedEarly(first, 100), with = typedEarly(second, 100);
  std::printf(
      "first 100 scans: %zu phantoms typed by the pre-filter with the report, %zu "
      "without\n",
      with, without);
  EXPECT_EQ(without, 0u);
  EXPECT_GT(with, 500u);
  const YAML::Node a = YAML::LoadFile(report)["surfaces"], b = YAML::LoadFile(again)["surfaces"];
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0]["id"].as<int>(), a[0]["id"].as<int>());
  EXPECT_EQ(b[0]["material"].as<std::string>(), "MIRROR");
}

// Sensor poses of /postfilter/classified against the bag's truth: RMS in the plane, the height.
struct PoseCheck {
  size_t compared = 0;
  double rms = 0.0, lowest = 1e9, highest = -1e9;
};
PoseCheck posesAgainstTruth(const std::string& in, const std::string& out) {
  const std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth = readTruth(in);
  rosbag::Bag bag(out);
  PoseCheck check;
  rc::evaluation::TrajectoryError trajectory;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/postfilter/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    const auto it = truth.find(msg->header.stamp.toNSec());
    if (it == truth.end()) continue;
    const auto& p = msg->sensor_pose.position;
    trajectory.add(rc::fromPoseMsg(msg->sensor_pose), rc::fromPoseMsg(it->second->sensor_pose));
    check.lowest = std::min(check.lowest, p.z);
    check.highest = std::max(check.highest, p.z);
  }
  check.compared = trajectory.poses();
  check.rms = check.compared ? trajectory.rms() : 1e9;
  return check;
}

// The laser moved in the URDF: the emulated bag, classify_bag's poses with tf and with --map
// follow it, at its height; a URDF without the laser link is refused with the link's name.
TEST(ClassifyBag, PosesFollowTheUrdfMount) {
  const std::string urdf = std::string(WORLDS_DIR) + "/../test/ros/moved_mount.urdf";
  const std::string with_tf = emulate("drive_by_mirror", 400, "--urdf " + urdf);
  const std::string out = kTmp + "/urdf_tf_out.bag";
  Result r = run(kTools + "/classify_bag " + with_tf + " " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const PoseCheck tf_poses = posesAgainstTruth(with_tf, out);
  const std::string without_tf = emulate("drive_by_mirror", 400, "--no-tf --urdf " + urdf);
  r = run(kTools + "/emulate_bag --initial-pose " + WORLDS_DIR + "/drive_by_mirror.yaml --urdf " +
          urdf);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string start = r.output.substr(0, r.output.find('\n'));
  const std::string mapped = kTmp + "/urdf_map_out.bag";
  r = run(kTools + "/classify_bag " + without_tf + " " + mapped + " --map " + kTmp +
          "/urdf_map --urdf " + urdf + " --initial-pose \"" + start + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  const PoseCheck map_poses = posesAgainstTruth(without_tf, mapped);
  std::printf(
      "moved mount: with tf %zu poses, RMS %.4f m, height %.3f..%.3f; with --map %zu "
      "poses, RMS %.4f m, height %.3f..%.3f\n",
      tf_poses.compared, tf_poses.rms, tf_poses.lowest, tf_poses.highest, map_poses.compared,
      map_poses.rms, map_poses.lowest, map_poses.highest);
  EXPECT_GT(tf_poses.compared, 100u);
  EXPECT_LT(tf_poses.rms, 1e-3);
  EXPECT_NEAR(tf_poses.lowest, 0.42, 1e-6);
  EXPECT_NEAR(tf_poses.highest, 0.42, 1e-6);
  EXPECT_GT(map_poses.compared, 100u);
  EXPECT_LT(map_poses.rms, 0.03);
  EXPECT_NEAR(map_poses.lowest, 0.42, 1e-6);
  EXPECT_NEAR(map_poses.highest, 0.42, 1e-6);

  std::ofstream(kTmp + "/no_laser.urdf")
      << "<robot name=\"bare\"><link name=\"base_link\"/></robot>\n";
  r = run(kTools + "/emulate_bag " + WORLDS_DIR + "/drive_by_mirror.yaml " + kTmp +
          "/no_laser.bag --scans 5 --urdf " + kTmp + "/no_laser.urdf");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("has no link 'laser'"), std::string::npos) << r.output;
  r = run(kTools + "/classify_bag " + without_tf + " " + kTmp + "/t.bag --map " + kTmp +
          "/t_map --urdf " + kTmp + "/no_laser.urdf");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("has no link 'laser'"), std::string::npos) << r.output;
}

// A bag without tf: the mapper's poses feed the post-filter, and the map it writes from the
// final labels has none of the phantom room the first echoes put behind the mirror.
TEST(ClassifyBag, MapsABagWithoutTf) {
  const std::string in = emulate("drive_by_mirror", 1100, "--no-tf");
  const Result initial =
      run(kTools + "/emulate_bag --initial-pose " + WORLDS_DIR + "/drive_by_mirror.yaml");
  ASSERT_EQ(initial.status, 0) << initial.output;
  const std::string out = kTmp + "/mapped_out.bag", prefix = kTmp + "/mapped";
  const Result r =
      run(kTools + "/classify_bag " + in + " " + out + " --map " + prefix + " --initial-pose \"" +
          initial.output.substr(0, initial.output.find('\n')) + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("100%"), std::string::npos) << "no progress shown: " << r.output;

  rosbag::Bag out_bag(out);
  const std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth = readTruth(in);
  ASSERT_EQ(truth.size(), 1100u);

  // Trajectory: one row per scan, against the emulator's sensor poses.
  std::ifstream csv(prefix + "_trajectory.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "stamp_ns,x,y,yaw");
  rc::evaluation::TrajectoryError trajectory;
  while (std::getline(csv, line)) {
    unsigned long long stamp = 0;
    double x = 0, y = 0, yaw = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%llu,%lf,%lf,%lf", &stamp, &x, &y, &yaw), 4) << line;
    const auto it = truth.find(stamp);
    ASSERT_NE(it, truth.end()) << line;
    const rc::Pose2D expected = rc::fromPoseMsg(it->second->sensor_pose);
    trajectory.add({x, y, yaw}, expected);
  }
  ASSERT_EQ(trajectory.poses(), truth.size());
  const double rms = trajectory.rms(), largest = trajectory.largest();
  std::printf("classify_bag --map: trajectory RMS %.1f mm, largest %.1f mm\n", 1000 * rms,
              1000 * largest);
  EXPECT_LT(rms, 0.03);
  EXPECT_LT(largest, 0.06);

  // Labels on the mapper's poses: the phantoms go as they do on the emulator's tf.
  size_t mirrors = 0;
  rc::evaluation::LabelScores scores;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    const auto& expected = truth.at(msg->header.stamp.toNSec())->labels;
    ASSERT_EQ(expected.size(), msg->labels.size());
    for (size_t k = 0; k < msg->labels.size(); ++k) scores.add(expected[k], msg->labels[k]);
  }
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/surfaces"))) {
    const auto surfaces = m.instantiate<rc::ReflectiveSurfaceArray>();
    for (const auto& s : surfaces->surfaces) mirrors += s.material == rc::ReflectiveSurface::MIRROR;
  }
  ASSERT_GT(scores.phantoms_labelled.total, 1000u);
  const double phantoms_valid = 1.0 - scores.phantoms_labelled.value();
  std::printf("classify_bag --map: phantoms left VALID %.4f\n", phantoms_valid);
  EXPECT_LE(phantoms_valid, 0.005);
  EXPECT_EQ(mirrors, 1u);

  // The written map against a map of the first echoes on the same poses.
  rc::OccupancyMap map;
  std::string error;
  ASSERT_TRUE(rc::loadMapFiles(prefix + ".yaml", map, error)) << error;
  std::ifstream png(prefix + ".png");
  EXPECT_TRUE(png.good()) << "no " << prefix << ".png";
  rc::TsdGrid first_echoes;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/classified"))) {
    const auto msg = m.instantiate<rc::ClassifiedScan>();
    rc::EchoScan scan;
    ASSERT_TRUE(rc::fromMultiEchoScan(msg->scan, scan, error)) << error;
    first_echoes.integrate(rc::mappingScan(scan, std::vector<uint8_t>(scan.returns(), rc::kValid)),
                           rc::fromPoseMsg(msg->sensor_pose));
  }
  // Phantom cells: occupied, off the world, behind the mirror (y < 0 between x = 4 and 7.2 m;
  // the aisle there is real). Both maps have other off-world cells as well (mixed pixels at
  // edges, the band of far grazing walls).
  const rc::emulator::World world = rc::emulator::loadWorld(WORLDS_DIR "/drive_by_mirror.yaml");
  const auto phantomCells = [&](const rc::OccupancyMap& m) {
    size_t count = 0;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const Eigen::Vector2d p(m.origin_x + (x + 0.5) * m.resolution,
                                m.origin_y + (y + 0.5) * m.resolution);
        count += m.cells[static_cast<size_t>(y) * m.width + x] == 100 && p.y() < 0.0 &&
                 p.x() > 4.0 && p.x() < 7.2 && rc::evaluation::distanceToWorld(world, p) > 0.1;
      }
    return count;
  };
  const rc::OccupancyMap raw = rc::toOccupancy(first_echoes);
  const rc::evaluation::MapScore raw_score = rc::evaluation::scoreMap(raw, world);
  const rc::evaluation::MapScore refined_score = rc::evaluation::scoreMap(map, world);
  std::printf(
      "classify_bag --map: phantom cells behind the mirror %zu (first echoes %zu); off-world "
      "cells %zu of %zu (first echoes %zu of %zu)\n",
      phantomCells(map), phantomCells(raw), refined_score.off_world, refined_score.occupied,
      raw_score.off_world, raw_score.occupied);
  EXPECT_GT(phantomCells(raw), 100u);
  EXPECT_LE(phantomCells(map), 5u);
  EXPECT_LT(refined_score.off_world, raw_score.off_world / 2);
  EXPECT_GT(refined_score.occupied, raw_score.occupied / 2);

  const Result no_map = run(kTools + "/classify_bag " + in + " " + out + " --initial-pose 1,2,3");
  EXPECT_EQ(no_map.status, 2);
  EXPECT_NE(no_map.output.find("--initial-pose needs --map"), std::string::npos) << no_map.output;
  const Result bad_pose = run(kTools + "/classify_bag " + in + " " + out + " --map " + prefix +
                              " --initial-pose '[1, 2]'");
  EXPECT_EQ(bad_pose.status, 2);
  EXPECT_NE(bad_pose.output.find("three finite numbers"), std::string::npos) << bad_pose.output;
}

namespace {

// classify_bag IN OUT with `options` fails, saying `message`.
void expectRefused(const std::string& in, const std::string& options, const std::string& message) {
  const Result r = run(kTools + "/classify_bag " + in + " " + kTmp + "/refused.bag " + options);
  EXPECT_NE(r.status, 0) << options;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
}

}  // namespace

TEST(ClassifyBag, ClearErrors) {
  expectRefused("/nonexistent.bag", "", "cannot read /nonexistent.bag");
  const std::string in = emulate("drive_by", 20);
  expectRefused(in, "--echoes-topic /scan", "no messages on /scan");
  expectRefused(emulate("drive_by", 20, "--no-tf"), "", "needs --map");

  std::ofstream(kTmp + "/prefilter.yaml") << "echo_difference: 0.05\nechodiff: 3\n";
  expectRefused(in, "--params " + kTmp + "/prefilter.yaml",
                "prefilter.yaml:2: unknown key 'echodiff'");
  std::ofstream(kTmp + "/bad_surfaces.yaml")
      << "surfaces:\n  - {id: 1, material: MIRROR, start: [0, 0]}\n";
  expectRefused(in, "--surfaces " + kTmp + "/bad_surfaces.yaml",
                "bad_surfaces.yaml: surfaces[0].end: missing");
  std::ofstream(kTmp + "/odom_surfaces.yaml")
      << "frame_id: odom\nsurfaces:\n  - {id: 1, material: MIRROR, start: [0, 0], end: [1, 0]}\n";
  expectRefused(in, "--surfaces " + kTmp + "/odom_surfaces.yaml",
                "are in frame 'odom', not in 'map'");
}
