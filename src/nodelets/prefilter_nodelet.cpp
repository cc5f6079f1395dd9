// PreFilter: translates MultiEchoLaserScan to the core's EchoScan, runs the pre-filter and
// publishes labels, the mapping scan, a labelled cloud and surface markers. It needs no pose:
// poses flow one way, from the mapper (tf) to the post-filter. Only the typed surfaces it is
// told about are placed with the best pose tf has at the moment, without waiting.
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>

#include <chrono>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/PreFilterConfig.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/chain.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/parameters.h"
#include "reflection_classifier/ros/topics.h"

namespace reflection_classifier {

class PreFilterNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    odom_frame_ = pnh.param<std::string>("odom_frame", "odom");
    const double odom_wait = pnh.param("odom_wait", 0.05);
    if (!(odom_wait >= 0.0 && odom_wait <= 1.0))
      NODELET_ERROR("PreFilter: odom_wait is %g, must be in [0, 1] s; using 0.05", odom_wait);
    odom_wait_ = ros::Duration(odom_wait >= 0.0 && odom_wait <= 1.0 ? odom_wait : 0.05);
    {
      // The parameter server's values as given: dynamic_reconfigure clamps them to the .cfg
      // ranges without a word, so bad ones are named here first.
      PreFilterOptions given;
      std::vector<std::string> errors;
      if (!loadParameters(lookupIn(pnh), given, errors))
        NODELET_ERROR("PreFilter: bad parameters, using the nearest allowed values: %s",
                      joinErrors(errors).c_str());
    }
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);

    reconfigure_ =
        std::make_unique<dynamic_reconfigure::Server<PreFilterConfig>>(config_mutex_, pnh);
    reconfigure_->setCallback([this](PreFilterConfig& config, uint32_t) {
      PreFilterOptions options;
      std::vector<std::string> errors;
      std::lock_guard<std::mutex> lock(filter_mutex_);
      if (!loadParameters(lookupIn(config), options, errors)) {
        NODELET_ERROR("PreFilter: rejected parameters: %s; keeping the previous ones",
                      joinErrors(errors).c_str());
        return;
      }
      filter_.setOptions(options);
    });

    const ros::SubscriberStatusCallback connection = [this](const ros::SingleSubscriberPublisher&) {
      updateSubscription();
    };
    classified_pub_ =
        nh.advertise<ClassifiedScan>(topics::kPreFilterClassified, 10, connection, connection);
    scan_pub_ =
        nh.advertise<sensor_msgs::LaserScan>(topics::kPreFilterScan, 10, connection, connection);
    cloud_pub_ =
        nh.advertise<sensor_msgs::PointCloud2>(topics::kPreFilterCloud, 5, connection, connection);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>(topics::kPreFilterMarkers, 5,
                                                                 connection, connection);
    surfaces_sub_ =
        nh.subscribe(topics::kPostFilterSurfaces, 1, &PreFilterNodelet::onSurfaces, this);

    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID("none");
    diagnostics_->add("Processing", this, &PreFilterNodelet::processingStatus);
    rate_diagnostic_ = std::make_unique<diagnostic_updater::HeaderlessTopicDiagnostic>(
        topics::kEchoes, *diagnostics_,
        diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10));
    diagnostics_timer_ = nh.createWallTimer(
        ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

  // Subscribes to the scanner only while someone listens to an output.
  void updateSubscription() {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    const bool wanted = classified_pub_.getNumSubscribers() + scan_pub_.getNumSubscribers() +
                            cloud_pub_.getNumSubscribers() + markers_pub_.getNumSubscribers() >
                        0;
    if (wanted && !echoes_sub_) {
      // One second of scans: while a classification run takes both cores of a small machine the
      // pre-filter falls behind for a moment (a queue of 10 lost 2 or 3 scans a run in the soak).
      echoes_sub_ = getNodeHandle().subscribe(topics::kEchoes, 40, &PreFilterNodelet::onScan, this);
    } else if (!wanted && echoes_sub_) {
      echoes_sub_.shutdown();
    }
  }

  void onSurfaces(const ReflectiveSurfaceArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    surfaces_frame_ = msg->header.frame_id;
    known_surfaces_.clear();
    for (const ReflectiveSurface& s : msg->surfaces) known_surfaces_.push_back(fromSurfaceMsg(s));
  }

  // Typed surfaces of the post-filter in the scan's frame: placed with the sensor pose at the
  // stamp when tf has it, else the latest map->odom over odometry at the stamp, else the latest
  // pose when it is recent. Never waits for the map pose (the mapper that gives it runs after
  // this filter); once odometry was seen, waits up to odom_wait for the odometry of the stamp,
  // which comes from the robot, not from the chain.
  std::vector<SurfaceLine> knownSurfacesIn(const std::string& frame, const ros::Time& stamp) {
    if (known_surfaces_.empty()) return {};
    geometry_msgs::TransformStamped transform;
    try {
      if (tf_buffer_->canTransform(surfaces_frame_, frame, stamp)) {
        transform = tf_buffer_->lookupTransform(surfaces_frame_, frame, stamp);
      } else if (!odom_frame_.empty() &&
                 tf_buffer_->canTransform(odom_frame_, frame, stamp,
                                          odometry_seen_ ? odom_wait_ : ros::Duration(0)) &&
                 tf_buffer_->canTransform(surfaces_frame_, ros::Time(0), frame, stamp,
                                          odom_frame_)) {
        odometry_seen_ = true;
        transform =
            tf_buffer_->lookupTransform(surfaces_frame_, ros::Time(0), frame, stamp, odom_frame_);
      } else {
        transform = tf_buffer_->lookupTransform(surfaces_frame_, frame, ros::Time(0));
        if ((stamp - transform.header.stamp).toSec() > kMaxPoseAge)
          throw tf2::ExtrapolationException(
              "the latest pose is " + std::to_string((stamp - transform.header.stamp).toSec()) +
              " s older than the scan");
      }
    } catch (const tf2::TransformException& e) {
      ++known_without_pose_;
      NODELET_WARN_THROTTLE(5.0, "PreFilter: known surfaces not used for scan at %.3f in '%s': %s",
                            stamp.toSec(), frame.c_str(), e.what());
      return {};
    }
    return surfacesInSensorFrame(known_surfaces_, fromPoseMsg(toPoseMsg(transform.transform)));
  }

  void onScan(const sensor_msgs::MultiEchoLaserScan::ConstPtr& msg) {
    rate_diagnostic_->tick();
    const auto started = std::chrono::steady_clock::now();
    std::string error;
    if (!fromMultiEchoScan(*msg, scan_, error)) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++rejected_;
      last_rejection_ = error;
      NODELET_WARN_THROTTLE(1.0, "PreFilter: dropped scan on '%s' frame '%s' stamp %.3f: %s",
                            echoes_sub_.getTopic().c_str(), msg->header.frame_id.c_str(),
                            msg->header.stamp.toSec(), error.c_str());
      return;
    }
    auto classified = boost::make_shared<ClassifiedScan>();
    {
      std::lock_guard<std::mutex> lock(filter_mutex_);
      filter_.setKnownSurfaces(knownSurfacesIn(msg->header.frame_id, msg->header.stamp));
      filter_.process(scan_, result_);
      classified->labels = result_.labels;
    }
    classified->header = msg->header;
    // Numbered, so that the nodes behind can count what their queues dropped.
    classified->header.seq = ++published_;
    classified->scan = *msg;
    classified->sensor_pose.orientation.w = 1.0;  // no pose: fixed_frame stays ""
    classified_pub_.publish(boost::shared_ptr<const ClassifiedScan>(classified));
    if (scan_pub_.getNumSubscribers() > 0) publishMappingScan(*classified);
    if (cloud_pub_.getNumSubscribers() > 0) publishCloud(*msg, classified->labels);
    if (markers_pub_.getNumSubscribers() > 0) publishMarkers(msg->header);

    const double elapsed =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++processed_;
    processing_ms_ = 0.95 * processing_ms_ + 0.05 * elapsed;
    size_t reflective = 0;
    for (uint8_t label : classified->labels) reflective += label != kValid && label != kNoise;
    returns_ += classified->labels.size();
    reflective_returns_ += reflective;
  }

  void publishMappingScan(const ClassifiedScan& classified) {
    auto out = boost::make_shared<sensor_msgs::LaserScan>();
    toLaserScan(classified.scan, EchoSelection::kFirst, *out);
    out->header = classified.header;
    mappingRanges(scan_, classified.labels, out->ranges);
    // The intensity of the chosen return, where the scan has intensities.
    for (size_t i = 0; i < scan_.beams() && !out->intensities.empty(); ++i) {
      out->intensities[i] = 0.0f;
      for (uint32_t k = scan_.offsets[i]; k < scan_.offsets[i + 1]; ++k) {
        if (scan_.hasIntensities() && scan_.ranges[k] == out->ranges[i])
          out->intensities[i] = scan_.intensities[k];
      }
    }
    scan_pub_.publish(boost::shared_ptr<const sensor_msgs::LaserScan>(out));
  }

  void publishCloud(const sensor_msgs::MultiEchoLaserScan& msg,
                    const std::vector<uint8_t>& labels) {
    auto cloud = boost::make_shared<sensor_msgs::PointCloud2>();
    cloud->header = msg.header;
    sensor_msgs::PointCloud2Modifier modifier(*cloud);
    modifier.setPointCloud2Fields(
        6, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z",
        1, sensor_msgs::PointField::FLOAT32, "intensity", 1, sensor_msgs::PointField::FLOAT32,
        "label", 1, sensor_msgs::PointField::UINT8, "echo", 1, sensor_msgs::PointField::UINT8);
    size_t count = 0;
    for (size_t k = 0; k < scan_.returns(); ++k) count += scan_.measured(k);
    modifier.resize(count);
    sensor_msgs::PointCloud2Iterator<float> x(*cloud, "x"), y(*cloud, "y"), z(*cloud, "z"),
        intensity(*cloud, "intensity");
    sensor_msgs::PointCloud2Iterator<uint8_t> label(*cloud, "label"), echo(*cloud, "echo");
    for (size_t i = 0; i < scan_.beams(); ++i) {
      const double a = scan_.angle(i);
      for (uint32_t k = scan_.offsets[i]; k < scan_.offsets[i + 1]; ++k) {
        if (!scan_.measured(k)) continue;
        *x = scan_.ranges[k] * std::cos(a);
        *y = scan_.ranges[k] * std::sin(a);
        *z = 0.0f;
        *intensity = scan_.hasIntensities() ? scan_.intensities[k] : 0.0f;
        *label = labels[k];
        *echo = static_cast<uint8_t>(k - scan_.offsets[i]);
        ++x, ++y, ++z, ++intensity, ++label, ++echo;
      }
    }
    cloud_pub_.publish(boost::shared_ptr<const sensor_msgs::PointCloud2>(cloud));
  }

  void publishMarkers(const std_msgs::Header& header) {
    auto markers = boost::make_shared<visualization_msgs::MarkerArray>();
    visualization_msgs::Marker lines;
    lines.header = header;
    lines.ns = "prefilter_surfaces";
    lines.type = visualization_msgs::Marker::LINE_LIST;
    lines.action = visualization_msgs::Marker::ADD;
    lines.pose.orientation.w = 1.0;
    lines.scale.x = 0.04;
    lines.color.r = 1.0;
    lines.color.g = 0.6;
    lines.color.a = 1.0;
    lines.lifetime = ros::Duration(0.5);
    for (const SurfaceLine& s : result_.surfaces) {
      geometry_msgs::Point a, b;
      a.x = s.start.x();
      a.y = s.start.y();
      b.x = s.end.x();
      b.y = s.end.y();
      lines.points.push_back(a);
      lines.points.push_back(b);
    }
    if (lines.points.empty()) lines.action = visualization_msgs::Marker::DELETE;
    markers->markers.push_back(lines);
    markers_pub_.publish(boost::shared_ptr<const visualization_msgs::MarkerArray>(markers));
  }

  void processingStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    status.summary(rejected_ > 0 ? diagnostic_msgs::DiagnosticStatus::WARN
                                 : diagnostic_msgs::DiagnosticStatus::OK,
                   rejected_ > 0 ? "rejected scans: " + last_rejection_ : "ok");
    status.add("Scans processed", processed_);
    status.add("Scans rejected", rejected_);
    status.add("Last rejection", last_rejection_);
    status.add("Processing time (ms, smoothed)", processing_ms_);
    status.add("Reflective share",
               returns_ > 0 ? static_cast<double>(reflective_returns_) / returns_ : 0.0);
    status.add("Known surfaces without pose", known_without_pose_);
  }

  std::mutex connect_mutex_;
  boost::recursive_mutex config_mutex_;
  std::mutex filter_mutex_;  // guards filter_, result_, known_surfaces_, surfaces_frame_
  std::mutex stats_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PreFilterConfig>> reconfigure_;
  PreFilter filter_;
  PreFilterResult result_;
  EchoScan scan_;
  std::vector<GlobalSurface> known_surfaces_;
  std::string surfaces_frame_, odom_frame_;
  static constexpr double kMaxPoseAge = 0.1;  // s: a latest pose older is not used
  ros::Duration odom_wait_;
  bool odometry_seen_ = false;  // guarded by filter_mutex_
  uint32_t published_ = 0;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber echoes_sub_, surfaces_sub_;
  ros::Publisher classified_pub_, scan_pub_, cloud_pub_, markers_pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<diagnostic_updater::HeaderlessTopicDiagnostic> rate_diagnostic_;
  double min_rate_ = 1.0;
  double max_rate_ = 100.0;
  ros::WallTimer diagnostics_timer_;
  uint64_t processed_ = 0, rejected_ = 0, known_without_pose_ = 0;
  uint64_t returns_ = 0, reflective_returns_ = 0;
  double processing_ms_ = 0.0;
  std::string last_rejection_;
};

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::PreFilterNodelet, nodelet::Nodelet)
