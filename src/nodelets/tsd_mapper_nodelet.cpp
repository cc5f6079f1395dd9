// TsdMapper: the TSD grid mapper of src/core on LaserScan input, with odometry from tf when it
// exists, the map and pose out, map->odom (or map->sensor) tf, and the refined map rebuilt in
// the background from the post-filter's history.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <pluginlib/class_list_macros.hpp>

#include <malloc.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/io/params_file.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/mapper_scan_gate.h"
#include "reflection_classifier/mapper_tracking.h"
#include "reflection_classifier/parameters.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/history_msg.h"
#include "reflection_classifier/ros/map_messages.h"
#include "reflection_classifier/ros/parameters.h"
#include "reflection_classifier/ros/rejection_log.h"
#include "reflection_classifier/ros/wire_checks.h"
#include "reflection_classifier/scan_arrivals.h"
#include "reflection_classifier/trajectory_thinning.h"
#include "reflection_classifier/tsd_mapper.h"

namespace reflection_classifier {

class TsdMapperNodelet : public nodelet::Nodelet {
 public:
  ~TsdMapperNodelet() override {
    if (rebuild_.joinable()) rebuild_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // The same routine as classify_bag's --params: the node and the tool read alike.
    ChainOptions chain;
    std::vector<std::string> errors;
    loadComponentParameters(ChainComponent::kTsdMapper, lookupIn(pnh), chain, errors);
    if (!errors.empty())
      NODELET_ERROR("TsdMapper: bad parameters, using the defaults for them: %s",
                    joinErrors(errors).c_str());
    options_ = chain.mapper;
    refine_ = chain.refine_map;
    map_frame_ = pnh.param<std::string>("map_frame", "map");
    odom_frame_ = pnh.param<std::string>("odom_frame", "odom");
    base_frame_ = pnh.param<std::string>("base_frame", "base_link");
    std::string description_key;
    gate_ =
        MapperScanGate({/*mount_expected=*/pnh.searchParam("robot_description", description_key)});
    odom_wait_ = ros::Duration(std::max(0.0, pnh.param("odom_wait", 0.1)));
    save_prefix_ = pnh.param<std::string>("save_prefix", "tsd_map");
    const std::string mode = pnh.param<std::string>("mode", "mapping");
    map_file_ = pnh.param<std::string>("map_file", "");
    if (mode != "mapping" && mode != "localization")
      NODELET_ERROR("TsdMapper: mode must be mapping or localization, not '%s'; mapping",
                    mode.c_str());
    localizing_ = mode == "localization";
    // Localization keeps the loaded map as it is: no refinement from the history either.
    if (localizing_) refine_ = false;
    std::vector<double> initial;
    pnh.param("initial_pose", initial, std::vector<double>{0.0, 0.0, 0.0});
    std::string pose_error;
    if (initial.size() != 3 || !checkPose({initial[0], initial[1], initial[2]}, pose_error)) {
      NODELET_ERROR(
          "TsdMapper: initial_pose must be [x, y, yaw], three finite numbers within 99 km of "
          "the map origin; starting at [0, 0, 0]");
      initial = {0.0, 0.0, 0.0};
    }
    initial_pose_ = {initial[0], initial[1], initial[2]};
    mapper_ = std::make_unique<TsdMapperCore>(options_);
    mapper_->reset(initial_pose_);
    if (localizing_) loadMap();
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();

    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    tsd_pub_ = nh.advertise<sensor_msgs::Image>("tsd", 1);
    pose_pub_ = nh.advertise<geometry_msgs::PoseStamped>("pose", 10);
    trajectory_pub_ = nh.advertise<nav_msgs::Path>("trajectory", 1, true);
    trajectory_.header.frame_id = map_frame_;
    // Room for the scans that arrive while the first ones wait for odometry (5 x odom_wait).
    scan_sub_ = nh.subscribe("scan", 50, &TsdMapperNodelet::onScan, this);
    if (refine_)
      history_sub_ = nh.subscribe("postfilter/history", 1, &TsdMapperNodelet::onHistory, this);
    map_srv_ = nh.advertiseService("static_map", &TsdMapperNodelet::onGetMap, this);
    save_srv_ = nh.advertiseService("save_map", &TsdMapperNodelet::onSave, this);
    reset_srv_ = nh.advertiseService("reset", &TsdMapperNodelet::onReset, this);
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID("none");
    diagnostics_->add("Mapper", this, &TsdMapperNodelet::mapperStatus);
    diagnostics_timer_ = nh.createWallTimer(
        ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    double map_period = pnh.param("map_period", 1.0);
    if (!(map_period > 0.0)) {
      NODELET_ERROR("TsdMapper: map_period must be > 0 s, not %g; using 1 s", map_period);
      map_period = 1.0;
    }
    map_timer_ = nh.createWallTimer(ros::WallDuration(map_period),
                                    [this](const ros::WallTimerEvent&) { publishMap(); });
  }

  // Localization: the saved grid of ~map_file is the map; without it every scan is dropped
  // (building a new map instead is not what was asked for).
  void loadMap() {
    TsdGrid map(options_.grid);
    std::string error;
    if (map_file_.empty())
      error = "~map_file is empty (a .tsd file written by save_map)";
    else if (!map.load(map_file_, error))
      error = "cannot load " + map_file_ + ": " + error;
    std::lock_guard<std::mutex> lock(mutex_);
    map_error_ = error;
    if (!error.empty()) {
      NODELET_ERROR("TsdMapper: localization mode without a map: %s", error.c_str());
      return;
    }
    mapper_->localizeIn(std::move(map), initial_pose_);
    NODELET_INFO("TsdMapper: localizing in %s from [%.2f, %.2f, %.2f]", map_file_.c_str(),
                 initial_pose_.x, initial_pose_.y, initial_pose_.yaw);
  }

  void reject(const sensor_msgs::LaserScan& msg, const std::string& reason) {
    rejections_.add(reason);
    NODELET_WARN_THROTTLE(5.0, "TsdMapper: dropped scan at %.3f in '%s': %s",
                          msg.header.stamp.toSec(), msg.header.frame_id.c_str(), reason.c_str());
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    arrivals_.add(msg->header.seq, (ros::Time::now() - msg->header.stamp).toSec());
    std::string error;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error = map_error_;
    }
    if (!error.empty()) {
      reject(*msg, "localization mode without a map: " + error);
      return;
    }
    if (!checkScanAngles(msg->angle_min, msg->angle_increment, msg->ranges.size(), error)) {
      reject(*msg, error);
      return;
    }
    if (msg->ranges.size() > kMaxScanBeams) {
      reject(*msg, std::to_string(msg->ranges.size()) + " beams; no scanner sends more than " +
                       std::to_string(kMaxScanBeams));
      return;
    }
    if (!msg->intensities.empty() && msg->intensities.size() != msg->ranges.size()) {
      reject(*msg, std::to_string(msg->ranges.size()) + " ranges but " +
                       std::to_string(msg->intensities.size()) + " intensities");
      return;
    }
    RangeScan scan;
    scan.ranges = msg->ranges;
    scan.angles.resize(msg->ranges.size());
    for (size_t i = 0; i < scan.angles.size(); ++i)
      scan.angles[i] = msg->angle_min + i * msg->angle_increment;
    // tf's answers for the gate: odometry at the stamp (waited for as the gate says) and,
    // without it, the sensor's mount on base_frame.
    const std::string& sensor_frame = msg->header.frame_id;
    MapperScanGate::Input input;
    std::string tf_error;
    if (!odom_frame_.empty()) {
      std::unique_lock<std::mutex> wait_lock(mutex_);
      const bool wait = gate_.waitsForOdometry();
      wait_lock.unlock();
      input.odometry = lookupPose(odom_frame_, sensor_frame, msg->header.stamp,
                                  wait ? odom_wait_ : ros::Duration(0), tf_error);
      // An odometry pose that is no pose (NaN, beyond the map) would carry the mapper with it.
      if (input.odometry && !checkPose(*input.odometry, error)) {
        reject(*msg, "odometry: " + error);
        return;
      }
    }
    input.has_base = !base_frame_.empty() && base_frame_ != sensor_frame;
    if (!input.odometry && input.has_base)
      input.mount = lookupPose(base_frame_, sensor_frame, ros::Time(0), ros::Duration(0), error);
    input.clock_ns = static_cast<int64_t>(ros::WallTime::now().toNSec());
    std::unique_lock<std::mutex> gate_lock(mutex_);
    const MapperScanGate::Decision decision = gate_.decide(input);
    gate_lock.unlock();
    if (decision.verdict == MapperScanGate::Verdict::kDropWaitingForMount) return;
    if (decision.verdict == MapperScanGate::Verdict::kDropNoOdometry) {
      NODELET_WARN_THROTTLE(5.0,
                            "TsdMapper: dropped scan at %.3f: no odometry (%s -> %s) within "
                            "%.2f s: %s",
                            msg->header.stamp.toSec(), odom_frame_.c_str(), sensor_frame.c_str(),
                            odom_wait_.toSec(), tf_error.c_str());
      // The last correction at this stamp too: once the scan's odometry arrives, tf has its pose
      // in the map for the post-filter (at the end of a run no later correction would cover it).
      if (decision.resend_correction)
        broadcaster_->sendTransform(toTransformMsg(*decision.resend_correction, msg->header.stamp,
                                                   map_frame_, odom_frame_));
      return;
    }
    MapperUpdate update;
    Pose2D correction;
    bool starts_loss;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      update = mapper_->addScan(scan, decision.odometry_delta,
                                static_cast<int64_t>(msg->header.stamp.toNSec()));
      correction = gate_.placeInMap(decision, update.pose);
      starts_loss = tracking_.add(update, ros::WallTime::now().toSec());
    }
    if (starts_loss)
      NODELET_WARN("TsdMapper: lost at %.3f: %s", msg->header.stamp.toSec(),
                   lostReason(update).c_str());
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = msg->header.stamp;
    pose.header.frame_id = map_frame_;
    pose.pose = toPoseMsg(update.pose);
    pose_pub_.publish(pose);
    if (update.integrated || (localizing_ && update.registered)) {
      std::lock_guard<std::mutex> lock(trajectory_mutex_);
      appendThinned(trajectory_.poses, pose, kMaxTrajectoryPoses);
    }
    // With odometry the mapper corrects it (map->odom); without, it places the base or the
    // sensor.
    const std::string& child = decision.child == MapperScanGate::MapChild::kOdometry ? odom_frame_
                               : decision.child == MapperScanGate::MapChild::kBase   ? base_frame_
                                                                                     : sensor_frame;
    broadcaster_->sendTransform(toTransformMsg(correction, msg->header.stamp, map_frame_, child));
  }

  // tf's pose of `frame` in `parent` at `stamp`, waited for up to `wait`; none with `error`.
  std::optional<Pose2D> lookupPose(const std::string& parent, const std::string& frame,
                                   const ros::Time& stamp, const ros::Duration& wait,
                                   std::string& error) {
    try {
      return fromPoseMsg(
          toPoseMsg(tf_buffer_->lookupTransform(parent, frame, stamp, wait).transform));
    } catch (const tf2::TransformException& e) {
      error = e.what();
      return std::nullopt;
    }
  }

  // The refined map: the grid rebuilt from the history's poses and labels, in the background,
  // then swapped in.
  void onHistory(const ClassifiedHistory::ConstPtr& msg) {
    const std::string error = historyMsgError(*msg);
    if (!error.empty()) {
      rejections_.add("postfilter/history: " + error);
      NODELET_ERROR("TsdMapper: postfilter/history dropped: %s", error.c_str());
      return;
    }
    if (rebuilding_.exchange(true)) return;
    if (rebuild_.joinable()) rebuild_.join();
    rebuild_ = std::thread([this, history = msg]() mutable {
      // Straight from the message: a copy of the history as stored scans beside it cost as
      // much memory again, at the cap 70 MB while the map was built.
      const size_t received = historyScans(*history);
      TsdGrid grid(options_.grid);
      rebuildMap(
          received,
          [&](size_t i, Pose2D& pose) {
            const HistoryEntry entry = historyEntry(*history, i);
            pose = entry.sensor_pose;
            return mappingScan(entry.scan, entry.labels);
          },
          grid);
      history.reset();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        mapper_->grid().swap(grid);
      }
      NODELET_INFO("TsdMapper: map refined from %zu history scans", received);
      malloc_trim(0);
      rebuilding_ = false;
    });
  }

  nav_msgs::OccupancyGrid currentMap() {
    OccupancyMap map;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      map = toOccupancy(mapper_->grid());
    }
    return toOccupancyGridMsg(map, map_frame_, ros::Time::now());
  }

  void publishMap() {
    if (!mapper_) return;
    const nav_msgs::OccupancyGrid grid = currentMap();
    if (grid.data.empty()) return;
    map_pub_.publish(grid);
    metadata_pub_.publish(grid.info);
    {
      std::lock_guard<std::mutex> lock(trajectory_mutex_);
      trajectory_.header.stamp = grid.header.stamp;
      trajectory_pub_.publish(trajectory_);
    }
    if (tsd_pub_.getNumSubscribers() == 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    tsd_pub_.publish(tsdImage(mapper_->grid(), grid.info, grid.header));
  }

  bool onGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& response) {
    response.map = currentMap();
    return true;
  }

  bool onSave(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    if (localizing_) {
      response.success = false;
      response.message = "localization mode: the map is " + map_file_ + " and stays as it is";
      return true;
    }
    OccupancyMap map;
    bool grid_saved;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      map = toOccupancy(mapper_->grid());
      grid_saved = mapper_->grid().save(save_prefix_ + ".tsd");
    }
    std::string error;
    response.success = saveMapFiles(map, save_prefix_, error) && grid_saved;
    response.message = response.success
                           ? "saved " + save_prefix_ + ".pgm/.yaml/.png/.tsd"
                           : (error.empty() ? "cannot write " + save_prefix_ + ".tsd" : error);
    return true;
  }

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    if (localizing_) {
      loadMap();
    } else {
      std::lock_guard<std::mutex> lock(mutex_);
      mapper_->reset(initial_pose_);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    gate_.reset();
    std::lock_guard<std::mutex> trajectory_lock(trajectory_mutex_);
    trajectory_.poses.clear();
    response.success = true;
    response.message = localizing_ ? "pose reset to the initial pose" : "map cleared";
    return true;
  }

  void mapperStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::string map_error;
    MapperScanGate gate;
    MapperTracking tracking;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      map_error = map_error_;
      gate = gate_;
      tracking = tracking_;
    }
    const double now = ros::WallTime::now().toSec();
    const bool dropping = rejections_.count() > 0 || gate.droppedWithoutOdometry() > 0 ||
                          arrivals_.droppedInQueue() > 0;
    if (!map_error.empty())
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no map: " + map_error);
    else if (tracking.lost())
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "lost");
    else if (tracking.recentlyLost(now))
      status.summary(
          diagnostic_msgs::DiagnosticStatus::WARN,
          "lost " + std::to_string(tracking.secondsSinceLoss(now)) + " s ago, tracking again");
    else
      status.summary(dropping ? diagnostic_msgs::DiagnosticStatus::WARN
                              : diagnostic_msgs::DiagnosticStatus::OK,
                     dropping ? "scans dropped (see the counts)" : "ok");
    status.add("Mode", localizing_ ? "localization in " + map_file_ : std::string("mapping"));
    status.add("Lost", tracking.lost() ? "yes" : "no");
    status.add("Times lost", tracking.timesLost());
    status.add("Correction over the last scans (m)", tracking.recentCorrection());
    status.add("Share of scan points on the map", tracking.recentInlierShare());
    status.add("Scans mapped", tracking.scans());
    status.add("Registrations rejected (pose from the prediction)", tracking.unregistered());
    status.add("Scans dropped: bad angles, lengths or odometry", rejections_.count());
    status.add("Last rejection", rejections_.last());
    status.add("Scans dropped: odometry missing", gate.droppedWithoutOdometry());
    status.add("Scans dropped: waiting for the base_frame mount in tf",
               gate.droppedWaitingForMount());
    status.add("Scans dropped: input queue full", arrivals_.droppedInQueue());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status.add("Scans not integrated: pose outside the grid's extent",
                 mapper_->grid().rejectedScans());
    }
    status.add("Scans late (processed > 0.25 s after their stamp)", arrivals_.late());
    status.add("Odometry", gate.odometrySeen() ? odom_frame_ : std::string("none seen"));
    std::lock_guard<std::mutex> lock(mutex_);
    if (gate.odometrySeen()) {
      status.add("Odometry calibration", options_.calibrate_odometry
                                             ? mapper_->odometryCalibration().summary()
                                             : std::string("off"));
      status.addf("Odometry turn missed lately (rad/m)", "%+.4f",
                  mapper_->unexplainedTurn().perMetre());
    }
    status.add("Partitions", mapper_->grid().partitions());
    status.add("Bytes", mapper_->grid().bytes());
  }

  TsdMapperOptions options_;
  std::unique_ptr<TsdMapperCore> mapper_;
  Pose2D initial_pose_;  // the sensor's pose in the map at the first scan
  std::mutex mutex_;     // guards mapper_, gate_, tracking_ and map_error_
  MapperScanGate gate_;
  ros::Duration odom_wait_;
  static constexpr size_t kMaxTrajectoryPoses = 20000;
  std::mutex trajectory_mutex_;  // guards trajectory_
  nav_msgs::Path trajectory_;    // the poses of the integrated scans
  std::string map_frame_, odom_frame_, base_frame_, save_prefix_;
  bool refine_ = true;
  bool localizing_ = false;
  std::string map_file_;
  std::string map_error_;    // guarded by mutex_
  MapperTracking tracking_;  // guarded by mutex_; on the wall clock
  std::atomic<bool> rebuilding_{false};
  std::thread rebuild_;
  ScanArrivals arrivals_;
  RejectionLog rejections_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diagnostics_timer_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> broadcaster_;
  ros::Publisher map_pub_, metadata_pub_, tsd_pub_, pose_pub_, trajectory_pub_;
  ros::Subscriber scan_sub_, history_sub_;
  ros::ServiceServer map_srv_, save_srv_, reset_srv_;
  ros::WallTimer map_timer_;
};

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::TsdMapperNodelet, nodelet::Nodelet)
