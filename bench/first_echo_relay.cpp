// A tiny relay for bench/hector_side_by_side.sh: every sensor_msgs/MultiEchoLaserScan on
// `echoes` goes out as the sensor_msgs/LaserScan of its first echoes on `scan` (the driver's
// REP-138 "first" topic, by the same conversion), so that a single-echo mapper such as
// hector_mapping can map a multi-echo recording. With ~parent_frame set it also latches an
// identity static transform ~parent_frame -> ~frame_id, the laser mount a mapper that looks the
// scan's frame up in tf needs when the recording carries none.
//
//   first_echo_relay echoes:=horizontal_laser_2d scan:=scan
//       _frame_id:=horizontal_laser_link _parent_frame:=base_link
//
// Queues of 1000 in and out: a slow consumer sees every scan, late rather than never.
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <boost/make_shared.hpp>

#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;

int main(int argc, char** argv) {
  ros::init(argc, argv, "first_echo_relay");
  ros::NodeHandle nh, pnh("~");
  std::string frame_id, parent_frame;
  pnh.param<std::string>("frame_id", frame_id, "laser");
  pnh.param<std::string>("parent_frame", parent_frame, "");

  tf2_ros::StaticTransformBroadcaster static_broadcaster;
  if (!parent_frame.empty()) {
    geometry_msgs::TransformStamped mount;
    mount.header.stamp = ros::Time(0);
    mount.header.frame_id = parent_frame;
    mount.child_frame_id = frame_id;
    mount.transform.rotation.w = 1.0;
    static_broadcaster.sendTransform(mount);
  }

  ros::Publisher pub = nh.advertise<sensor_msgs::LaserScan>("scan", 1000);
  uint64_t relayed = 0;
  ros::Subscriber sub = nh.subscribe<sensor_msgs::MultiEchoLaserScan>(
      "echoes", 1000, [&](const sensor_msgs::MultiEchoLaserScan::ConstPtr& in) {
        auto out = boost::make_shared<sensor_msgs::LaserScan>();
        rc::toLaserScan(*in, rc::EchoSelection::kFirst, *out);
        pub.publish(boost::shared_ptr<const sensor_msgs::LaserScan>(out));
        ++relayed;
      });
  ros::spin();
  ROS_INFO("first_echo_relay: relayed %lu scans", static_cast<unsigned long>(relayed));
  return 0;
}
