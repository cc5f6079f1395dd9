// Watches the running demo chain: prints, once a second, what the scanner sees and how the
// pre-filter's labels compare with the emulator's truth. At the end it asks the post-filter for
// a last run and writes into the output directory: the classified layers of both filters as
// images, maps (2.5 cm TSD grids on the truth poses) from the raw first echoes, from the
// pre-filter's and from the post-filter's labels, the surfaces report with the truth material
// of each, and a summary with the accuracy against the truth.
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "reflection_classifier/ClassifiedHistory.h"
#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/evaluation/layer_image.h"
#include "reflection_classifier/evaluation/map_coverage.h"
#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/history_msg.h"
#include "reflection_classifier/tsd_mapper.h"

namespace rc = reflection_classifier;

namespace {

// What the monitor keeps of a truth scan: the whole message would be 25 KB a scan.
struct TruthScan {
  geometry_msgs::Pose sensor_pose;
  std::vector<uint8_t> labels;
};

using rc::evaluation::LabelledPoint;

rc::RangeScan firstEchoes(const sensor_msgs::MultiEchoLaserScan& scan) {
  rc::RangeScan out;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    out.angles.push_back(scan.angle_min + i * scan.angle_increment);
    out.ranges.push_back(scan.ranges[i].echoes.empty() ? std::numeric_limits<float>::infinity()
                                                       : scan.ranges[i].echoes.front());
  }
  return out;
}

class Monitor {
 public:
  Monitor(ros::NodeHandle& nh, double resolution) : resolution_(resolution) {
    echoes_sub_ = nh.subscribe("echoes", 50, &Monitor::onEchoes, this);
    classified_sub_ = nh.subscribe("prefilter/classified", 50, &Monitor::onClassified, this);
    truth_sub_ = nh.subscribe("ground_truth/classified", 50, &Monitor::onTruth, this);
    pose_sub_ = nh.subscribe("pose", 50, &Monitor::onPose, this);
  }

  void onEchoes(const sensor_msgs::MultiEchoLaserScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++scans_;
    for (const auto& beam : msg->ranges) {
      size_t finite = 0;
      for (float r : beam.echoes) finite += std::isfinite(r);
      ++beams_by_echoes_[std::min<size_t>(finite, 3)];
    }
  }

  // Truth by stamp (ms): the driver's stamps of a scan and the emulator's can differ by the
  // clock filter, a few ms.
  void onTruth(const rc::ClassifiedScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_[msg->header.stamp.toNSec() / 1000000] = {msg->sensor_pose, msg->labels};
  }

  const TruthScan* truthAt(const ros::Time& stamp) const {
    const int64_t ms = static_cast<int64_t>(stamp.toNSec() / 1000000);
    const auto it = truth_.lower_bound(ms - kStampSlackMs);
    if (it == truth_.end() || it->first > ms + kStampSlackMs) return nullptr;
    return &it->second;
  }

  void onPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const TruthScan* truth = truthAt(msg->header.stamp);
    if (!truth) return;
    const rc::Pose2D estimate = rc::fromPoseMsg(msg->pose),
                     real = rc::fromPoseMsg(truth->sensor_pose);
    trajectory_sq_ += std::pow(estimate.x - real.x, 2) + std::pow(estimate.y - real.y, 2);
    if (trajectory_n_++ == 0) first_estimate_ = estimate, first_truth_ = real;
    // The drift alone: both trajectories relative to their first pose. Where this is far below
    // the error above, the map frame was placed off at the first scan (initial_pose is the
    // world's pose at time 0; the first scan comes later).
    const rc::Pose2D relative_estimate = first_estimate_.inverse().compose(estimate),
                     relative_truth = first_truth_.inverse().compose(real);
    drift_sq_ += std::pow(relative_estimate.x - relative_truth.x, 2) +
                 std::pow(relative_estimate.y - relative_truth.y, 2);
  }

  void onClassified(const rc::ClassifiedScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (uint8_t l : msg->labels) ++labels_[l < rc::kLabelCount ? l : 0];
    const TruthScan* truth = truthAt(msg->header.stamp);
    if (!truth || truth->labels.size() != msg->labels.size()) return;
    ++matched_;
    for (size_t k = 0; k < msg->labels.size(); ++k) {
      const uint8_t t = truth->labels[k], l = msg->labels[k];
      const bool reflective = rc::isSurfaceLabel(t) || rc::isAffectedLabel(t);
      const bool predicted = rc::isSurfaceLabel(l) || rc::isAffectedLabel(l);
      if (predicted) precision_.add(reflective);
      if (reflective) recall_.add(predicted);
    }
    // Every 4th scan into the pictures and the raw and pre-filter maps.
    if (matched_ % 4 != 0) return;
    const rc::Pose2D pose = rc::fromPoseMsg(truth->sensor_pose);
    rc::EchoScan scan;
    std::string error;
    if (!rc::fromMultiEchoScan(msg->scan, scan, error) || scan.returns() != msg->labels.size())
      return;
    rc::evaluation::appendLabelledPoints(scan, msg->labels, pose, prefilter_points_);
    raw_grid_.integrate(firstEchoes(msg->scan), pose);
    prefilter_grid_.integrate(rc::mappingScan(scan, msg->labels), pose);
  }

  void report(double elapsed, double duration) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double beams =
        beams_by_echoes_[0] + beams_by_echoes_[1] + beams_by_echoes_[2] + beams_by_echoes_[3];
    size_t returns = 0;
    for (size_t l : labels_) returns += l;
    const auto pct = [](double a, double b) { return b > 0 ? 100.0 * a / b : 0.0; };
    std::printf(
        "[%5.1f/%4.0f s] %5zu scans %5.1f Hz | beams with 1/2/3 echoes %5.1f/%4.1f/%4.2f %% | "
        "reflective %4.1f %% affected %4.1f %% noise %4.1f %% | precision %.3f recall %.3f\n",
        elapsed, duration, scans_, elapsed > 0 ? scans_ / elapsed : 0.0,
        pct(beams_by_echoes_[1], beams), pct(beams_by_echoes_[2], beams),
        pct(beams_by_echoes_[3], beams), pct(labels_[rc::kReflective], returns),
        pct(labels_[rc::kAffected], returns), pct(labels_[rc::kNoise], returns), precision_.value(),
        recall_.value());
    std::fflush(stdout);
  }

  // The post-filter's final labels (its history after the last run) against the truth.
  void finish(const rc::ClassifiedHistory::ConstPtr& history,
              const rc::ReflectiveSurfaceArray::ConstPtr& surfaces,
              const rc::emulator::World& world, const std::string& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream summary;
    summary << "world: " << world.name << "\nscans: " << scans_
            << "\nscans_matched_to_truth: " << matched_
            << "\nprefilter_precision: " << precision_.value()
            << "\nprefilter_recall: " << recall_.value() << "\n";
    std::printf("\n== accuracy against the emulator's truth (%s)\n", world.name.c_str());
    std::printf("pre-filter, %zu scans: precision %.4f recall %.4f (reflective returns)\n",
                matched_, precision_.value(), recall_.value());
    if (trajectory_n_ > 0) {
      const double rms = std::sqrt(trajectory_sq_ / trajectory_n_);
      const double drift = std::sqrt(drift_sq_ / trajectory_n_);
      std::printf(
          "mapper, %zu poses: trajectory RMS error %.3f m; relative to the first pose %.3f m "
          "(first pose off by %.3f m)\n",
          trajectory_n_, rms, drift,
          std::hypot(first_estimate_.x - first_truth_.x, first_estimate_.y - first_truth_.y));
      summary << "mapper_trajectory_rms_from_first_pose: " << drift << "\n";
      summary << "mapper_trajectory_rms: " << rms << "\n";
    }

    rc::evaluation::LabelScores scores;
    std::vector<LabelledPoint> postfilter_points;
    rc::TsdGrid postfilter_grid(grid_options_);
    rc::evaluation::MapCoverage coverage;
    size_t drawn = 0;
    if (history) {
      for (size_t i = 0; i < rc::historyScans(*history); ++i) {
        const rc::HistoryEntry entry = rc::historyEntry(*history, i);
        ros::Time stamp;
        stamp.fromNSec(static_cast<uint64_t>(entry.stamp_ns));
        const TruthScan* truth = truthAt(stamp);
        if (!truth || truth->labels.size() != entry.labels.size()) continue;
        scores.add(truth->labels, entry.labels, entry.scan.ranges);
        const rc::Pose2D pose = rc::fromPoseMsg(truth->sensor_pose);
        postfilter_grid.integrate(rc::mappingScan(entry.scan, entry.labels), pose);
        coverage.add(entry.scan, truth->labels, pose);
        if (drawn++ % 2 == 0)
          rc::evaluation::appendLabelledPoints(entry.scan, entry.labels, pose, postfilter_points);
      }
      std::printf(
          "post-filter, %zu stored scans: phantoms removed %.2f %%, seen through glass kept "
          "%.2f %%, valid kept %.2f %%\n",
          rc::historyScans(*history), 100 * scores.phantoms_removed.value(),
          100 * scores.behind_glass_kept.value(), 100 * scores.valid_kept.value());
      summary << "postfilter_phantoms_removed: " << scores.phantoms_removed.value()
              << "\npostfilter_behind_glass_kept: " << scores.behind_glass_kept.value()
              << "\npostfilter_valid_kept: " << scores.valid_kept.value() << "\n";
    }

    if (surfaces) writeSurfaces(*surfaces, world, dir, summary);

    // The three maps on the same (truth) poses: what the filters leave for mapping.
    summary << "maps:\n";
    std::printf(
        "maps (truth poses, %.3f m cells), occupied cells farther than 10 cm from the "
        "world:\n",
        grid_options_.cell_size);
    const std::pair<const char*, const rc::TsdGrid*> maps[] = {{"raw_first_echoes", &raw_grid_},
                                                               {"prefilter", &prefilter_grid_},
                                                               {"postfilter", &postfilter_grid}};
    for (const auto& entry : maps) {
      const rc::OccupancyMap map = rc::toOccupancy(*entry.second);
      const std::string prefix = dir + "/map_" + entry.first;
      std::string error;
      if (!rc::saveMapFiles(map, prefix, error)) {
        std::printf("  %-17s not written: %s\n", entry.first, error.c_str());
        continue;
      }
      const rc::evaluation::MapScore score = rc::evaluation::scoreMap(map, world);
      std::printf("  %-17s %6zu of %6zu occupied  (%s.png)\n", entry.first, score.off_world,
                  score.occupied, prefix.c_str());
      summary << "  " << entry.first << ": {occupied: " << score.occupied
              << ", off_world: " << score.off_world << "}\n";
    }
    // What of the real surfaces the post-filter's stored scans saw its map holds.
    rc::evaluation::TruthShare covered, covered_through_glass;
    coverage.score(rc::toOccupancy(postfilter_grid), covered, covered_through_glass);
    std::printf(
        "  postfilter map holds %.1f %% of the %zu 5 cm cells of real surfaces seen, %.1f %% of "
        "the %zu seen through glass\n",
        100 * covered.value(), covered.total, 100 * covered_through_glass.value(),
        covered_through_glass.total);
    summary << "map_coverage: " << covered.value()
            << "\nmap_coverage_through_glass: " << covered_through_glass.value() << "\n";

    summary << "labels:\n";
    for (int l = 0; l < rc::kLabelCount; ++l)
      summary << "  " << rc::labelName(l) << ": " << labels_[l] << "\n";
    std::ofstream(dir + "/summary.yaml") << summary.str();
    const bool pre = rc::evaluation::writeLayerImage(prefilter_points_, resolution_,
                                                     dir + "/prefilter_layers.png");
    const bool post = rc::evaluation::writeLayerImage(postfilter_points, resolution_,
                                                      dir + "/postfilter_layers.png");
    std::printf(
        "layers (%.3f m per pixel; grey valid, blue on a reflective surface, red behind one, "
        "cyan glass, green seen through glass): %s %s\nwrote %s/summary.yaml\n",
        resolution_, pre ? (dir + "/prefilter_layers.png").c_str() : "",
        post ? (dir + "/postfilter_layers.png").c_str() : "", dir.c_str());
  }

  size_t matched() {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }

 private:
  static constexpr int64_t kStampSlackMs = 5;

  void writeSurfaces(const rc::ReflectiveSurfaceArray& surfaces, const rc::emulator::World& world,
                     const std::string& dir, std::ostringstream& summary) {
    static const char* const kMaterials[] = {"UNKNOWN", "MIRROR", "GLASS", "METAL"};
    const auto name = [](unsigned m) { return kMaterials[m < 4 ? m : 0]; };
    std::ofstream report(dir + "/surfaces.yaml");
    report << "surfaces:\n";
    size_t right = 0, on_world = 0;
    std::printf("surfaces:\n");
    for (const auto& s : surfaces.surfaces) {
      const rc::emulator::Segment* segment =
          rc::evaluation::segmentUnder(world, {s.start.x, s.start.y}, {s.end.x, s.end.y}, 0.1, 0.1);
      const unsigned truth =
          segment ? static_cast<unsigned>(rc::evaluation::truthMaterial(*segment)) : 0u;
      on_world += segment != nullptr;
      right += segment && truth == s.material;
      std::printf(
          "  %2u %-7s %3.0f %%  (%5.2f, %5.2f) - (%5.2f, %5.2f)  I2/I1 %.2f  fit %.2f  truth "
          "%s%s\n",
          s.id, name(s.material), 100 * s.confidence, s.start.x, s.start.y, s.end.x, s.end.y,
          s.intensity_factor, s.reflection_fit,
          segment ? segment->material_name.c_str() : "no segment",
          segment && truth == s.material ? "" : "  <- wrong");
      report << "  - {id: " << s.id << ", material: " << name(s.material)
             << ", confidence: " << s.confidence << ", start: [" << s.start.x << ", " << s.start.y
             << "], end: [" << s.end.x << ", " << s.end.y
             << "], intensity_factor: " << s.intensity_factor
             << ", phong_exponent: " << s.phong_exponent << ", reflection_fit: " << s.reflection_fit
             << ", observations: " << s.observations
             << ", truth: " << (segment ? segment->material_name : std::string("none")) << "}\n";
    }
    size_t reflective_segments = 0;
    for (const auto& segment : world.segments)
      reflective_segments += rc::evaluation::truthMaterial(segment) != rc::Material::kUnknown;
    std::printf(
        "  %zu found (%zu on a world segment), %zu with the right material; the world "
        "has %zu reflective segments\n",
        surfaces.surfaces.size(), on_world, right, reflective_segments);
    summary << "surfaces_found: " << surfaces.surfaces.size() << "\nsurfaces_right: " << right
            << "\nreflective_segments: " << reflective_segments << "\n";
  }

  double resolution_;
  rc::TsdOptions grid_options_;
  ros::Subscriber echoes_sub_, classified_sub_, truth_sub_, pose_sub_;
  std::mutex mutex_;
  size_t scans_ = 0, matched_ = 0;
  size_t beams_by_echoes_[4] = {0, 0, 0, 0};
  size_t labels_[rc::kLabelCount] = {};
  rc::evaluation::TruthShare precision_, recall_;
  double trajectory_sq_ = 0.0, drift_sq_ = 0.0;
  size_t trajectory_n_ = 0;
  rc::Pose2D first_estimate_, first_truth_;
  std::map<int64_t, TruthScan> truth_;
  std::vector<LabelledPoint> prefilter_points_;
  rc::TsdGrid raw_grid_{grid_options_}, prefilter_grid_{grid_options_};
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "demo_monitor");
  ros::NodeHandle nh, pnh("~");
  const double duration = pnh.param("duration", 30.0);
  const std::string output = pnh.param<std::string>("output_dir", "demo_output");
  const std::string world_file = pnh.param<std::string>("world", "");
  rc::emulator::World world;
  try {
    world = rc::emulator::loadWorld(world_file);
  } catch (const rc::emulator::WorldError& e) {
    std::fprintf(stderr, "demo_monitor: %s\n", e.what());
    return 2;
  }
  Monitor monitor(nh, pnh.param("resolution", 0.02));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok()) {
    ros::WallDuration(1.0).sleep();
    const double elapsed = (ros::WallTime::now() - start).toSec();
    monitor.report(elapsed, duration);
    if (elapsed >= duration) break;
  }

  // A last classification run over the whole history: the final labels and surfaces.
  std::mutex results_mutex;
  reflection_classifier::ReflectiveSurfaceArray::ConstPtr surfaces;
  reflection_classifier::ClassifiedHistory::ConstPtr history;
  ros::Subscriber surfaces_sub = nh.subscribe<reflection_classifier::ReflectiveSurfaceArray>(
      "postfilter/surfaces", 1,
      [&](const reflection_classifier::ReflectiveSurfaceArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(results_mutex);
        surfaces = msg;
      });
  ros::Subscriber history_sub = nh.subscribe<reflection_classifier::ClassifiedHistory>(
      "postfilter/history", 1, [&](const reflection_classifier::ClassifiedHistory::ConstPtr& msg) {
        const std::string error = rc::historyMsgError(*msg);
        if (!error.empty()) {
          std::fprintf(stderr, "demo_monitor: postfilter/history ignored: %s\n", error.c_str());
          return;
        }
        std::lock_guard<std::mutex> lock(results_mutex);
        history = msg;
      });
  ros::WallDuration(1.0).sleep();  // the latched results of earlier runs arrive first
  std_srvs::Trigger trigger;
  const ros::Time asked = ros::Time::now();
  if (ros::service::call("postfilter/trigger", trigger)) {
    std::printf("post-filter: %s\n", trigger.response.message.c_str());
    for (int i = 0; i < 300; ++i) {
      {
        std::lock_guard<std::mutex> lock(results_mutex);
        if (surfaces && surfaces->header.stamp >= asked && history &&
            history->header.stamp >= asked)
          break;
      }
      ros::WallDuration(0.1).sleep();
    }
  } else {
    std::printf("post-filter: postfilter/trigger is not available\n");
  }
  {
    std::lock_guard<std::mutex> lock(results_mutex);
    monitor.finish(history, surfaces, world, output);
  }
  ros::WallDuration(3.0).sleep();  // the mapper rebuilds the refined map from the history
  std_srvs::Trigger save;
  if (ros::service::call("save_map", save))
    std::printf("mapper (its own poses): %s\n", save.response.message.c_str());
  spinner.stop();
  if (monitor.matched() == 0) {
    std::fprintf(stderr, "demo_monitor: no classified scans matched the truth\n");
    return 1;
  }
  return 0;
}
