<launch>
  <!-- Two robots in one emulated world, robot2 starting `robot2_delay` s after robot1 where
       robot1 started (so where only robot1 has been). Each robot runs its own chain under its
       namespace; the post-filters share their surfaces on /shared_surfaces. More robots: one
       more fleet_robot.launch include each, with a name, a port and an initial pose. -->
  <arg name="world" default="museum"/>
  <arg name="world_file" default="$(find reflection_classifier)/worlds/$(arg world).yaml"/>
  <arg name="rate" default="1.0"/>
  <arg name="robot2_delay" default="30"/>
  <!-- The sensor's first pose in the world (both robots start there). -->
  <arg name="initial_pose" default="[2.6, 2.0, 0.0]"/>
  <arg name="rviz" default="false"/>

  <include file="$(find reflection_classifier)/launch/fleet_robot.launch">
    <arg name="name" value="robot1"/>
    <arg name="emulate" value="true"/>
    <arg name="world" value="$(arg world_file)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="ip_port" value="10941"/>
    <arg name="initial_pose" value="$(arg initial_pose)"/>
  </include>
  <include file="$(find reflection_classifier)/launch/fleet_robot.launch">
    <arg name="name" value="robot2"/>
    <arg name="emulate" value="true"/>
    <arg name="world" value="$(arg world_file)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="ip_port" value="10942"/>
    <arg name="start_delay" value="$(arg robot2_delay)"/>
    <arg name="initial_pose" value="$(arg initial_pose)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find reflection_classifier)/rviz/reflection_classifier.rviz"/>
</launch>
