// PostFilter: the glue around the core's PostFilter. A scan's pose is the one it carries
// in fixed_frame, else tf's at its stamp (the mapper's), waited for in a bounded queue; scans
// without one are dropped and counted. Classification runs (service, topic, pass-by) go to a
// worker that runs them one after the other, each on the history as it was when it was asked
// for, so the same scans give the same surfaces as classify_bag. Publishes labels, surfaces,
// layers and the history. Known surfaces come from ~surfaces_file at start and go back to it
// through postfilter/save_surfaces (and at shutdown, when asked to). In a fleet the surfaces of
// every run also go to ~shared_surfaces_topic, and the other robots' from there are merged in.
// postfilter/scan gives a navigation stack each scan's nearest real obstacles, the known glass
// and mirrors among them, while someone listens.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <boost/weak_ptr.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <malloc.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/PostFilterConfig.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/io/params_file.h"
#include "reflection_classifier/io/surface_file.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/latest_only_queue.h"
#include "reflection_classifier/navigation_scan.h"
#include "reflection_classifier/parameters.h"
#include "reflection_classifier/postfilter_stage.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/display.h"
#include "reflection_classifier/ros/history_msg.h"
#include "reflection_classifier/ros/navigation_scan_msg.h"
#include "reflection_classifier/ros/parameters.h"
#include "reflection_classifier/ros/rejection_log.h"
#include "reflection_classifier/ros/topics.h"
#include "reflection_classifier/scan_arrivals.h"

namespace reflection_classifier {

class PostFilterNodelet : public nodelet::Nodelet {
 public:
  ~PostFilterNodelet() override {
    runs_.stop();
    if (worker_.joinable()) worker_.join();
    if (save_on_shutdown_) {
      std::string message;
      if (saveSurfaces(message))
        ROS_INFO("PostFilter: %s", message.c_str());
      else
        ROS_ERROR("PostFilter: %s", message.c_str());
    }
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    fixed_frame_ = pnh.param<std::string>("fixed_frame", "map");
    // Every threshold from the parameter server, checked by the core's table; the live-tunable
    // ones then come through dynamic_reconfigure (which clamps them to cfg/PostFilter.cfg).
    // The same routine as classify_bag's --params: the node and the tool read alike.
    ChainOptions chain;
    std::vector<std::string> errors;
    loadComponentParameters(ChainComponent::kPostFilter, lookupIn(pnh), chain, errors);
    if (!errors.empty())
      NODELET_ERROR("PostFilter: bad parameters, using the defaults for them: %s",
                    joinErrors(errors).c_str());
    classifier_ = std::make_unique<PostFilter>(chain.classifier);
    surfaces_file_ = pnh.param<std::string>("surfaces_file", "");
    save_on_shutdown_ = pnh.param("save_surfaces_on_shutdown", false) && !surfaces_file_.empty();
    reconfigure_ =
        std::make_unique<dynamic_reconfigure::Server<PostFilterConfig>>(config_mutex_, pnh);
    reconfigure_->setCallback([this](PostFilterConfig& config, uint32_t) {
      PostFilterOptions options = classifier_->postFilterOptions();
      std::vector<std::string> errors;
      if (!loadParameters(lookupIn(config), options, errors)) {
        NODELET_ERROR("PostFilter: rejected parameters: %s; keeping the previous ones",
                      joinErrors(errors).c_str());
        return;
      }
      classifier_->setPostFilterOptions(options);
    });
    // A scan without a pose waits in this queue until tf has one at its stamp; when tf lags by
    // more scans than this, the oldest waiting scan is dropped and counted.
    const int tf_queue_size = pnh.param("tf_queue_size", 50);
    if (tf_queue_size < 1 || tf_queue_size > 10000) {
      NODELET_FATAL("PostFilter: tf_queue_size must be in [1, 10000], it is %d", tf_queue_size);
      return;
    }

    classified_pub_ = nh.advertise<ClassifiedScan>("postfilter/classified", 10);
    navigation_pub_ = nh.advertise<sensor_msgs::LaserScan>(topics::kPostFilterScan, 10);
    surfaces_pub_ = nh.advertise<ReflectiveSurfaceArray>(topics::kPostFilterSurfaces, 1, true);
    // Not latched: roscpp keeps a latched message twice, as the object and serialized, until
    // the next one, which for the whole history is held between runs for nobody. The mapper
    // subscribes from start.
    history_pub_ = nh.advertise<ClassifiedHistory>("postfilter/history", 1);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("postfilter/markers", 1, true);
    recovered_pub_ = nh.advertise<sensor_msgs::PointCloud2>("postfilter/recovered", 1, true);
    for (const char* layer :
         {"valid", "mirror", "transparent", "mirror_affected", "transparent_affected"})
      layer_pubs_.push_back(
          nh.advertise<sensor_msgs::PointCloud2>(std::string("postfilter/") + layer, 1, true));

    tf_buffer_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    tf_filter_ = std::make_unique<tf2_ros::MessageFilter<ClassifiedScan>>(
        *tf_buffer_, fixed_frame_, static_cast<uint32_t>(tf_queue_size), nh);
    tf_filter_->registerCallback(&PostFilterNodelet::onPosedByTf, this);
    tf_filter_->registerFailureCallback(
        [this](const ClassifiedScan::ConstPtr& msg,
               tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
          ++dropped_without_pose_;
          ++left_tf_;
          NODELET_WARN_THROTTLE(
              5.0, "PostFilter: dropped scan at %.3f in '%s': no pose in '%s' (%s)",
              msg->header.stamp.toSec(), msg->header.frame_id.c_str(), fixed_frame_.c_str(),
              reason == tf2_ros::filter_failure_reasons::OutTheBack ? "older than tf's buffer"
              : reason == tf2_ros::filter_failure_reasons::EmptyFrameID
                  ? "empty frame id"
                  : "tf did not have it before the queue overflowed");
        });
    // Every scan belongs in the history: the queue rides out a busy manager as the mapper's does.
    scan_sub_ = nh.subscribe(topics::kPreFilterClassified, 50, &PostFilterNodelet::onScan, this);
    trigger_srv_ =
        nh.advertiseService("postfilter/trigger", &PostFilterNodelet::onTriggerService, this);
    trigger_sub_ = nh.subscribe<std_msgs::Empty>(
        "postfilter/trigger", 1, [this](const std_msgs::Empty::ConstPtr&) { requestRun("topic"); });
    save_srv_ =
        nh.advertiseService("postfilter/save_surfaces", &PostFilterNodelet::onSaveService, this);
    const std::string shared_topic = pnh.param<std::string>("shared_surfaces_topic", "");
    if (!shared_topic.empty()) {
      // Latched: a robot that starts later gets every other robot's latest surfaces at once.
      shared_pub_ = nh.advertise<ReflectiveSurfaceArray>(shared_topic, 1, true);
      shared_sub_ = nh.subscribe(shared_topic, 10, &PostFilterNodelet::onSharedSurfaces, this);
    }
    loadSurfaces();
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID("none");
    diagnostics_->add("History", this, &PostFilterNodelet::historyStatus);
    diagnostics_timer_ = nh.createWallTimer(
        ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    worker_ = std::thread([this] { runWorker(); });
  }

  // A scan that carries its pose in the fixed frame goes straight on; others wait for tf.
  void onScan(const ClassifiedScan::ConstPtr& msg) {
    arrivals_.add(msg->header.seq);
    if (msg->fixed_frame == fixed_frame_) {
      addScan(msg, fromPoseMsg(msg->sensor_pose));
    } else {
      ++sent_to_tf_;
      tf_filter_->add(msg);
    }
  }

  void onPosedByTf(const ClassifiedScan::ConstPtr& msg) {
    ++left_tf_;
    try {
      const geometry_msgs::TransformStamped pose =
          tf_buffer_->lookupTransform(fixed_frame_, msg->header.frame_id, msg->header.stamp);
      addScan(msg, fromPoseMsg(toPoseMsg(pose.transform)), &pose.transform);
    } catch (const tf2::TransformException& e) {
      ++dropped_without_pose_;
      NODELET_WARN_THROTTLE(5.0, "PostFilter: dropped scan at %.3f: %s", msg->header.stamp.toSec(),
                            e.what());
    }
  }

  void reject(const ClassifiedScan& msg, const std::string& reason) {
    rejections_.add(reason);
    NODELET_WARN_THROTTLE(5.0, "PostFilter: dropped scan at %.3f in '%s': %s",
                          msg.header.stamp.toSec(), msg.header.frame_id.c_str(), reason.c_str());
  }

  void addScan(const ClassifiedScan::ConstPtr& msg, const Pose2D& pose,
               const geometry_msgs::Transform* transform = nullptr) {
    EchoScan scan;
    std::string error;
    if (!fromMultiEchoScan(msg->scan, scan, error)) {
      reject(*msg, error);
      return;
    }
    if (msg->labels.size() != scan.returns()) {
      reject(*msg, std::to_string(msg->labels.size()) + " labels for " +
                       std::to_string(scan.returns()) + " returns");
      return;
    }
    if (!checkPose(pose, error)) {
      reject(*msg, error);
      return;
    }
    PostFilter::Added added;
    if (!classifier_->addScan(scan, msg->labels, pose,
                              static_cast<int64_t>(msg->header.stamp.toNSec()), added)) {
      reject(*msg, added.rejected);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(frame_mutex_);
      frame_id_ = msg->header.frame_id;
    }
    // First: a costmap waits for it, nothing waits for the labels.
    if (navigation_pub_.getNumSubscribers() > 0)
      publishNavigationScan(*msg, scan, added.labels, pose);
    auto out = boost::make_shared<ClassifiedScan>(*msg);
    out->labels = std::move(added.labels);
    out->fixed_frame = fixed_frame_;
    // The sensor height stays as tf gives it.
    out->sensor_pose = transform ? toPoseMsg(*transform) : msg->sensor_pose;
    classified_pub_.publish(boost::shared_ptr<const ClassifiedScan>(out));
    if (added.run_due) requestRun(added.run_reason);
  }

  // The scan's nearest real obstacles with the known glass and specular surfaces as obstacles
  // (navigation_scan.h), on the pose the scan was labelled on.
  void publishNavigationScan(const ClassifiedScan& msg, const EchoScan& scan,
                             const std::vector<uint8_t>& labels, const Pose2D& pose) {
    NavigationScan navigation;
    navigationScan(scan, labels, classifier_->surfaces(), pose,
                   navigationScanOptions(classifier_->postFilterOptions()), navigation);
    auto out = boost::make_shared<sensor_msgs::LaserScan>();
    toNavigationScanMsg(msg.header, msg.scan, navigation, *out);
    navigation_pub_.publish(boost::shared_ptr<const sensor_msgs::LaserScan>(out));
  }

  // The surfaces of ~surfaces_file, if it names one that exists (a first visit has none yet):
  // labels from the first scan on, and published at once for the pre-filter and rviz.
  void loadSurfaces() {
    if (surfaces_file_.empty()) return;
    std::error_code code;
    if (!std::filesystem::exists(surfaces_file_, code)) {
      NODELET_INFO("PostFilter: no surfaces file %s yet; starting without known surfaces",
                   surfaces_file_.c_str());
      return;
    }
    SurfacesFile file;
    std::vector<std::string> errors;
    if (!readSurfacesFile(surfaces_file_, file, errors)) {
      NODELET_ERROR("PostFilter: ignoring the surfaces file: %s", joinErrors(errors).c_str());
      return;
    }
    if (!file.frame_id.empty() && file.frame_id != fixed_frame_) {
      NODELET_ERROR("PostFilter: ignoring the surfaces of %s: they are in frame '%s', not in '%s'",
                    surfaces_file_.c_str(), file.frame_id.c_str(), fixed_frame_.c_str());
      return;
    }
    classifier_->setSurfaces(file.surfaces);
    loaded_surfaces_ = file.surfaces.size();
    NODELET_INFO("PostFilter: %zu known surfaces from %s", file.surfaces.size(),
                 surfaces_file_.c_str());
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = fixed_frame_;
    publishSurfaces(file.surfaces, header, true);
  }

  // Another robot's surfaces (told apart by the publishing node: one manager per robot).
  void onSharedSurfaces(const ros::MessageEvent<const ReflectiveSurfaceArray>& event) {
    const std::string robot = event.getPublisherName();
    if (robot == ros::this_node::getName()) return;
    const ReflectiveSurfaceArray& msg = *event.getConstMessage();
    if (msg.header.frame_id != fixed_frame_) {
      ++shared_rejected_;
      NODELET_WARN_THROTTLE(5.0, "PostFilter: ignoring the surfaces of %s: in frame '%s', not '%s'",
                            robot.c_str(), msg.header.frame_id.c_str(), fixed_frame_.c_str());
      return;
    }
    std::vector<GlobalSurface> theirs;
    for (const ReflectiveSurface& s : msg.surfaces) theirs.push_back(fromSurfaceMsg(s));
    classifier_->mergeShared(robot, theirs);
    ++shared_received_;
    publishSurfaces(classifier_->surfaces(), msg.header, false);
  }

  bool saveSurfaces(std::string& message) {
    if (surfaces_file_.empty()) {
      message = "no ~surfaces_file to save the surfaces to";
      return false;
    }
    SurfacesFile file;
    file.frame_id = fixed_frame_;
    file.surfaces = classifier_->surfaces();
    std::string error;
    if (!writeSurfacesFile(surfaces_file_, file, error)) {
      message = "surfaces not saved: " + error;
      return false;
    }
    message = std::to_string(file.surfaces.size()) + " surfaces saved to " + surfaces_file_;
    return true;
  }

  bool onSaveService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    response.success = saveSurfaces(response.message);
    if (response.success)
      NODELET_INFO("PostFilter: %s", response.message.c_str());
    else
      NODELET_ERROR("PostFilter: %s", response.message.c_str());
    return true;
  }

  bool onTriggerService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    response.success = requestRun("service");
    response.message = response.success ? "classification run queued" : "the history is empty";
    return true;
  }

  // Hands the worker a run on the history as it is now (superseding one still waiting).
  bool requestRun(const char* why) {
    PostFilter::Snapshot snapshot = classifier_->snapshot();
    if (snapshot.scans.empty()) return false;
    NODELET_INFO("PostFilter: classification run (%s) over %zu scans", why, snapshot.scans.size());
    runs_.put(std::move(snapshot));
    return true;
  }

  void runWorker() {
    while (std::optional<PostFilter::Snapshot> snapshot = runs_.take()) {
      {
        ClassificationRun run = classifier_->run(*snapshot);
        // The snapshot's scans hold the run's labels now: the layers and the history message
        // read them there, and the run's own copy (a byte a return, 11 MB at the history cap)
        // goes before they are built.
        std::vector<std::vector<uint8_t>>().swap(run.labels);
        publishRun(snapshot->scans, run);
      }
      snapshot.reset();
      // A run's working memory, freed on this thread's malloc arena, goes back to the system
      // instead of staying in the manager's RSS until the next run.
      malloc_trim(0);
    }
  }

  void publishRun(const std::vector<std::shared_ptr<const StoredScan>>& snapshot,
                  const ClassificationRun& run) {
    std::string frame_id;
    {
      std::lock_guard<std::mutex> lock(frame_mutex_);
      frame_id = frame_id_;
    }
    NODELET_INFO("PostFilter: run took %.3f s, %zu surfaces", run.seconds, run.surfaces.size());
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = fixed_frame_;

    publishSurfaces(run.surfaces, header, true);
    recovered_pub_.publish(
        boost::shared_ptr<const sensor_msgs::PointCloud2>(pointCloud(run.recovered, header)));
    const std::vector<std::vector<uint8_t>> layers = {{kValid, kReflective},
                                                      {kMirror},
                                                      {kTransparent},
                                                      {kMirrorAffected},
                                                      {kTransparentAffected}};
    for (size_t l = 0; l < layers.size(); ++l) {
      layer_pubs_[l].publish(boost::shared_ptr<const sensor_msgs::PointCloud2>(
          pointCloud(layerPoints(snapshot, layers[l], 0.02), header)));
    }
    if (history_pub_.getNumSubscribers() > 0) publishHistory(snapshot, header, frame_id);
  }

  // `share`: also to the fleet (the surfaces of a run or a file, not the echo of a merge).
  void publishSurfaces(const std::vector<GlobalSurface>& list, const std_msgs::Header& header,
                       bool share) {
    auto surfaces = boost::make_shared<ReflectiveSurfaceArray>();
    surfaces->header = header;
    for (const GlobalSurface& s : list) surfaces->surfaces.push_back(toSurfaceMsg(s));
    surfaces_pub_.publish(boost::shared_ptr<const ReflectiveSurfaceArray>(surfaces));
    if (share && shared_pub_)
      shared_pub_.publish(boost::shared_ptr<const ReflectiveSurfaceArray>(surfaces));
    markers_pub_.publish(
        boost::make_shared<const visualization_msgs::MarkerArray>(surfaceMarkers(list, header)));
  }

  void publishHistory(const std::vector<std::shared_ptr<const StoredScan>>& snapshot,
                      const std_msgs::Header& header, const std::string& frame_id) {
    // While a subscriber in this process (the mapper's rebuild) still holds the last history, it
    // would drop a new one; building it anyway held two at once, 6 bytes a return each.
    if (!last_history_.expired()) {
      ++histories_held_back_;
      return;
    }
    const auto history =
        boost::make_shared<const ClassifiedHistory>(toHistoryMsg(snapshot, header, frame_id));
    last_history_ = history;
    history_pub_.publish(history);
  }

  void historyStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    const PostFilter::Statistics stats = classifier_->statistics();
    const bool dropping =
        dropped_without_pose_ > 0 || arrivals_.droppedInQueue() > 0 || rejections_.count() > 0;
    status.summary(
        dropping ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK,
        dropping ? "scans dropped (see the counts)" : "ok");
    status.add("Stored scans", stats.stored_scans);
    status.add("Bytes", stats.bytes);
    status.add("Bytes per stored scan", stats.stored_scans ? stats.bytes / stats.stored_scans : 0);
    status.add("Evicted scans", stats.evicted);
    status.add("Dropped without pose", dropped_without_pose_.load());
    status.add("Dropped before arrival (input queue full)", arrivals_.droppedInQueue());
    status.add("Waiting for a pose in tf", sent_to_tf_.load() - left_tf_.load());
    status.add("Rejected scans", rejections_.count());
    status.add("Last rejection", rejections_.last());
    status.add("Classification runs", stats.runs);
    status.add("Runs waiting", runs_.waiting() ? 1 : 0);
    status.add("Runs superseded while waiting", runs_.superseded());
    status.add("Histories held back (the last still in use)", histories_held_back_.load());
    status.add("Last run (s)", stats.last_run_seconds);
    status.add("Surfaces", stats.surfaces);
    status.add("Surfaces file", surfaces_file_);
    status.add("Known surfaces loaded", loaded_surfaces_);
    status.add("Surface sets from other robots", shared_received_.load());
    status.add("Surface sets from other robots ignored (frame)", shared_rejected_.load());
  }

  std::string fixed_frame_;
  std::unique_ptr<PostFilter> classifier_;
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PostFilterConfig>> reconfigure_;
  LatestOnlyQueue<PostFilter::Snapshot> runs_;  // to the worker
  std::mutex frame_mutex_;                      // guards frame_id_
  std::string frame_id_;
  std::thread worker_;
  ScanArrivals arrivals_;
  std::atomic<uint64_t> dropped_without_pose_{0};
  boost::weak_ptr<const ClassifiedHistory> last_history_;  // the worker's alone
  std::atomic<uint64_t> histories_held_back_{0};
  std::atomic<uint64_t> sent_to_tf_{0}, left_tf_{0};  // scans into and out of tf_filter_
  RejectionLog rejections_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::MessageFilter<ClassifiedScan>> tf_filter_;
  ros::Subscriber scan_sub_;
  ros::Publisher classified_pub_, navigation_pub_, surfaces_pub_, history_pub_, markers_pub_,
      recovered_pub_;
  std::vector<ros::Publisher> layer_pubs_;
  ros::ServiceServer trigger_srv_, save_srv_;
  std::string surfaces_file_;
  bool save_on_shutdown_ = false;
  size_t loaded_surfaces_ = 0;
  ros::Publisher shared_pub_;
  ros::Subscriber shared_sub_;
  std::atomic<uint64_t> shared_received_{0}, shared_rejected_{0};
  ros::Subscriber trigger_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::PostFilterNodelet, nodelet::Nodelet)
