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

#include "reflection_classifier/ClassifiedScanArray.h"
#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/io/params_file.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/parameters.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/map_messages.h"
#include "reflection_classifier/ros/parameters.h"
#include "reflection_classifier/ros/rejection_log.h"
#include "reflection_classifier/ros/wire_checks.h"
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
    expect_mount_ = pnh.searchParam("robot_description", description_key);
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
    // The pre-filter numbers its scans: a gap is what this subscriber's queue dropped.
    if (last_seq_ != 0 && msg->header.seq > last_seq_ + 1)
      dropped_in_queue_ += msg->header.seq - last_seq_ - 1;
    last_seq_ = msg->header.seq;
    if ((ros::Time::now() - msg->header.stamp).toSec() > kLateAfter) ++late_;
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
    // Odometry, when tf has it: the sensor's motion in the odometry frame since the last scan.
    // The first scans, and all once tf has shown odometry, wait for it (up to odom_wait); after
    // odometry was seen a scan without it is dropped:
    // a scan that overtook its odom tf must not be predicted blind nor switch the map frame's
    // child from odom to base_frame.
    std::optional<Pose2D> delta;
    std::optional<Pose2D> odom_sensor;
    std::string tf_error;
    if (!odom_frame_.empty() &&
        tf_buffer_->canTransform(odom_frame_, msg->header.frame_id, msg->header.stamp,
                                 waitsForOdometry() ? odom_wait_ : ros::Duration(0), &tf_error)) {
      try {
        odom_sensor = fromPoseMsg(toPoseMsg(
            tf_buffer_->lookupTransform(odom_frame_, msg->header.frame_id, msg->header.stamp)
                .transform));
      } catch (const tf2::TransformException& e) {
        tf_error = e.what();
      }
      // An odometry pose that is no pose (NaN, beyond the map) would carry the mapper with it.
      if (odom_sensor && !checkPose(*odom_sensor, error)) {
        reject(*msg, "odometry: " + error);
        return;
      }
    }
    if (!odometry_seen_) ++scans_before_odometry_;
    if (odom_sensor) {
      odometry_seen_ = true;
      if (last_odom_) delta = last_odom_->inverse().compose(*odom_sensor);
      last_odom_ = odom_sensor;
    } else if (odometry_seen_) {
      ++without_odometry_;
      NODELET_WARN_THROTTLE(5.0,
                            "TsdMapper: dropped scan at %.3f: no odometry (%s -> %s) within "
                            "%.2f s: %s",
                            msg->header.stamp.toSec(), odom_frame_.c_str(),
                            msg->header.frame_id.c_str(), odom_wait_.toSec(), tf_error.c_str());
      // The last correction at this stamp too: once the scan's odometry arrives, tf has its pose
      // in the map, and the post-filter, which waits for that pose, keeps the scan (at the end
      // of a run no later correction would cover it).
      if (last_correction_)
        broadcaster_->sendTransform(
            toTransformMsg(*last_correction_, msg->header.stamp, map_frame_, odom_frame_));
      return;
    }
    // Without odometry the map frame becomes the parent of the sensor's tree: base_frame when
    // tf mounts the sensor on it (robot_state_publisher), else the sensor frame itself.
    std::optional<Pose2D> base_sensor;
    if (!odom_sensor && !base_frame_.empty() && base_frame_ != msg->header.frame_id) {
      try {
        base_sensor = fromPoseMsg(
            toPoseMsg(tf_buffer_->lookupTransform(base_frame_, msg->header.frame_id, ros::Time(0))
                          .transform));
      } catch (const tf2::TransformException&) {
        base_sensor.reset();
      }
      // With a robot_description, a mount that tf does not have yet (robot_state_publisher still
      // starting) is waited for for kMountWait after the first scan, the scans dropped and
      // counted: map->sensor first and map->base_frame later would give the sensor two parents
      // in tf's buffer.
      if (!base_sensor && !mount_seen_ && expect_mount_) {
        if (mount_wait_start_.isZero()) mount_wait_start_ = ros::WallTime::now();
        if ((ros::WallTime::now() - mount_wait_start_).toSec() < kMountWait) {
          ++waiting_for_mount_;
          return;
        }
      }
      if (base_sensor) mount_seen_ = true;
    }
    MapperUpdate update;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      update = mapper_->addScan(scan, delta);
      sensor_frame_ = msg->header.frame_id;
    }
    ++scans_;
    if (!update.registered) ++unregistered_;
    if (update.lost && !lost_) {
      ++times_lost_;
      NODELET_WARN("TsdMapper: lost at %.3f: %s", msg->header.stamp.toSec(),
                   lostReason(update).c_str());
    }
    lost_ = update.lost;
    if (update.lost) last_lost_ = ros::WallTime::now().toSec();
    recent_correction_ = update.recent_correction;
    recent_inlier_share_ = update.recent_inlier_share;
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = msg->header.stamp;
    pose.header.frame_id = map_frame_;
    pose.pose = toPoseMsg(update.pose);
    pose_pub_.publish(pose);
    if (update.integrated || (localizing_ && update.registered)) {
      std::lock_guard<std::mutex> lock(trajectory_mutex_);
      trajectory_.poses.push_back(pose);
      // Thinned to every second pose when long, so that a run of hours stays a small message.
      if (trajectory_.poses.size() > kMaxTrajectoryPoses) {
        size_t kept = 0;
        for (size_t i = 0; i < trajectory_.poses.size(); i += 2)
          trajectory_.poses[kept++] = trajectory_.poses[i];
        trajectory_.poses.resize(kept);
      }
    }
    // With odometry the mapper corrects it (map->odom); without, it places the base or the
    // sensor.
    const std::optional<Pose2D>& below = odom_sensor ? odom_sensor : base_sensor;
    const Pose2D correction = below ? update.pose.compose(below->inverse()) : update.pose;
    const std::string& child =
        odom_sensor ? odom_frame_ : (base_sensor ? base_frame_ : msg->header.frame_id);
    broadcaster_->sendTransform(toTransformMsg(correction, msg->header.stamp, map_frame_, child));
    if (odom_sensor) last_correction_ = correction;
  }

  // The refined map: the grid rebuilt from the history's poses and labels, in the background,
  // then swapped in.
  void onHistory(const ClassifiedScanArray::ConstPtr& msg) {
    if (rebuilding_.exchange(true)) return;
    if (rebuild_.joinable()) rebuild_.join();
    rebuild_ = std::thread([this, history = msg]() mutable {
      std::vector<std::shared_ptr<const StoredScan>> scans;
      for (const ClassifiedScan& classified : history->scans) {
        EchoScan scan;
        std::string error;
        if (!fromMultiEchoScan(classified.scan, scan, error) ||
            classified.labels.size() != scan.returns())
          continue;
        auto stored =
            StoredScan::fromScan(scan, classified.labels, fromPoseMsg(classified.sensor_pose),
                                 static_cast<int64_t>(classified.header.stamp.toNSec()));
        if (stored) scans.push_back(std::move(stored));
      }
      // The message is several times the compact scans: let it go before the map is built.
      const size_t received = history->scans.size();
      history.reset();
      TsdGrid grid(options_.grid);
      rebuildMap(scans, grid);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        mapper_->grid().swap(grid);
      }
      NODELET_INFO("TsdMapper: map refined from %zu history scans", received);
      scans.clear();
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

  static std::string lostReason(const MapperUpdate& update) {
    if (!update.registered)
      return std::to_string(TsdMapperCore::kLostAfter) +
             " registrations in a row rejected; the pose is the prediction";
    return "the fits of the last " + std::to_string(TsdMapperCore::kLostAfter) +
           " scans moved the pose by " + std::to_string(update.recent_correction) + " m and left " +
           std::to_string(update.recent_inlier_share) +
           " of their points on the map: the start pose or the map is wrong";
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
    last_odom_.reset();
    last_correction_.reset();
    std::lock_guard<std::mutex> trajectory_lock(trajectory_mutex_);
    trajectory_.poses.clear();
    response.success = true;
    response.message = localizing_ ? "pose reset to the initial pose" : "map cleared";
    return true;
  }

  void mapperStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
    const bool dropping = rejections_.count() > 0 || without_odometry_ > 0 || dropped_in_queue_ > 0;
    std::string map_error;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      map_error = map_error_;
    }
    if (!map_error.empty())
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no map: " + map_error);
    else if (lost_)
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "lost");
    else if (times_lost_ > 0 && ros::WallTime::now().toSec() - last_lost_ < kRecentlyLost)
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "lost " + std::to_string(ros::WallTime::now().toSec() - last_lost_) +
                         " s ago, tracking again");
    else
      status.summary(dropping ? diagnostic_msgs::DiagnosticStatus::WARN
                              : diagnostic_msgs::DiagnosticStatus::OK,
                     dropping ? "scans dropped (see the counts)" : "ok");
    status.add("Mode", localizing_ ? "localization in " + map_file_ : std::string("mapping"));
    status.add("Lost", lost_ ? "yes" : "no");
    status.add("Times lost", times_lost_.load());
    status.add("Correction over the last scans (m)", recent_correction_.load());
    status.add("Share of scan points on the map", recent_inlier_share_.load());
    status.add("Scans mapped", scans_.load());
    status.add("Registrations rejected (pose from the prediction)", unregistered_.load());
    status.add("Scans dropped: bad angles, lengths or odometry", rejections_.count());
    status.add("Last rejection", rejections_.last());
    status.add("Scans dropped: odometry missing", without_odometry_.load());
    status.add("Scans dropped: waiting for the base_frame mount in tf", waiting_for_mount_.load());
    status.add("Scans dropped: input queue full", dropped_in_queue_.load());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status.add("Scans not integrated: pose outside the grid's extent",
                 mapper_->grid().rejectedScans());
    }
    status.add("Scans late (processed > 0.25 s after their stamp)", late_.load());
    status.add("Odometry", odometry_seen_ ? odom_frame_ : std::string("none seen"));
    std::lock_guard<std::mutex> lock(mutex_);
    if (odometry_seen_) {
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
  std::mutex mutex_;     // guards mapper_ and sensor_frame_
  std::optional<Pose2D> last_odom_;
  std::optional<Pose2D> last_correction_;   // map->odom at the last registered scan
  std::atomic<bool> odometry_seen_{false};  // tf has given odom_frame -> scan frame at least once
  // The first scans wait for odometry too (a scan may overtake its odom tf); after this many
  // without, the mapper runs without odometry and stops waiting.
  static constexpr int kScansToFindOdometry = 5;
  int scans_before_odometry_ = 0;
  bool waitsForOdometry() const {
    return odometry_seen_ || scans_before_odometry_ < kScansToFindOdometry;
  }
  ros::Duration odom_wait_;
  static constexpr size_t kMaxTrajectoryPoses = 20000;
  std::mutex trajectory_mutex_;  // guards trajectory_
  nav_msgs::Path trajectory_;    // the poses of the integrated scans
  std::string map_frame_, odom_frame_, base_frame_, save_prefix_, sensor_frame_;
  bool refine_ = true;
  bool localizing_ = false;
  std::string map_file_;
  std::string map_error_;  // guarded by mutex_
  std::atomic<bool> lost_{false};
  std::atomic<uint64_t> times_lost_{0};
  std::atomic<double> recent_correction_{0.0}, recent_inlier_share_{1.0};
  std::atomic<double> last_lost_{0.0};  // wall seconds
  // A loss stays a warning this long, so that a diagnostics reader at 1 Hz sees a short one.
  static constexpr double kRecentlyLost = 10.0;
  std::atomic<bool> rebuilding_{false};
  std::thread rebuild_;
  std::atomic<uint64_t> scans_{0}, unregistered_{0}, without_odometry_{0};
  std::atomic<uint64_t> dropped_in_queue_{0}, late_{0};
  RejectionLog rejections_;
  uint32_t last_seq_ = 0;
  static constexpr double kLateAfter = 0.25;  // s between a scan's stamp and its processing
  static constexpr double kMountWait = 2.0;   // s the first scans wait for base_frame->sensor
  ros::WallTime mount_wait_start_;
  bool mount_seen_ = false, expect_mount_ = false;
  std::atomic<uint64_t> waiting_for_mount_{0};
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
