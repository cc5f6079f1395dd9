// Offline PreFilter + PostFilter over a bag (DESIGN.md section 5): reads MultiEchoLaserScan and
// tf, writes /prefilter/classified, /postfilter/classified (final labels, one per input scan,
// same stamps) and /postfilter/surfaces, and a YAML report of the surfaces with their evidence.
// With --map the TSD mapper estimates the poses from the pre-filtered scans (tf in the bag is
// not used) and the map rebuilt from the final labels is written as PREFIX.pgm/.yaml/.png, the
// poses as PREFIX_trajectory.csv.
//
//   classify_bag IN.bag OUT.bag [--echoes-topic /echoes] [--fixed-frame map]
//                [--params FILE.yaml]... [--report FILE.yaml]
//                [--map PREFIX [--initial-pose "[x, y, yaw]"]]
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
#include <fstream>
#include <map>
#include <set>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/postfilter.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/tsd_mapper.h"

namespace rc = reflection_classifier;

namespace {

struct Arguments {
  std::string in, out, echoes_topic = "/echoes", fixed_frame = "map", report, map;
  std::vector<std::string> params;
  rc::Pose2D initial_pose;  // of the sensor in the map at the first scan, with --map
};

const char* const kUsage =
    "usage: classify_bag IN.bag OUT.bag [--echoes-topic T] [--fixed-frame F]\n"
    "                    [--params FILE.yaml]... [--report FILE.yaml]\n"
    "                    [--map PREFIX [--initial-pose \"[x, y, yaw]\"]]\n"
    "  --params        flat keys of config/{prefilter,postfilter,tsd_mapper}.yaml; repeatable\n"
    "  --map PREFIX    poses from the TSD mapper instead of tf; writes PREFIX.pgm, .yaml, .png\n"
    "                  (the map from the final labels) and PREFIX_trajectory.csv\n"
    "  --initial-pose  the sensor's pose in the map at the first scan (default [0, 0, 0])";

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
    else if (arg == "--map")
      a.map = value();
    else if (arg == "--initial-pose")
      initial_pose = value();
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
    a.initial_pose = {xyyaw[0], xyyaw[1], xyyaw[2]};
  }
  return a;
}

struct Options {
  rc::PreFilterOptions pre;
  rc::PostFilterOptions post;
  rc::HistoryOptions history;
  rc::TsdMapperOptions mapper;
};

// Flat keys as in config/prefilter.yaml, postfilter.yaml and tsd_mapper.yaml; unknown keys are
// errors, keys of the nodes' ROS side (frames, queues, services) are ignored.
void loadParams(const std::string& path, Options& options) {
  rc::PreFilterOptions& pre = options.pre;
  rc::PostFilterOptions& post = options.post;
  rc::HistoryOptions& history = options.history;
  rc::TsdMapperOptions& mapper = options.mapper;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail(path + ": " + e.what());
  }
  const std::map<std::string, double*> doubles = {
      {"echo_difference", &pre.echo_difference},
      {"sparse_threshold", &pre.sparse_threshold},
      {"ransac_threshold", &pre.ransac_threshold},
      {"surface_band", &pre.surface_band},
      {"segment_gap", &pre.segment_gap},
      {"specular_lobe", &pre.specular_lobe},
      {"corner_margin", &post.corner_margin},
      {"angle_threshold", &post.angle_threshold},
      {"keyframe_distance", &history.keyframe_distance},
      {"keyframe_angle", &history.keyframe_angle},
      {"cell_size", &mapper.grid.cell_size},
      {"max_range", &mapper.grid.max_range},
      {"free_range", &mapper.grid.free_range},
      {"integrate_distance", &mapper.integrate_distance},
      {"integrate_angle", &mapper.integrate_angle},
      {"max_jump", &mapper.registration.max_jump},
      {"max_rms", &mapper.registration.max_rms},
      {"reflection_fit_specular", &post.reflection_fit_specular},
      {"metal_factor", &post.metal_factor},
      {"glass_factor", &post.glass_factor},
      {"metal_phong_exponent", &post.metal_phong_exponent}};
  const std::map<std::string, int*> ints = {{"sparse_window", &pre.sparse_window},
                                            {"ransac_iterations", &pre.ransac_iterations},
                                            {"ransac_min_points", &pre.ransac_min_points},
                                            {"min_surface_points", &pre.min_surface_points},
                                            {"max_surfaces", &pre.max_surfaces},
                                            {"min_surface_cells", &post.min_surface_cells},
                                            {"truncation_cells", &mapper.grid.truncation_cells}};
  const std::set<std::string> ignored = {"fixed_frame", "odom_frame",          "tf_queue_size",
                                         "max_scans",   "memory_budget_mb",    "pass_by_trigger",
                                         "odom_wait",   "refine_from_history", "map_frame",
                                         "base_frame",  "map_period"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    try {
      if (doubles.count(key))
        *doubles.at(key) = entry.second.as<double>();
      else if (ints.count(key))
        *ints.at(key) = entry.second.as<int>();
      else if (!ignored.count(key))
        fail(path + ":" + std::to_string(entry.first.Mark().line + 1) + ": unknown key '" + key +
             "'");
    } catch (const YAML::Exception&) {
      fail(path + ":" + std::to_string(entry.first.Mark().line + 1) + ": bad value for '" + key +
           "'");
    }
  }
  post.echo_difference = pre.echo_difference;
  post.surface_band = pre.surface_band;
  std::string error;
  if (!rc::validate(pre, error) || !rc::validate(post, error)) fail(path + ": " + error);
  if (!(mapper.grid.cell_size > 0.001 && mapper.grid.cell_size <= 1.0) ||
      mapper.grid.truncation_cells < 1 || !(mapper.grid.max_range > 0) ||
      !(mapper.grid.free_range >= 0) || !(mapper.registration.max_jump > 0) ||
      !(mapper.registration.max_rms > 0))
    fail(path +
         ": cell_size must be in (0.001, 1] m, truncation_cells >= 1, max_range > 0, "
         "free_range >= 0, max_jump > 0, max_rms > 0");
}

void progress(size_t done, size_t total) {
  if (!isatty(STDERR_FILENO) && done != total && done % 500 != 0) return;
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::fprintf(stderr, "\r[%.*s%*s] %3zu%% %zu/%zu scans", filled, "##############################",
               width - filled, "", total ? 100 * done / total : 100, done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = parse(argc, argv);
  Options options;
  for (const std::string& path : args.params) loadParams(path, options);
  const bool mapping = !args.map.empty();

  rosbag::Bag in;
  try {
    in.open(args.in, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    fail("cannot read " + args.in + ": " + e.what());
  }
  rosbag::View scan_view(in, rosbag::TopicQuery(args.echoes_topic));
  const size_t total = scan_view.size();
  if (total == 0) {
    std::string topics;
    rosbag::View all(in);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      topics += " " + c->topic + " (" + c->datatype + ")";
    fail("no messages on " + args.echoes_topic + " in " + args.in + "; topics:" + topics);
  }

  // All of tf first: poses are looked up at each scan's stamp. With --map the mapper gives them.
  const ros::Duration span = scan_view.getEndTime() - scan_view.getBeginTime();
  tf2::BufferCore tf(span + ros::Duration(60.0));
  rosbag::View tf_view(
      in, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static", "tf", "tf_static"}));
  for (const rosbag::MessageInstance& m : tf_view) {
    if (mapping) break;
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    const bool is_static = m.getTopic().find("static") != std::string::npos;
    for (const auto& t : msg->transforms) tf.setTransform(t, "bag", is_static);
  }

  rosbag::Bag out;
  try {
    out.open(args.out, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    fail("cannot write " + args.out + ": " + e.what());
  }

  const rc::PostFilterOptions& post = options.post;
  rc::PreFilter prefilter(options.pre);
  rc::PreFilterResult result;
  rc::ScanHistory history(options.history);
  rc::PassByTrigger pass_by;
  rc::TsdMapperCore mapper(options.mapper);
  mapper.reset(args.initial_pose);
  std::vector<rc::GlobalSurface> surfaces;
  struct Posed {
    rc::ClassifiedScan classified;
    std::shared_ptr<const rc::StoredScan> stored;
    bool integrated;  // by the mapper: the scans the refined map is rebuilt from
  };
  std::vector<Posed> posed;
  size_t done = 0, rejected = 0, without_pose = 0, runs = 0, mapped = 0, unregistered = 0;
  std::string last_pose_error;
  for (const rosbag::MessageInstance& m : scan_view) {
    progress(++done, total);
    const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
    rc::EchoScan scan;
    std::string error;
    if (!msg || !rc::fromMultiEchoScan(*msg, scan, error)) {
      ++rejected;
      continue;
    }
    prefilter.process(scan, result);
    rc::ClassifiedScan classified;
    classified.header = msg->header;
    classified.scan = *msg;
    classified.labels = result.labels;
    classified.sensor_pose.orientation.w = 1.0;
    bool integrated = false;
    if (mapping) {
      const rc::MapperUpdate update = mapper.addScan(rc::mappingScan(scan, result.labels));
      // The first scan starts the map; every later one is registered against it.
      if (++mapped > 1 && !update.registered) ++unregistered;
      integrated = update.integrated;
      classified.sensor_pose = rc::toPoseMsg(update.pose);
    } else {
      try {
        classified.sensor_pose = rc::toPoseMsg(
            tf.lookupTransform(args.fixed_frame, msg->header.frame_id, msg->header.stamp)
                .transform);
      } catch (const tf2::TransformException& e) {
        ++without_pose;
        last_pose_error = e.what();
        out.write("/prefilter/classified", m.getTime(), classified);
        continue;
      }
    }
    classified.fixed_frame = args.fixed_frame;
    out.write("/prefilter/classified", m.getTime(), classified);
    auto stored =
        rc::StoredScan::fromScan(scan, result.labels, rc::fromPoseMsg(classified.sensor_pose),
                                 static_cast<int64_t>(msg->header.stamp.toNSec()));
    if (!stored) {
      ++rejected;
      continue;
    }
    history.add(stored);
    posed.push_back({classified, stored, integrated});
    if (pass_by.update(*stored)) {
      surfaces =
          rc::classify({history.scans().begin(), history.scans().end()}, surfaces, post).surfaces;
      ++runs;
    }
  }
  if (posed.empty())
    fail("none of the " + std::to_string(total) + " scans has a pose in '" + args.fixed_frame +
         "' (" + last_pose_error + "); a bag without tf needs --map");
  const rc::ClassificationRun final_run =
      rc::classify({history.scans().begin(), history.scans().end()}, surfaces, post);
  ++runs;
  // The refined map: the mapper's scans again at its poses, with the final labels.
  rc::TsdGrid refined(options.mapper.grid);
  for (Posed& entry : posed) {
    rc::labelAgainstGlobalSurfaces(*entry.stored, final_run.surfaces, post,
                                   entry.classified.labels);
    out.write("/postfilter/classified", entry.classified.header.stamp, entry.classified);
    if (!entry.integrated) continue;
    rc::EchoScan scan;
    std::string error;
    if (rc::fromMultiEchoScan(entry.classified.scan, scan, error))
      refined.integrate(rc::mappingScan(scan, entry.classified.labels),
                        rc::fromPoseMsg(entry.classified.sensor_pose));
  }
  rc::ReflectiveSurfaceArray surfaces_msg;
  surfaces_msg.header.stamp = posed.back().classified.header.stamp;
  surfaces_msg.header.frame_id = args.fixed_frame;
  for (const rc::GlobalSurface& s : final_run.surfaces)
    surfaces_msg.surfaces.push_back(rc::toSurfaceMsg(s));
  out.write("/postfilter/surfaces", surfaces_msg.header.stamp, surfaces_msg);
  out.close();
  if (mapping) {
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

  YAML::Emitter report;
  report << YAML::BeginMap << YAML::Key << "input" << YAML::Value << args.in << YAML::Key << "scans"
         << YAML::Value << total << YAML::Key << "scans_with_pose" << YAML::Value << posed.size()
         << YAML::Key << "scans_without_pose" << YAML::Value << without_pose << YAML::Key
         << "scans_rejected" << YAML::Value << rejected << YAML::Key << "history_scans"
         << YAML::Value << history.size() << YAML::Key << "classification_runs" << YAML::Value
         << runs;
  if (mapping)
    report << YAML::Key << "mapper" << YAML::Value << YAML::BeginMap << YAML::Key << "map"
           << YAML::Value << args.map << YAML::Key << "unregistered_scans" << YAML::Value
           << unregistered << YAML::Key << "integrated_scans" << YAML::Value
           << std::count_if(posed.begin(), posed.end(), [](const Posed& p) { return p.integrated; })
           << YAML::EndMap;
  report << YAML::Key << "surfaces" << YAML::Value << YAML::BeginSeq;
  for (const rc::GlobalSurface& s : final_run.surfaces) {
    const rc::MaterialEvidence& e = s.evidence;
    report << YAML::BeginMap << YAML::Key << "id" << YAML::Value << s.id << YAML::Key << "material"
           << YAML::Value << rc::materialName(s.material) << YAML::Key << "confidence"
           << YAML::Value << s.confidence << YAML::Key << "start" << YAML::Value << YAML::Flow
           << YAML::BeginSeq << s.start.x() << s.start.y() << YAML::EndSeq << YAML::Key << "end"
           << YAML::Value << YAML::Flow << YAML::BeginSeq << s.end.x() << s.end.y() << YAML::EndSeq
           << YAML::Key << "evidence" << YAML::Value << YAML::BeginMap << YAML::Key
           << "phong_exponent" << YAML::Value << e.phong_exponent << YAML::Key << "phong_residual"
           << YAML::Value << e.phong_residual << YAML::Key << "phong_samples" << YAML::Value
           << e.phong_samples << YAML::Key << "intensity_factor" << YAML::Value
           << e.intensity_factor << YAML::Key << "intensity_factor_spread" << YAML::Value
           << e.intensity_factor_spread << YAML::Key << "factor_scans" << YAML::Value
           << e.factor_scans << YAML::Key << "reflection_fit" << YAML::Value << e.reflection_fit
           << YAML::Key << "reflection_tested" << YAML::Value << e.reflection_tested << YAML::Key
           << "observations" << YAML::Value << e.observations << YAML::EndMap << YAML::EndMap;
  }
  report << YAML::EndSeq << YAML::EndMap;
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
