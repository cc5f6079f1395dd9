<?xml version="1.0"?>
<!-- The laser moved on the robot: 0.35 m ahead, 5 cm to the right, 0.42 m up, turned by 0.1 rad,
     through a mast link. robot_launch_moved_mount.test checks that the tf tree, the emulated
     scans and the post-filter's poses follow. -->
<robot name="moved_mount">
  <link name="base_link"/>
  <link name="mast"/>
  <link name="laser"/>
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast"/>
    <origin xyz="0.30 -0.05 0.40" rpy="0 0 0"/>
  </joint>
  <joint name="laser_mount" type="fixed">
    <parent link="mast"/>
    <child link="laser"/>
    <origin xyz="0.05 0 0.02" rpy="0 0 0.1"/>
  </joint>
</robot>
