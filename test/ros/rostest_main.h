// The main() of the rostest gtest nodes: gtest and ROS initialised, callbacks on two threads
// while the tests wait and check.
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

inline int runRosTests(int argc, char** argv, const char* node_name) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
