// The main() of the rostest gtest nodes: gtest and ROS initialised, callbacks on two threads
// while the tests wait and check. `read_parameters` gets the test node's private handle first.
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <functional>

inline int runRosTests(int argc, char** argv, const char* node_name,
                       const std::function<void(ros::NodeHandle&)>& read_parameters = {}) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  if (read_parameters) read_parameters(pnh);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
