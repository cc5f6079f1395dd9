<?xml version="1.0"?>
<package format="2">
  <name>reflection_classifier</name>
  <version>0.1.0</version>
  <description>
    Multi-echo laser filtering for mirrors, glass and polished metal (Koch et al. 2016):
    a SCIP 2.0 driver and physics-true emulator for the Hokuyo UTM-30LX-EW, the Mirror Detector
    (pre-filter), the Reflection Classifier (post-filter) and a TSD grid mapper, as nodelets.
  </description>
  <maintainer email="dev@reflection-classifier.invalid">reflection_classifier developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>message_filters</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>pcl_conversions</depend>
  <depend>rosbag</depend>
  <depend>rviz</depend>
  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>libopencv-dev</depend>
  <depend>urdfdom</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>topic_tools</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
    <rviz plugin="${prefix}/rviz_plugins.xml"/>
  </export>
</package>
