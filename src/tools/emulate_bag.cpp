// Records an emulator run straight into a bag, without a roscore: MultiEchoLaserScan on
// /echoes, tf (odom->base_link with drift, map->odom truth), tf_static (base_link->laser) and
// the truth on /ground_truth/classified. Deterministic for world and seed. With --urdf the
// laser mount (base_link -> laser) is the URDF's instead of the world file's.
//
//   emulate_bag WORLD.yaml OUT.bag [--scans N] [--every K] [--seed S] [--no-tf | --no-truth-tf]
//               [--bz2] [--urdf ROBOT.urdf]
//   emulate_bag --initial-pose WORLD.yaml [--urdf ROBOT.urdf]   prints the first sensor pose
#include <geometry_msgs/TransformStamped.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/io/laser_mount.h"
#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: emulate_bag WORLD.yaml OUT.bag [--scans N] [--every K] [--seed S]\n"
               "                   [--no-tf | --no-truth-tf] [--bz2] [--urdf ROBOT.urdf]\n"
               "  --every K      write every K-th of the N scans (small bags of a long drive)\n"
               "  --no-truth-tf  odom->base_link only, no map->odom (a mapper provides it)\n"
               "  --bz2          compress the bag\n"
               "  --urdf F       the laser mount (links base_link, laser) from the robot's URDF\n"
               "       emulate_bag --initial-pose WORLD.yaml [--urdf ROBOT.urdf]\n");
  return 2;
}

// The world of `path` with the mount of the URDF at `urdf` (none for ""); exits on an error.
rc::emulator::World loadWorld(const char* path, const std::string& urdf, double& height) {
  rc::emulator::World world;
  try {
    world = rc::emulator::loadWorld(path);
  } catch (const rc::emulator::WorldError& e) {
    std::fprintf(stderr, "emulate_bag: %s\n", e.what());
    std::exit(1);
  }
  height = 0.0;
  if (urdf.empty()) return world;
  rc::LaserMount mount;
  std::string error;
  if (!rc::laserMountFromUrdfFile(urdf, "base_link", "laser", mount, error)) {
    std::fprintf(stderr, "emulate_bag: %s\n", error.c_str());
    std::exit(1);
  }
  world.sensor = {mount.pose.x, mount.pose.y, mount.pose.yaw};
  height = mount.height;
  return world;
}

}  // namespace

int main(int argc, char** argv) {
  if ((argc == 3 || (argc == 5 && !std::strcmp(argv[3], "--urdf"))) &&
      !std::strcmp(argv[1], "--initial-pose")) {
    double height;
    const rc::emulator::ScannerModel model(loadWorld(argv[2], argc == 5 ? argv[4] : "", height), 0);
    const rc::Pose2D pose = model.sensorPoseOf(model.basePoseAt(0.0));
    std::printf("[%.4f, %.4f, %.6f]\n", pose.x, pose.y, pose.yaw);
    return 0;
  }
  if (argc < 3) return usage();
  int scans = 1000;
  long seed = -1;
  int every = 1;
  bool with_tf = true, with_truth_tf = true, compress = false;
  std::string urdf;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scans") && i + 1 < argc) {
      scans = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = std::atol(argv[++i]);
    } else if (!std::strcmp(argv[i], "--every") && i + 1 < argc) {
      every = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--no-tf")) {
      with_tf = false;
    } else if (!std::strcmp(argv[i], "--no-truth-tf")) {
      with_truth_tf = false;
    } else if (!std::strcmp(argv[i], "--bz2")) {
      compress = true;
    } else if (!std::strcmp(argv[i], "--urdf") && i + 1 < argc) {
      urdf = argv[++i];
    } else {
      return usage();
    }
  }
  if (scans < 1 || every < 1) {
    std::fprintf(stderr, "emulate_bag: --scans and --every must be at least 1\n");
    return 1;
  }
  double height;
  const rc::emulator::World world = loadWorld(argv[1], urdf, height);
  const rc::emulator::ScannerModel model(world,
                                         seed >= 0 ? static_cast<uint32_t>(seed) : world.seed);
  rc::emulator::OdometryModel odometry(world.seed + 1);
  rosbag::Bag bag;
  try {
    bag.open(argv[2], rosbag::bagmode::Write);
    if (compress) bag.setCompression(rosbag::compression::BZ2);
  } catch (const rosbag::BagException& e) {
    std::fprintf(stderr, "emulate_bag: cannot write %s: %s\n", argv[2], e.what());
    return 1;
  }
  rc::scip::DataRequest request;
  request.name = "NE";
  const ros::Time start(1000.0);
  const ros::Time static_stamp = start;
  if (with_tf) {
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(rc::toTransformMsg(
        {world.sensor.x, world.sensor.y, world.sensor.yaw}, static_stamp, "base_link", "laser"));
    statics.transforms.back().transform.translation.z = height;
    bag.write("/tf_static", static_stamp, statics);
  }
  for (int i = 0; i < scans; ++i) {
    rc::emulator::SimulatedScan simulated;
    model.scan(static_cast<uint64_t>(i), simulated);
    const ros::Time stamp = start + ros::Duration(simulated.time);
    // Odometry integrates every scan's motion, also of the scans not written.
    const rc::Pose2D odom = odometry.update(simulated.base_pose);
    if (i % every != 0) continue;
    rc::ClassifiedScan truth;
    truth.header.stamp = stamp;
    truth.header.frame_id = "laser";
    truth.scan.header = truth.header;
    rc::toMultiEchoScan(simulated.record, model.spec(), request, truth.scan);
    truth.labels = simulated.labels;
    truth.fixed_frame = "map";
    truth.sensor_pose = rc::toPoseMsg(simulated.sensor_pose);
    bag.write("/echoes", stamp, truth.scan);
    bag.write("/ground_truth/classified", stamp, truth);
    if (with_tf) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(rc::toTransformMsg(odom, stamp, "odom", "base_link"));
      if (with_truth_tf)
        tf.transforms.push_back(
            rc::toTransformMsg(simulated.base_pose.compose(odom.inverse()), stamp, "map", "odom"));
      bag.write("/tf", stamp, tf);
    }
    if ((i + 1) % 200 == 0 || i + 1 == scans)
      std::fprintf(stderr, "\remulate_bag: %d/%d scans", i + 1, scans);
  }
  std::fprintf(stderr, "\n");
  bag.close();
  return 0;
}
