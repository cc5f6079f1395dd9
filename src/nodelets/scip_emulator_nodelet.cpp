// ScipEmulator: the SCIP 2.0 device of src/emulator (TCP or a pty) with the ground truth on ROS
// topics and tf.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nodelet/nodelet.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/emulator/emulator.h"
#include "reflection_classifier/io/laser_mount.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/topics.h"
#include "reflection_classifier/scip/serial.h"

namespace reflection_classifier {

namespace {

std_msgs::ColorRGBA materialColour(emulator::MaterialKind kind) {
  std_msgs::ColorRGBA c;
  c.a = 1.0;
  switch (kind) {
    case emulator::MaterialKind::kDiffuse:
      c.r = c.g = c.b = 0.6;
      break;
    case emulator::MaterialKind::kMetal:
      c.r = 0.8, c.g = 0.8, c.b = 1.0;
      break;
    case emulator::MaterialKind::kMirror:
      c.b = 1.0;
      break;
    case emulator::MaterialKind::kTransparent:
      c.g = c.b = 1.0;
      break;
  }
  return c;
}

}  // namespace

class ScipEmulatorNodelet : public nodelet::Nodelet {
 public:
  ~ScipEmulatorNodelet() override {
    if (emulator_) emulator_->stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string world_path = pnh.param<std::string>(
        "world", ros::package::getPath("reflection_classifier") + "/worlds/experiment1.yaml");
    emulator::World world;
    try {
      world = emulator::loadWorld(world_path);
    } catch (const emulator::WorldError& e) {
      NODELET_FATAL("ScipEmulator: bad world file: %s", e.what());
      return;
    }
    const int seed = pnh.param("seed", static_cast<int>(world.seed));
    emulator::EmulatorOptions options;
    options.host = pnh.param<std::string>("host", "127.0.0.1");
    options.port = pnh.param("port", 10940);
    options.rate = pnh.param("rate", 1.0);
    options.clock_offset_ms = static_cast<uint32_t>(pnh.param("clock_offset_ms", 0));
    options.faults.drop_after_scans = pnh.param("drop_after_scans", 0);
    options.faults.corrupt_every_lines = pnh.param("corrupt_every_lines", 0);
    options.faults.garbage_every_scans = pnh.param("garbage_every_scans", 0);
    options.faults.reply_delay_ms = pnh.param("reply_delay_ms", 0);
    options.faults.delay_every_scans = pnh.param("delay_every_scans", 0);
    if (options.rate <= 0.0 || options.port < 0 || options.port > 65535) {
      NODELET_FATAL("ScipEmulator: rate must be > 0 and port in [0, 65535] (rate %.3f, port %d)",
                    options.rate, options.port);
      return;
    }
    std::string error;
    if (!emulator::findDeviceProfile(
            pnh.param<std::string>("device", options.device.parameters.model), options.device,
            error)) {
      NODELET_FATAL("ScipEmulator: parameter device: %s", error.c_str());
      return;
    }
    options.serial_port = pnh.param<std::string>("serial_port", "");
    const std::string link = pnh.param<std::string>("serial_link", "usb");
    options.serial_baud = pnh.param("serial_baud", options.serial_baud);
    if ((link != "usb" && link != "rs232") || !scip::isScipBaudRate(options.serial_baud)) {
      NODELET_FATAL(
          "ScipEmulator: serial_link must be usb or rs232 (is '%s') and serial_baud a "
          "SCIP rate (is %d)",
          link.c_str(), options.serial_baud);
      return;
    }
    options.serial_link =
        link == "rs232" ? emulator::SerialLink::kRs232 : emulator::SerialLink::kUsb;
    map_frame_ = pnh.param<std::string>("map_frame", "map");
    odom_frame_ = pnh.param<std::string>("odom_frame", "odom");
    base_frame_ = pnh.param<std::string>("base_frame", "base_link");
    laser_frame_ = pnh.param<std::string>("frame_id", "laser");
    if (!mountFromRobotDescription(pnh, world)) return;
    publish_truth_tf_ = pnh.param("publish_truth_tf", false);
    publish_odom_tf_ = pnh.param("publish_odom_tf", true);
    odometry_ = std::make_unique<emulator::OdometryModel>(seed + 1,
                                                          pnh.param("odom_translation_noise", 0.02),
                                                          pnh.param("odom_rotation_noise", 0.02));

    model_ = std::make_shared<emulator::ScannerModel>(world, static_cast<uint32_t>(seed),
                                                      options.device.parameters);
    device_ = model_->spec();

    pose_pub_ = nh.advertise<geometry_msgs::PoseStamped>(topics::kTruthPose, 10);
    truth_pub_ = nh.advertise<ClassifiedScan>(topics::kTruthClassified, 10);
    world_pub_ = nh.advertise<visualization_msgs::MarkerArray>(topics::kTruthWorld, 1, true);
    publishWorld(world);
    if (pnh.param("publish_sensor_tf", true)) {
      geometry_msgs::TransformStamped mount =
          toTransformMsg({world.sensor.x, world.sensor.y, world.sensor.yaw}, ros::Time::now(),
                         base_frame_, laser_frame_);
      mount.transform.translation.z = sensor_height_;
      static_broadcaster_.sendTransform(mount);
    }

    emulator_ = std::make_unique<emulator::ScipEmulator>(model_, options);
    emulator_->setObserver(
        [this](const emulator::SimulatedScan& scan, const scip::DataRequest& request) {
          publishTruth(scan, request);
        });
    ros_start_ = ros::Time::now();
    const std::string endpoint = options.serial_port.empty()
                                     ? options.host + ":" + std::to_string(options.port)
                                     : options.serial_port + " (" + link + ")";
    if (!emulator_->start(error)) {
      NODELET_FATAL("ScipEmulator: cannot serve on %s: %s", endpoint.c_str(), error.c_str());
      emulator_.reset();
      return;
    }
    rate_ = options.rate;
    NODELET_INFO("ScipEmulator: %s, world '%s' (%zu segments) on %s%s, seed %d, rate %.2f",
                 options.device.parameters.model.c_str(), world.name.c_str(), world.segments.size(),
                 options.serial_port.empty()
                     ? (options.host + ":" + std::to_string(emulator_->port())).c_str()
                     : endpoint.c_str(),
                 options.serial_port.empty() ? "" : (" -> " + emulator_->slaveName()).c_str(), seed,
                 options.rate);
    pose_timer_ =
        nh.createWallTimer(ros::WallDuration(0.02), &ScipEmulatorNodelet::onPoseTimer, this);
  }

  ros::Time stampOf(double sim_time) const { return ros_start_ + ros::Duration(sim_time / rate_); }

  void onPoseTimer(const ros::WallTimerEvent&) {
    const double sim_time = emulator_->simTime();
    const ros::Time stamp = stampOf(sim_time);
    const Pose2D truth = model_->basePoseAt(emulator_->motionTime(sim_time));
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = stamp;
    pose.header.frame_id = map_frame_;
    pose.pose = toPoseMsg(truth);
    pose_pub_.publish(pose);
    const Pose2D odom = odometry_->update(truth);
    if (publish_odom_tf_)
      broadcaster_.sendTransform(toTransformMsg(odom, stamp, odom_frame_, base_frame_));
    // base_link has one parent: the truth enters as map->odom = truth * odom^-1.
    if (publish_truth_tf_)
      broadcaster_.sendTransform(
          toTransformMsg(truth.compose(odom.inverse()), stamp, map_frame_, odom_frame_));
  }

  // The laser mount from the robot's URDF, found with searchParam from the node's namespace
  // (robot1/robot_description in a fleet) under the name ~robot_description gives; without
  // one, the world file's. False (nothing served) for a URDF the mount cannot come from.
  bool mountFromRobotDescription(ros::NodeHandle& pnh, emulator::World& world) {
    const std::string name = pnh.param<std::string>("robot_description", "robot_description");
    std::string key, urdf;
    if (!pnh.searchParam(name, key) || !pnh.getParam(key, urdf)) {
      NODELET_INFO("ScipEmulator: no %s parameter; the laser mount is the world file's",
                   name.c_str());
      return true;
    }
    LaserMount mount;
    std::string error;
    if (!laserMountFromUrdf(urdf, base_frame_, laser_frame_, mount, error)) {
      NODELET_FATAL("ScipEmulator: laser mount from %s: %s", key.c_str(), error.c_str());
      return false;
    }
    world.sensor = {mount.pose.x, mount.pose.y, mount.pose.yaw};
    sensor_height_ = mount.height;
    NODELET_INFO("ScipEmulator: laser mount from %s: [%.3f, %.3f, %.3f] at %.3f m", key.c_str(),
                 mount.pose.x, mount.pose.y, mount.pose.yaw, mount.height);
    return true;
  }

  void publishTruth(const emulator::SimulatedScan& scan, const scip::DataRequest& request) {
    if (truth_pub_.getNumSubscribers() == 0) return;
    auto msg = boost::make_shared<ClassifiedScan>();
    msg->header.stamp = stampOf(scan.time);
    msg->header.frame_id = laser_frame_;
    msg->scan.header = msg->header;
    toMultiEchoScan(scan.record, device_, request, msg->scan);
    msg->labels = scan.labels;
    msg->fixed_frame = map_frame_;
    msg->sensor_pose = toPoseMsg(scan.sensor_pose);
    truth_pub_.publish(boost::shared_ptr<const ClassifiedScan>(msg));
  }

  void publishWorld(const emulator::World& world) {
    visualization_msgs::MarkerArray markers;
    int id = 0;
    for (const emulator::Segment& segment : world.segments) {
      visualization_msgs::Marker m;
      m.header.frame_id = map_frame_;
      m.ns = "world";
      m.id = id++;
      m.type = visualization_msgs::Marker::LINE_LIST;
      m.scale.x = 0.03;
      m.pose.orientation.w = 1.0;
      m.color = materialColour(segment.material.kind);
      geometry_msgs::Point a, b;
      a.x = segment.from.x();
      a.y = segment.from.y();
      b.x = segment.to.x();
      b.y = segment.to.y();
      m.points = {a, b};
      markers.markers.push_back(m);
    }
    world_pub_.publish(markers);
  }

  std::shared_ptr<emulator::ScannerModel> model_;
  std::unique_ptr<emulator::ScipEmulator> emulator_;
  std::unique_ptr<emulator::OdometryModel> odometry_;
  scip::DeviceParameters device_;
  ros::Publisher pose_pub_, truth_pub_, world_pub_;
  ros::WallTimer pose_timer_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  std::string map_frame_, odom_frame_, base_frame_, laser_frame_;
  bool publish_truth_tf_ = false;
  double sensor_height_ = 0.0;
  bool publish_odom_tf_ = true;
  ros::Time ros_start_;
  double rate_ = 1.0;
};

}  // namespace reflection_classifier

PLUGINLIB_EXPORT_CLASS(reflection_classifier::ScipEmulatorNodelet, nodelet::Nodelet)
