// The chain offline on a bag (docs/DESIGN.md section 5): the core's ReflectionChain, the same code
// the nodelets run, in the same order. Reads MultiEchoLaserScan and tf, writes
// /prefilter/classified, /postfilter/classified (final labels, one per input scan, same stamps)
// and /postfilter/surfaces, and a YAML report of the surfaces with their evidence. With --map
// the TSD mapper estimates the poses from the pre-filtered scans (the map pose of tf is not
// used; odometry in tf, odom -> sensor, is, as on the robot, with the TsdMapper's
// MapperScanGate: once odometry was seen a scan without it goes through the pre-filter only)
// and the map rebuilt from the history's final labels is written as PREFIX.pgm/.yaml/.png, the
// poses as PREFIX_trajectory.csv. With --navigation-scan each classified scan also goes out as the
// PostFilter's postfilter/scan LaserScan, from the final labels and surfaces: a bag cleaned for
// a SLAM package that reads one range per beam.
//
//   classify_bag IN.bag OUT.bag [--echoes-topic /echoes] [--fixed-frame map]
//                [--params FILE.yaml]... [--report FILE.yaml] [--surfaces FILE.yaml]
//                [--navigation-scan] [--navigation-topic /postfilter/scan]
//                [--map PREFIX [--initial-pose "[x, y, yaw]"] [--odom-frame odom]
//                 [--urdf ROBOT.urdf]]
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/chain.h"
#include "reflection_classifier/io/laser_mount.h"
#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/io/params_file.h"
#include "reflection_classifier/io/surface_file.h"
#include "reflection_classifier/mapper_scan_gate.h"
#include "reflection_classifier/navigation_scan.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/navigation_scan_msg.h"
#include "reflection_classifier/ros/wire_checks.h"

namespace rc = reflection_classifier;

namespace {

struct Arguments {
  std::string in, out, echoes_topic = "/echoes", fixed_frame = "map", report, surfaces, map,
                       odom_frame = "odom", urdf, navigation_topic = "/postfilter/scan";
  bool navigation_scan = false;
  std::vector<std::string> params;
  rc::Pose2D initial_pose;  // of the sensor in the map at the first scan, with --map
};

const char* const kUsage =
    "usage: classify_bag IN.bag OUT.bag [--echoes-topic T] [--fixed-frame F]\n"
    "                    [--params FILE.yaml]... [--report FILE.yaml] [--surfaces FILE.yaml]\n"
    "                    [--navigation-scan] [--navigation-topic T]\n"
    "                    [--map PREFIX [--initial-pose \"[x, y, yaw]\"] [--odom-frame F]\n"
    "                     [--urdf ROBOT.urdf]]\n"
    "  --params        parameters; repeatable. A file named after a component (as\n"
    "                  config/prefilter.yaml, postfilter.yaml, tsd_mapper.yaml) sets that\n"
    "                  component with its keys; sections prefilter:, postfilter:, tsd_mapper:\n"
    "                  in any file set one each\n"
    "  --surfaces      known surfaces (a report or a PostFilter save_surfaces file): labels\n"
    "                  from the first scan on; the runs refine them and keep their ids\n"
    "  --navigation-scan  also write each classified scan as the PostFilter's navigation\n"
    "                  LaserScan (nearest real obstacle per beam, glass and mirrors as\n"
    "                  obstacles) on /postfilter/scan, or on --navigation-topic T\n"
    "  --map PREFIX    poses from the TSD mapper instead of tf; writes PREFIX.pgm, .yaml, .png\n"
    "                  (the map from the final labels) and PREFIX_trajectory.csv\n"
    "  --initial-pose  the sensor's pose in the map at the first scan (default [0, 0, 0])\n"
    "  --urdf          the robot's URDF: with --map the written poses get the height of the\n"
    "                  laser link (the scans' frame) above base_link (with tf, tf's)\n"
    "  --odom-frame    odometry frame in the bag's tf the mapper predicts from (default odom;\n"
    "                  \"\" for none)";

[[noreturn]] void fail(const std::string& message, int code = 1) {
  std::fprintf(stderr, "classify_bag: %s\n", message.c_str());
  std::exit(code);
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  std::vector<std::string> positional;
  std::string initial_pose;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(arg + " needs a value", 2);
      return argv[++i];
    };
    if (arg == "--echoes-topic")
      a.echoes_topic = value();
    else if (arg == "--fixed-frame")
      a.fixed_frame = value();
    else if (arg == "--params")
      a.params.push_back(value());
    else if (arg == "--report")
      a.report = value();
    else if (arg == "--surfaces")
      a.surfaces = value();
    else if (arg == "--map")
      a.map = value();
    else if (arg == "--initial-pose")
      initial_pose = value();
    else if (arg == "--odom-frame")
      a.odom_frame = value();
    else if (arg == "--urdf")
      a.urdf = value();
    else if (arg == "--navigation-scan")
      a.navigation_scan = true;
    else if (arg == "--navigation-topic")
      a.navigation_topic = value(), a.navigation_scan = true;
    else if (arg == "-h" || arg == "--help")
      fail(kUsage, 0);
    else if (!arg.empty() && arg[0] == '-')
      fail("unknown option " + arg, 2);
    else
      positional.push_back(arg);
  }
  if (positional.size() != 2) fail(kUsage, 2);
  a.in = positional[0];
  a.out = positional[1];
  if (a.navigation_topic.empty()) fail("--navigation-topic needs a topic name", 2);
  if (!initial_pose.empty()) {
    if (a.map.empty()) fail("--initial-pose needs --map (with tf the bag gives the poses)", 2);
    std::vector<double> xyyaw;
    try {
      xyyaw = YAML::Load(initial_pose).as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      xyyaw.clear();
    }
    if (xyyaw.size() != 3 || !std::isfinite(xyyaw[0] + xyyaw[1] + xyyaw[2]))
      fail(
          "--initial-pose needs \"[x, y, yaw]\" (three finite numbers), not '" + initial_pose + "'",
          2);
    if (!rc::TsdGrid::contains({xyyaw[0], xyyaw[1]}, 1000.0))
      fail("--initial-pose must lie within 99 km of the map origin (the grid's extent), not '" +
               initial_pose + "'",
           2);
    a.initial_pose = {xyyaw[0], xyyaw[1], xyyaw[2]};
  }
  return a;
}

void loadParams(const std::string& path, rc::ChainOptions& options) {
  std::vector<std::string> errors;
  if (rc::loadChainParams(path, options, errors)) return;
  std::string all;
  for (const std::string& e : errors) all += "\n  " + e;
  fail("bad parameters:" + all);
}

// The height of the laser link `laser` above base_link in the URDF at `path`, read once; exits
// naming the link when the URDF cannot give it.
double mountHeight(const std::string& path, const std::string& laser) {
  static std::optional<double> height;
  if (height) return *height;
  rc::LaserMount mount;
  std::string error;
  if (!rc::laserMountFromUrdfFile(path, "base_link", laser, mount, error)) fail("--urdf: " + error);
  height = mount.height;
  return *height;
}

// The known surfaces of `path` (none for ""); their ends must be in `fixed_frame`.
std::vector<rc::GlobalSurface> loadSurfaces(const std::string& path,
                                            const std::string& fixed_frame) {
  if (path.empty()) return {};
  rc::SurfacesFile file;
  std::vector<std::string> errors;
  if (!rc::readSurfacesFile(path, file, errors)) {
    std::string all;
    for (const std::string& e : errors) all += "\n  " + e;
    fail("bad surfaces file:" + all);
  }
  if (!file.frame_id.empty() && file.frame_id != fixed_frame)
    fail("the surfaces of " + path + " are in frame '" + file.frame_id + "', not in '" +
         fixed_frame + "' (--fixed-frame)");
  return file.surfaces;
}

// A message of the bag, its serialized lengths checked before anything is allocated for them.
// False with the reason for a message of another type or a damaged one.
template <class Message>
bool readMessage(const rosbag::MessageInstance& m, uint64_t bag_bytes,
                 bool (*check)(const uint8_t*, size_t, std::string&), Message& msg,
                 std::string& error) {
  if (m.getDataType() != ros::message_traits::datatype<Message>() ||
      m.getMD5Sum() != ros::message_traits::md5sum<Message>()) {
    error = "not a " + std::string(ros::message_traits::datatype<Message>()) + " but " +
            m.getDataType();
    return false;
  }
  const uint32_t size = m.size();
  if (size > bag_bytes) {
    error = "a record claims " + std::to_string(size) + " bytes, more than the whole bag";
    return false;
  }
  std::vector<uint8_t> bytes(size);
  ros::serialization::OStream out(bytes.data(), size);
  m.write(out);
  if (!check(bytes.data(), size, error)) return false;
  ros::serialization::IStream in(bytes.data(), size);
  ros::serialization::deserialize(in, msg);
  return true;
}

void progress(size_t done, size_t total) {
  if (!isatty(STDERR_FILENO) && done != total && done % 500 != 0) return;
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\r[%.*s%*s] %3zu%% %zu/%zu scans", filled, "##############################",
               width - filled, "", total ? 100 * done / total : 100, done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

// The scan's navigation LaserScan on the final surfaces, as the PostFilter publishes it.
void writeNavigationScan(const rc::ClassifiedScan& classified,
                         const std::vector<rc::GlobalSurface>& surfaces,
                         const rc::PostFilterOptions& options, rosbag::Bag& out,
                         const std::string& topic) {
  rc::EchoScan scan;
  std::string error;
  // The scan was read from this message once already.
  if (!rc::fromMultiEchoScan(classified.scan, scan, error)) fail("navigation scan: " + error);
  rc::NavigationScan navigation;
  rc::navigationScan(scan, classified.labels, surfaces, rc::fromPoseMsg(classified.sensor_pose),
                     rc::navigationScanOptions(options), navigation);
  sensor_msgs::LaserScan msg;
  rc::toNavigationScanMsg(classified.header, classified.scan, navigation, msg);
  out.write(topic, classified.header.stamp, msg);
}

// The sensor in `odom_frame` at the scan's stamp from the bag's tf, none without it or for "":
// tf's answer to the TsdMapper, with nothing to wait for. False for a pose that is no pose.
bool odometryAt(const tf2::BufferCore& tf, const std::string& odom_frame,
                const std_msgs::Header& header, std::optional<rc::Pose2D>& odometry,
                std::string& error) {
  odometry.reset();
  if (odom_frame.empty()) return true;
  try {
    odometry = rc::fromPoseMsg(
        rc::toPoseMsg(tf.lookupTransform(odom_frame, header.frame_id, header.stamp).transform));
  } catch (const tf2::TransformException&) {
    return true;
  }
  return rc::checkPose(*odometry, error);
}

}  // namespace

// The bag's messages, read once: scans with their stamps and tf.
int run(const Arguments& args) {
  rc::ChainOptions options;
  for (const std::string& path : args.params) loadParams(path, options);
  const std::vector<rc::GlobalSurface> known = loadSurfaces(args.surfaces, args.fixed_frame);
  const bool mapping = !args.map.empty();

  rosbag::Bag in;
  try {
    in.open(args.in, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    fail("cannot read " + args.in + ": " + e.what());
  }
  // No record of the bag can be larger than the bag (a damaged length field can claim more).
  std::error_code size_error;
  const uint64_t bag_bytes = std::filesystem::file_size(args.in, size_error);
  rosbag::View scan_view(in, rosbag::TopicQuery(args.echoes_topic));
  const size_t total = scan_view.size();
  if (total == 0) {
    std::string topics;
    rosbag::View all(in);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      topics += " " + c->topic + " (" + c->datatype + ")";
    fail("no messages on " + args.echoes_topic + " in " + args.in + "; topics:" + topics);
  }

  // All of tf first: poses (without --map) and odometry (with) are looked up at each stamp.
  const ros::Duration span = scan_view.getEndTime() - scan_view.getBeginTime();
  tf2::BufferCore tf(span + ros::Duration(60.0));
  rosbag::View tf_view(
      in, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static", "tf", "tf_static"}));
  size_t bad_tf = 0;
  std::string tf_error;
  for (const rosbag::MessageInstance& m : tf_view) {
    tf2_msgs::TFMessage msg;
    if (!readMessage(m, bag_bytes, rc::checkTfMessageBytes, msg, tf_error)) {
      ++bad_tf;
      continue;
    }
    const bool is_static = m.getTopic().find("static") != std::string::npos;
    for (const auto& t : msg.transforms) tf.setTransform(t, "bag", is_static);
  }
  if (bad_tf > 0)
    std::fprintf(stderr, "classify_bag: %zu tf messages skipped (last: %s)\n", bad_tf,
                 tf_error.c_str());

  rosbag::Bag out;
  try {
    out.open(args.out, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    fail("cannot write " + args.out + ": " + e.what());
  }

  rc::ReflectionChain chain(options, mapping, args.initial_pose);
  chain.classifier().setSurfaces(known);
  struct Posed {
    rc::ClassifiedScan classified;
    std::shared_ptr<const rc::StoredScan> stored;  // the scan as the history holds it
  };
  std::vector<Posed> posed;
  size_t done = 0, rejected = 0, without_pose = 0, mapped = 0, unregistered = 0, odometry = 0;
  std::string last_pose_error, last_rejection;
  // The TsdMapper's decisions on the bag's tf: no mount to wait for (no tf is sent).
  rc::MapperScanGate gate;
  for (const rosbag::MessageInstance& m : scan_view) {
    progress(++done, total);
    sensor_msgs::MultiEchoLaserScan msg;
    rc::EchoScan scan;
    std::string error;
    if (!readMessage(m, bag_bytes, rc::checkMultiEchoScanBytes, msg, error) ||
        !rc::fromMultiEchoScan(msg, scan, error)) {
      ++rejected;
      last_rejection = error;
      continue;
    }
    const int64_t stamp_ns = static_cast<int64_t>(msg.header.stamp.toNSec());
    // The scan plane's height in the written poses: tf's, or with --map the URDF's mount.
    double height = 0.0;
    rc::ReflectionChain::Step step;
    if (mapping) {
      if (!args.urdf.empty()) height = mountHeight(args.urdf, msg.header.frame_id);
      rc::MapperScanGate::Input input;
      std::optional<rc::MapperScanGate::Decision> decision;  // none: the odometry is no pose
      if (odometryAt(tf, args.odom_frame, msg.header, input.odometry, error))
        decision = gate.decide(input);
      if (input.odometry) ++odometry;
      if (decision && decision->verdict == rc::MapperScanGate::Verdict::kIntegrate) {
        step = chain.process(scan, stamp_ns, std::nullopt, decision->odometry_delta);
      } else {
        ++without_pose;
        last_pose_error = decision ? "no odometry at the stamp" : "odometry: " + error;
        step = chain.prefilterOnly(scan);
      }
    } else {
      std::optional<rc::Pose2D> pose;
      try {
        const geometry_msgs::Transform transform =
            tf.lookupTransform(args.fixed_frame, msg.header.frame_id, msg.header.stamp).transform;
        pose = rc::fromPoseMsg(rc::toPoseMsg(transform));
        height = transform.translation.z;
      } catch (const tf2::TransformException& e) {
        ++without_pose;
        last_pose_error = e.what();
      }
      step = chain.process(scan, stamp_ns, pose);
    }
    rc::ClassifiedScan classified;
    classified.header = msg.header;
    classified.scan = msg;
    classified.labels = step.prefilter_labels;
    classified.sensor_pose.orientation.w = 1.0;  // the pre-filter needs and gives no pose
    out.write("/prefilter/classified", m.getTime(), classified);
    if (!step.posed) continue;
    if (mapping && ++mapped > 1 && !step.registered) ++unregistered;
    classified.fixed_frame = args.fixed_frame;
    classified.sensor_pose = rc::toPoseMsg(step.pose);
    classified.sensor_pose.position.z = height;
    auto stored = rc::StoredScan::fromScan(scan, step.prefilter_labels, step.pose, stamp_ns);
    if (!stored) {
      ++rejected;
      last_rejection = "more than 65535 returns";
      continue;
    }
    posed.push_back({classified, stored});
  }
  if (posed.empty()) {
    if (rejected == total)
      fail("all " + std::to_string(total) + " scans were rejected: " + last_rejection);
    fail("none of the " + std::to_string(total) + " scans has a pose in '" + args.fixed_frame +
         "' (" + last_pose_error + "); a bag without tf needs --map");
  }
  const rc::ClassificationRun final_run = chain.finish();
  const rc::PostFilterOptions& post = options.classifier.postfilter;
  for (Posed& entry : posed) {
    // The final run covered every scan.
    rc::labelAgainstGlobalSurfaces(*entry.stored, final_run.surfaces, post,
                                   final_run.real_returns.get(), rc::PrefilterVerdicts::kDropped,
                                   entry.classified.labels);
    out.write("/postfilter/classified", entry.classified.header.stamp, entry.classified);
    if (args.navigation_scan)
      writeNavigationScan(entry.classified, final_run.surfaces, post, out, args.navigation_topic);
  }
  rc::ReflectiveSurfaceArray surfaces_msg;
  surfaces_msg.header.stamp = posed.back().classified.header.stamp;
  surfaces_msg.header.frame_id = args.fixed_frame;
  for (const rc::GlobalSurface& s : final_run.surfaces)
    surfaces_msg.surfaces.push_back(rc::toSurfaceMsg(s));
  out.write("/postfilter/surfaces", surfaces_msg.header.stamp, surfaces_msg);
  out.close();
  const rc::PostFilter::Statistics history = chain.classifier().statistics();
  if (mapping) {
    // The refined map, as the TsdMapper rebuilds it after a run: the history on its poses with
    // the run's labels.
    rc::TsdGrid refined(options.mapper.grid);
    rc::rebuildMap(chain.classifier().snapshot().scans, refined);
    std::string error;
    if (!rc::saveMapFiles(rc::toOccupancy(refined), args.map, error)) fail(error);
    const std::string csv = args.map + "_trajectory.csv";
    std::ofstream trajectory(csv);
    trajectory << "stamp_ns,x,y,yaw\n";
    char line[96];
    for (const Posed& entry : posed) {
      const rc::Pose2D pose = rc::fromPoseMsg(entry.classified.sensor_pose);
      std::snprintf(line, sizeof(line), "%llu,%.4f,%.4f,%.5f\n",
                    static_cast<unsigned long long>(entry.classified.header.stamp.toNSec()), pose.x,
                    pose.y, pose.yaw);
      trajectory << line;
    }
    if (!trajectory) fail("cannot write " + csv);
  }
  const size_t runs = chain.runs();

  YAML::Emitter report;
  report << YAML::BeginMap << YAML::Key << "input" << YAML::Value << args.in << YAML::Key << "scans"
         << YAML::Value << total << YAML::Key << "scans_with_pose" << YAML::Value << posed.size()
         << YAML::Key << "scans_without_pose" << YAML::Value << without_pose << YAML::Key
         << "scans_rejected" << YAML::Value << rejected << YAML::Key << "history_scans"
         << YAML::Value << history.stored_scans << YAML::Key << "classification_runs" << YAML::Value
         << runs;
  if (mapping)
    report << YAML::Key << "mapper" << YAML::Value << YAML::BeginMap << YAML::Key << "map"
           << YAML::Value << args.map << YAML::Key << "unregistered_scans" << YAML::Value
           << unregistered << YAML::Key << "scans_with_odometry" << YAML::Value << odometry
           << YAML::EndMap;
  report << YAML::Key << "frame_id" << YAML::Value << args.fixed_frame << YAML::Key << "surfaces"
         << YAML::Value;
  rc::emitSurfaces(report, final_run.surfaces);
  report << YAML::EndMap;
  if (!args.report.empty()) {
    std::ofstream file(args.report);
    file << report.c_str() << "\n";
    if (!file) fail("cannot write " + args.report);
  }
  std::fprintf(
      stderr,
      "classify_bag: %zu scans (%zu without pose, %zu rejected), %zu surfaces, %zu runs -> %s\n",
      total, without_pose, rejected, final_run.surfaces.size(), runs, args.out.c_str());
  if (mapping)
    std::fprintf(stderr,
                 "classify_bag: mapper registered %zu of %zu scans; map %s.pgm/.yaml/.png, "
                 "poses %s_trajectory.csv\n",
                 mapped - 1 - unregistered, mapped - 1, args.map.c_str(), args.map.c_str());
  for (const rc::GlobalSurface& s : final_run.surfaces)
    std::fprintf(stderr, "  surface %u %-7s %3.0f%%  (%.2f, %.2f) - (%.2f, %.2f)\n", s.id,
                 rc::materialName(s.material), 100 * s.confidence, s.start.x(), s.start.y(),
                 s.end.x(), s.end.y());
  return 0;
}

int main(int argc, char** argv) {
  const Arguments args = parse(argc, argv);
  // Whatever a damaged bag or a full disk throws ends here with its reason, not in an abort.
  try {
    return run(args);
  } catch (const rosbag::BagException& e) {
    fail(std::string("bad bag: ") + e.what());
  } catch (const ros::Exception& e) {
    fail(std::string("bad message in the bag: ") + e.what());
  } catch (const std::bad_alloc&) {
    fail("out of memory (a message in the bag claims more than this machine has)");
  } catch (const std::exception& e) {
    fail(e.what());
  }
}
