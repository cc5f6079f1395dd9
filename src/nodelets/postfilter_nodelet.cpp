// PostFilter: keeps the scan history with poses from tf, runs the Reflection Classifier on
// trigger (service, topic, pass-by) in the background, and publishes labels, surfaces and layers.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <mutex>
#include <thread>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ClassifiedScanArray.h"
#include "reflection_classifier/PostFilterConfig.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/postfilter.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/topics.h"

namespace reflection_classifier {

namespace {

// The live-tunable thresholds over the others' defaults.
PostFilterOptions toOptions(const PostFilterConfig& c) {
  PostFilterOptions o;
  o.echo_difference = c.echo_difference;
  o.ransac_threshold = c.ransac_threshold;
  o.min_surface_cells = c.min_surface_cells;
  o.corner_margin = c.corner_margin;
  o.surface_band = c.surface_band;
  o.angle_threshold = c.angle_threshold;
  o.reflection_fit_specular = c.reflection_fit_specular;
  o.metal_factor = c.metal_factor;
  o.glass_factor = c.glass_factor;
  o.metal_phong_exponent = c.metal_phong_exponent;
  return o;
}

sensor_msgs::PointCloud2Ptr toCloud(const std::vector<Eigen::Vector2d>& points,
                                    const std_msgs::Header& header) {
  auto cloud = boost::make_shared<sensor_msgs::PointCloud2>();
  cloud->header = header;
  sensor_msgs::PointCloud2Modifier modifier(*cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(*cloud, "x"), y(*cloud, "y"), z(*cloud, "z");
  for (const Eigen::Vector2d& p : points) {
    *x = static_cast<float>(p.x());
    *y = static_cast<float>(p.y());
    *z = 0.0f;
    ++x, ++y, ++z;
  }
  return cloud;
}

std_msgs::ColorRGBA colourOf(Material m) {
  std_msgs::ColorRGBA c;
  c.a = 1.0;
  switch (m) {
    case Material::kMirror:
      c.b = 1.0;
      break;
    case Material::kGlass:
      c.g = c.b = 1.0;
      break;
    case Material::kMetal:
      c.r = c.g = 0.7, c.b = 1.0;
      break;
    case Material::kUnknown:
      c.r = 1.0, c.g = 0.6;
      break;
  }
  return c;
}

}  // namespace

class PostFilterNodelet : public nodelet::Nodelet {
 public:
  ~PostFilterNodelet() override {
    if (worker_.joinable()) worker_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    fixed_frame_ = pnh.param<std::string>("fixed_frame", "map");
    HistoryOptions history;
    history.keyframe_distance = pnh.param("keyframe_distance", history.keyframe_distance);
    history.keyframe_angle = pnh.param("keyframe_angle", history.keyframe_angle);
    history.max_scans =
        static_cast<size_t>(pnh.param("max_scans", static_cast<int>(history.max_scans)));
    history.memory_budget = static_cast<size_t>(
        pnh.param("memory_budget_mb", static_cast<double>(history.memory_budget >> 20)) *
        (1 << 20));
    history_.setOptions(history);
    pass_by_enabled_ = pnh.param("pass_by_trigger", true);
    // The thresholds come from the parameter server through dynamic_reconfigure (which clamps
    // them to the ranges of cfg/PostFilter.cfg); the first callback sets them before any scan.
    reconfigure_ =
        std::make_unique<dynamic_reconfigure::Server<PostFilterConfig>>(config_mutex_, pnh);
    reconfigure_->setCallback([this](PostFilterConfig& config, uint32_t) {
      const PostFilterOptions options = toOptions(config);
      std::string error;
      if (!validate(options, error)) {
        NODELET_ERROR("PostFilter: rejected parameters: %s; keeping the previous ones",
                      error.c_str());
        return;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      options_ = options;
    });
    // A scan waits in the queue until tf has its pose at the stamp, no longer (a tolerance
    // would hold back every scan until tf runs that far ahead, and the last ones forever).
    const int tf_queue_size = pnh.param("tf_queue_size", 50);
    if (tf_queue_size < 1) {
      NODELET_FATAL("PostFilter: tf_queue_size must be at least 1, it is %d", tf_queue_size);
      return;
    }

    classified_pub_ = nh.advertise<ClassifiedScan>("postfilter/classified", 10);
    surfaces_pub_ = nh.advertise<ReflectiveSurfaceArray>(topics::kPostFilterSurfaces, 1, true);
    history_pub_ = nh.advertise<ClassifiedScanArray>("postfilter/history", 1, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("postfilter/markers", 1, true);
    recovered_pub_ = nh.advertise<sensor_msgs::PointCloud2>("postfilter/recovered", 1, true);
    for (const char* layer :
         {"valid", "mirror", "transparent", "mirror_affected", "transparent_affected"})
      layer_pubs_.push_back(
          nh.advertise<sensor_msgs::PointCloud2>(std::string("postfilter/") + layer, 1, true));

    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    scan_sub_.subscribe(nh, topics::kPreFilterClassified, 20);
    tf_filter_ = std::make_unique<tf2_ros::MessageFilter<ClassifiedScan>>(
        scan_sub_, *tf_buffer_, fixed_frame_, tf_queue_size, nh);
    tf_filter_->registerCallback(&PostFilterNodelet::onScan, this);
    tf_filter_->registerFailureCallback(
        [this](const ClassifiedScan::ConstPtr& msg,
               tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
          ++dropped_without_pose_;
          NODELET_WARN_THROTTLE(
              5.0, "PostFilter: dropped scan at %.3f in '%s': no pose in '%s' (reason %d)",
              msg->header.stamp.toSec(), msg->header.frame_id.c_str(), fixed_frame_.c_str(),
              static_cast<int>(reason));
        });
    trigger_srv_ =
        nh.advertiseService("postfilter/trigger", &PostFilterNodelet::onTriggerService, this);
    trigger_sub_ = nh.subscribe<std_msgs::Empty>(
        "postfilter/trigger", 1, [this](const std_msgs::Empty::ConstPtr&) { startRun("topic"); });
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID("none");
    diagnostics_->add("History", this, &PostFilterNodelet::historyStatus);
    diagnostics_timer_ = nh.createWallTimer(
        ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

  void onScan(const ClassifiedScan::ConstPtr& msg) {
    geometry_msgs::TransformStamped pose_tf;
    try {
      pose_tf = tf_buffer_->lookupTransform(fixed_frame_, msg->header.frame_id, msg->header.stamp);
    } catch (const tf2::TransformException& e) {
      ++dropped_without_pose_;
      return;
    }
    EchoScan scan;
    std::string error;
    if (!fromMultiEchoScan(msg->scan, scan, error) || msg->labels.size() != scan.returns()) {
      ++rejected_;
      NODELET_WARN_THROTTLE(5.0, "PostFilter: dropped scan at %.3f: %s", msg->header.stamp.toSec(),
                            error.empty() ? "labels and returns differ in number" : error.c_str());
      return;
    }
    const geometry_msgs::Pose pose = toPoseMsg(pose_tf.transform);
    auto stored = StoredScan::fromScan(scan, msg->labels, fromPoseMsg(pose),
                                       static_cast<int64_t>(msg->header.stamp.toNSec()));
    if (!stored) {
      ++rejected_;
      return;
    }
    auto out = boost::make_shared<ClassifiedScan>(*msg);
    bool due = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      frame_id_ = msg->header.frame_id;
      labelAgainstGlobalSurfaces(*stored, surfaces_, options_, stored->labels);
      out->labels = stored->labels;
      history_.add(stored);
      due = pass_by_enabled_ && pass_by_.update(*stored);
    }
    out->fixed_frame = fixed_frame_;
    out->sensor_pose = pose;
    classified_pub_.publish(boost::shared_ptr<const ClassifiedScan>(out));
    if (due) startRun("pass-by");
  }

  bool onTriggerService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    response.success = startRun("service");
    response.message = response.success ? "classification run started"
                                        : "a run is in progress or the history is empty";
    return true;
  }

  // Starts a run on a snapshot of the history in the background; scans keep arriving meanwhile.
  bool startRun(const char* why) {
    if (running_.exchange(true)) return false;
    std::vector<std::shared_ptr<const StoredScan>> snapshot;
    std::vector<GlobalSurface> previous;
    PostFilterOptions options;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      snapshot.assign(history_.scans().begin(), history_.scans().end());
      previous = surfaces_;
      options = options_;
    }
    if (snapshot.empty()) {
      running_ = false;
      return false;
    }
    if (worker_.joinable()) worker_.join();
    NODELET_INFO("PostFilter: classification run (%s) over %zu scans", why, snapshot.size());
    worker_ = std::thread(
        [this, snapshot = std::move(snapshot), previous = std::move(previous), options] {
          ClassificationRun run = classify(snapshot, previous, options);
          publishRun(snapshot, run);
          running_ = false;
        });
    return true;
  }

  void publishRun(const std::vector<std::shared_ptr<const StoredScan>>& snapshot,
                  const ClassificationRun& run) {
    std::string frame_id;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      surfaces_ = run.surfaces;
      // Scans still in the history take the run's labels.
      for (size_t i = 0; i < snapshot.size(); ++i)
        const_cast<StoredScan&>(*snapshot[i]).labels = run.labels[i];
      frame_id = frame_id_;
      ++runs_;
      last_run_seconds_ = run.seconds;
    }
    NODELET_INFO("PostFilter: run took %.3f s, %zu surfaces", run.seconds, run.surfaces.size());
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = fixed_frame_;

    auto surfaces = boost::make_shared<ReflectiveSurfaceArray>();
    surfaces->header = header;
    auto markers = boost::make_shared<visualization_msgs::MarkerArray>();
    for (const GlobalSurface& s : run.surfaces) {
      const ReflectiveSurface msg = toSurfaceMsg(s);
      surfaces->surfaces.push_back(msg);

      visualization_msgs::Marker line;
      line.header = header;
      line.ns = "surfaces";
      line.id = static_cast<int>(s.id);
      line.type = visualization_msgs::Marker::LINE_LIST;
      line.pose.orientation.w = 1.0;
      line.scale.x = 0.06;
      line.color = colourOf(s.material);
      line.points = {msg.start, msg.end};
      markers->markers.push_back(line);
      visualization_msgs::Marker text = line;
      text.ns = "surface_labels";
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.points.clear();
      text.pose.position.x = 0.5 * (s.start.x() + s.end.x());
      text.pose.position.y = 0.5 * (s.start.y() + s.end.y());
      text.pose.position.z = 0.3;
      text.scale.z = 0.25;
      char label[96];
      std::snprintf(label, sizeof(label), "%u %s %.0f%%", s.id, materialName(s.material),
                    100.0 * s.confidence);
      text.text = label;
      markers->markers.push_back(text);
    }
    surfaces_pub_.publish(boost::shared_ptr<const ReflectiveSurfaceArray>(surfaces));
    markers_pub_.publish(boost::shared_ptr<const visualization_msgs::MarkerArray>(markers));
    recovered_pub_.publish(
        boost::shared_ptr<const sensor_msgs::PointCloud2>(toCloud(run.recovered, header)));
    const std::vector<std::vector<uint8_t>> layers = {{kValid, kReflective},
                                                      {kMirror},
                                                      {kTransparent},
                                                      {kMirrorAffected},
                                                      {kTransparentAffected}};
    for (size_t l = 0; l < layers.size(); ++l) {
      layer_pubs_[l].publish(boost::shared_ptr<const sensor_msgs::PointCloud2>(
          toCloud(layerPoints(snapshot, run.labels, layers[l], 0.02), header)));
    }
    if (history_pub_.getNumSubscribers() > 0) publishHistory(snapshot, run, header, frame_id);
  }

  void publishHistory(const std::vector<std::shared_ptr<const StoredScan>>& snapshot,
                      const ClassificationRun& run, const std_msgs::Header& header,
                      const std::string& frame_id) {
    auto history = boost::make_shared<ClassifiedScanArray>();
    history->header = header;
    history->scans.resize(snapshot.size());
    for (size_t i = 0; i < snapshot.size(); ++i) {
      const StoredScan& stored = *snapshot[i];
      ClassifiedScan& out = history->scans[i];
      out.header.stamp.fromNSec(static_cast<uint64_t>(stored.stamp_ns));
      out.header.frame_id = frame_id;
      out.scan.header = out.header;
      const EchoScan scan = stored.toEchoScan();
      out.scan.angle_min = scan.angle_min;
      out.scan.angle_increment = scan.angle_increment;
      out.scan.angle_max =
          scan.angle_min + scan.angle_increment * (scan.beams() ? scan.beams() - 1 : 0);
      out.scan.range_max = 60.0f;
      out.scan.ranges.resize(scan.beams());
      out.scan.intensities.resize(scan.beams());
      for (size_t b = 0; b < scan.beams(); ++b) {
        out.scan.ranges[b].echoes.assign(scan.ranges.begin() + scan.offsets[b],
                                         scan.ranges.begin() + scan.offsets[b + 1]);
        out.scan.intensities[b].echoes.assign(scan.intensities.begin() + scan.offsets[b],
                                              scan.intensities.begin() + scan.offsets[b + 1]);
      }
      out.labels = run.labels[i];
      out.fixed_frame = fixed_frame_;
      out.sensor_pose = toPoseMsg(stored.sensor_pose);
    }
    history_pub_.publish(boost::shared_ptr<const ClassifiedScanArray>(history));
  }

  void historyStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.summary(dropped_without_pose_ > 0 ? diagnostic_msgs::DiagnosticStatus::WARN
                                             : diagnostic_msgs::DiagnosticStatus::OK,
                   dropped_without_pose_ > 0 ? "scans dropped without pose" : "ok");
    status.add("Stored scans", history_.size());
    status.add("Bytes", history_.bytes());
    status.add("Bytes per stored scan", history_.size() ? history_.bytes() / history_.size() : 0);
    status.add("Evicted scans", history_.evicted());
    status.add("Dropped without pose", dropped_without_pose_.load());
    status.add("Rejected scans", rejected_.load());
    status.add("Classification runs", runs_);
    status.add("Last run (s)", last_run_seconds_);
    status.add("Surfaces", surfaces_.size());
  }

  std::string fixed_frame_, frame_id_;
  PostFilterOptions options_;
  bool pass_by_enabled_ = true;
  std::mutex mutex_;  // guards options_, history_, surfaces_, pass_by_, frame_id_, run statistics
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PostFilterConfig>> reconfigure_;
  ScanHistory history_;
  std::vector<GlobalSurface> surfaces_;
  PassByTrigger pass_by_;
  std::atomic<bool> running_{false};
  std::thread worker_;
  uint64_t runs_ = 0;
  double last_run_seconds_ = 0.0;
  std::atomic<uint64_t> dropped_without_pose_{0}, rejected_{0};
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  message_filters::Subscriber<ClassifiedScan> scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<ClassifiedScan>> tf_filter_;
  ros::Publisher classified_pub_, surfaces_pub_, history_pub_, markers_pub_, recovered_pub_;
  std::vector<ros::Publisher> layer_pubs_;
  ros::ServiceServer trigger_srv_;
  ros::Subscriber trigger_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::PostFilterNodelet, nodelet::Nodelet)
