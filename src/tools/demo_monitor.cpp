// Watches the running demo chain: prints, once a second, what the scanner sees and how the
// pre-filter's labels compare with the emulator's truth; at the end writes the classified
// layers as an image and a summary into the output directory.
#include <ros/ros.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <std_srvs/Trigger.h>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;

namespace {

struct Statistics {
  size_t scans = 0;
  size_t beams_by_echoes[4] = {0, 0, 0, 0};
  size_t labels[rc::kLabelCount] = {};
  size_t tp = 0, fp = 0, fn = 0, truth_matched = 0;
};

// Colours of the layers, as in the rviz config (BGR).
cv::Scalar labelColour(uint8_t label) {
  switch (label) {
    case rc::kValid:
      return {150, 150, 150};
    case rc::kNoise:
      return {60, 60, 60};
    case rc::kReflective:
    case rc::kMirror:
      return {255, 0, 0};
    case rc::kAffected:
    case rc::kMirrorAffected:
      return {0, 0, 255};
    case rc::kTransparent:
      return {255, 255, 0};
    case rc::kTransparentAffected:
      return {0, 200, 0};
  }
  return {255, 255, 255};
}

class Monitor {
 public:
  Monitor(ros::NodeHandle& nh, double resolution) : resolution_(resolution) {
    echoes_sub_ = nh.subscribe("echoes", 50, &Monitor::onEchoes, this);
    classified_sub_ = nh.subscribe("prefilter/classified", 50, &Monitor::onClassified, this);
    truth_sub_ = nh.subscribe("ground_truth/classified", 50, &Monitor::onTruth, this);
  }

  void onEchoes(const sensor_msgs::MultiEchoLaserScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.scans;
    for (const auto& beam : msg->ranges) {
      size_t finite = 0;
      for (float r : beam.echoes) finite += std::isfinite(r);
      ++stats_.beams_by_echoes[std::min<size_t>(finite, 3)];
    }
  }

  void onTruth(const rc::ClassifiedScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_[msg->header.stamp.toNSec() / 5000000] = msg;
    while (truth_.size() > 400) truth_.erase(truth_.begin());
  }

  void onClassified(const rc::ClassifiedScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (uint8_t l : msg->labels) ++stats_.labels[l < rc::kLabelCount ? l : 0];
    const uint64_t bucket = msg->header.stamp.toNSec() / 5000000;
    for (uint64_t b : {bucket, bucket - 1, bucket + 1}) {
      const auto it = truth_.find(b);
      if (it == truth_.end() || it->second->labels.size() != msg->labels.size()) continue;
      ++stats_.truth_matched;
      for (size_t k = 0; k < msg->labels.size(); ++k) {
        const uint8_t t = it->second->labels[k];
        const bool truth = rc::isSurfaceLabel(t) || rc::isAffectedLabel(t);
        const bool predicted = msg->labels[k] == rc::kReflective || msg->labels[k] == rc::kAffected;
        stats_.tp += truth && predicted;
        stats_.fp += !truth && predicted;
        stats_.fn += truth && !predicted;
      }
      if (++classified_count_ % 4 == 0) draw(*msg, it->second->sensor_pose);
      break;
    }
  }

  void draw(const rc::ClassifiedScan& msg, const geometry_msgs::Pose& pose_msg) {
    const rc::Pose2D pose = rc::fromPoseMsg(pose_msg);
    size_t k = 0;
    for (size_t i = 0; i < msg.scan.ranges.size(); ++i) {
      const double a = msg.scan.angle_min + i * msg.scan.angle_increment;
      for (float r : msg.scan.ranges[i].echoes) {
        const uint8_t label = msg.labels[k++];
        if (!std::isfinite(r) || r > 30.0f) continue;
        const Eigen::Vector2d p = pose.apply({r * std::cos(a), r * std::sin(a)});
        points_.push_back({p.x(), p.y(), label});
      }
    }
  }

  void report(double elapsed, double duration) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double beams = stats_.beams_by_echoes[0] + stats_.beams_by_echoes[1] +
                         stats_.beams_by_echoes[2] + stats_.beams_by_echoes[3];
    size_t returns = 0;
    for (size_t l : stats_.labels) returns += l;
    const auto pct = [](double a, double b) { return b > 0 ? 100.0 * a / b : 0.0; };
    std::printf(
        "[%5.1f/%4.0f s] %5zu scans %5.1f Hz | beams with 1/2/3 echoes %5.1f/%4.1f/%4.2f %% | "
        "reflective %4.1f %% affected %4.1f %% noise %4.1f %% | precision %.3f recall %.3f\n",
        elapsed, duration, stats_.scans, elapsed > 0 ? stats_.scans / elapsed : 0.0,
        pct(stats_.beams_by_echoes[1], beams), pct(stats_.beams_by_echoes[2], beams),
        pct(stats_.beams_by_echoes[3], beams), pct(stats_.labels[rc::kReflective], returns),
        pct(stats_.labels[rc::kAffected], returns), pct(stats_.labels[rc::kNoise], returns),
        precision(), recall());
    std::fflush(stdout);
  }

  double precision() const { return stats_.tp / std::max(1.0, double(stats_.tp + stats_.fp)); }
  double recall() const { return stats_.tp / std::max(1.0, double(stats_.tp + stats_.fn)); }

  bool write(const std::string& dir) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (points_.empty()) return false;
    double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
    for (const auto& p : points_) {
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
    const int width = static_cast<int>((max_x - min_x) / resolution_) + 21;
    const int height = static_cast<int>((max_y - min_y) / resolution_) + 21;
    cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
    // Ordinary returns first, so that the reflective layers stay visible on top.
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& p : points_) {
        if ((p.label == rc::kValid || p.label == rc::kNoise) != (pass == 0)) continue;
        const cv::Point pixel(static_cast<int>((p.x - min_x) / resolution_) + 10,
                              height - 11 - static_cast<int>((p.y - min_y) / resolution_));
        cv::circle(image, pixel, 1, labelColour(p.label), cv::FILLED);
      }
    }
    const std::string path = dir + "/prefilter_layers.png";
    if (!cv::imwrite(path, image)) return false;
    std::ofstream summary(dir + "/summary.yaml");
    summary << "scans: " << stats_.scans << "\nscans_matched_to_truth: " << stats_.truth_matched
            << "\nprefilter_precision: " << precision() << "\nprefilter_recall: " << recall()
            << "\nlabels:\n";
    for (int l = 0; l < rc::kLabelCount; ++l)
      summary << "  " << rc::labelName(l) << ": " << stats_.labels[l] << "\n";
    std::printf(
        "wrote %s (%dx%d, %.3f m per pixel: grey valid, blue on reflective surfaces, red behind "
        "them) and %s/summary.yaml\n",
        path.c_str(), width, height, resolution_, dir.c_str());
    return true;
  }

 private:
  struct Point {
    double x, y;
    uint8_t label;
  };
  double resolution_;
  ros::Subscriber echoes_sub_, classified_sub_, truth_sub_;
  std::mutex mutex_;
  Statistics stats_;
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth_;
  std::vector<Point> points_;
  size_t classified_count_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "demo_monitor");
  ros::NodeHandle nh, pnh("~");
  const double duration = pnh.param("duration", 30.0);
  const std::string output = pnh.param<std::string>("output_dir", "demo_output");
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
  const bool written = monitor.write(output);

  // A last classification run, the refined map, the surfaces report.
  std::mutex surfaces_mutex;
  reflection_classifier::ReflectiveSurfaceArray::ConstPtr surfaces;
  ros::Subscriber surfaces_sub = nh.subscribe<reflection_classifier::ReflectiveSurfaceArray>(
      "postfilter/surfaces", 1,
      [&](const reflection_classifier::ReflectiveSurfaceArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(surfaces_mutex);
        surfaces = msg;
      });
  ros::WallDuration(0.5).sleep();
  std_srvs::Trigger trigger;
  const ros::Time asked = ros::Time::now();
  if (ros::service::call("postfilter/trigger", trigger)) {
    std::printf("post-filter: %s\n", trigger.response.message.c_str());
    for (int i = 0; i < 100; ++i) {
      {
        std::lock_guard<std::mutex> lock(surfaces_mutex);
        if (surfaces && surfaces->header.stamp >= asked) break;
      }
      ros::WallDuration(0.1).sleep();
    }
  }
  {
    std::lock_guard<std::mutex> lock(surfaces_mutex);
    if (surfaces) {
      static const char* const kMaterials[] = {"UNKNOWN", "MIRROR", "GLASS", "METAL"};
      std::ofstream report(output + "/surfaces.yaml");
      report << "surfaces:\n";
      for (const auto& s : surfaces->surfaces) {
        const char* material = kMaterials[s.material < 4 ? s.material : 0];
        std::printf(
            "  surface %u %-7s %3.0f%%  (%.2f, %.2f) - (%.2f, %.2f)  I2/I1 %.2f  reflection fit "
            "%.2f\n",
            s.id, material, 100 * s.confidence, s.start.x, s.start.y, s.end.x, s.end.y,
            s.intensity_factor, s.reflection_fit);
        report << "  - {id: " << s.id << ", material: " << material
               << ", confidence: " << s.confidence << ", start: [" << s.start.x << ", " << s.start.y
               << "], end: [" << s.end.x << ", " << s.end.y
               << "], intensity_factor: " << s.intensity_factor
               << ", phong_exponent: " << s.phong_exponent
               << ", reflection_fit: " << s.reflection_fit << ", observations: " << s.observations
               << "}\n";
      }
      std::printf("wrote %s/surfaces.yaml\n", output.c_str());
    }
  }
  ros::WallDuration(3.0).sleep();  // the mapper rebuilds the refined map from the history
  std_srvs::Trigger save;
  if (ros::service::call("save_map", save))
    std::printf("mapper: %s\n", save.response.message.c_str());
  spinner.stop();
  if (!written) {
    std::fprintf(stderr, "demo_monitor: no classified scans arrived, nothing written to %s\n",
                 output.c_str());
    return 1;
  }
  return 0;
}
