<launch>
  <!-- One robot of a fleet: its chain (and, with emulate, its emulated scanner) under the
       namespace `name`, in a nodelet manager of its own, with frames name/odom, name/base_link
       and name/laser below the shared map frame. Its post-filter shares its surfaces with the
       fleet on /shared_surfaces and labels with theirs. Included once per robot by
       fleet.launch; on several machines, once per machine (README, "Several robots"). -->
  <arg name="name" default="robot1"/>
  <!-- The robot's scanner (or its emulator's port). -->
  <arg name="ip_address" default="127.0.0.1"/>
  <arg name="ip_port" default="10940"/>
  <!-- emulate: run a ScipEmulator for this robot on ip_port in `world`. -->
  <arg name="emulate" default="false"/>
  <arg name="world" default="$(find reflection_classifier)/worlds/museum.yaml"/>
  <arg name="rate" default="1.0"/>
  <!-- start_delay: seconds before this robot's manager starts (a robot that comes later). -->
  <arg name="start_delay" default="0"/>
  <!-- initial_pose: the sensor's [x, y, yaw] in the shared map at the robot's first scan. -->
  <arg name="initial_pose" default="[0.0, 0.0, 0.0]"/>
  <arg name="map_prefix" default="$(env HOME)/reflection_classifier_$(arg name)_map"/>
  <arg name="shared_surfaces_topic" default="/shared_surfaces"/>

  <group ns="$(arg name)">
    <include file="$(find reflection_classifier)/launch/chain.launch">
      <arg name="manager" value="$(arg name)_manager"/>
      <arg name="manager_prefix" value="bash -c 'sleep $(arg start_delay); exec $0 &quot;$@&quot;'"/>
      <arg name="ip_address" value="$(arg ip_address)"/>
      <arg name="ip_port" value="$(arg ip_port)"/>
      <arg name="frame_id" value="$(arg name)/laser"/>
      <arg name="base_frame" value="$(arg name)/base_link"/>
      <arg name="odom_frame" value="$(arg name)/odom"/>
      <arg name="map_prefix" value="$(arg map_prefix)"/>
      <arg name="initial_pose" value="$(arg initial_pose)"/>
      <arg name="shared_surfaces_topic" value="$(arg shared_surfaces_topic)"/>
    </include>
    <node if="$(arg emulate)" pkg="nodelet" type="nodelet" name="scip_emulator"
          args="load reflection_classifier/ScipEmulator $(arg name)_manager" output="screen">
      <param name="world" value="$(arg world)"/>
      <param name="port" value="$(arg ip_port)"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="odom_frame" value="$(arg name)/odom"/>
      <param name="base_frame" value="$(arg name)/base_link"/>
      <param name="frame_id" value="$(arg name)/laser"/>
    </node>
  </group>
</launch>
