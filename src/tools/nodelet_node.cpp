// Runs one nodelet as a standalone node with the same private parameters. Built once per
// nodelet with NODELET_TYPE set (see CMakeLists.txt).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, NODE_NAME);
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string arguments(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), NODELET_TYPE, remappings, arguments)) {
    ROS_FATAL("%s: cannot load nodelet %s", NODE_NAME, NODELET_TYPE);
    return 1;
  }
  ros::spin();
  return 0;
}
