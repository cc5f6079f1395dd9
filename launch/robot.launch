<launch>
  <!-- A real Hokuyo scanner through the chain, its mount on the robot from a URDF published by
       robot_state_publisher (base_link->laser). -->
  <!-- ip_address: the scanner's address (factory default 192.168.0.10). -->
  <arg name="ip_address" default="192.168.0.10"/>
  <!-- ip_port: the scanner's SCIP port. -->
  <arg name="ip_port" default="10940"/>
  <!-- serial_port: a USB or RS-232 scanner (URG-04LX-UG01: /dev/ttyACM0); empty for TCP. -->
  <arg name="serial_port" default=""/>
  <!-- model: the robot's URDF; it must have the links base_link and laser. -->
  <arg name="model" default="$(find reflection_classifier)/urdf/utm30lx_mount.urdf"/>
  <!-- map_prefix: where the mapper's save_map service writes the map files. -->
  <arg name="map_prefix" default="$(env HOME)/reflection_classifier_map"/>
  <!-- surfaces_file / save_surfaces_on_shutdown: the known surfaces, see chain.launch. -->
  <arg name="surfaces_file" default=""/>
  <arg name="save_surfaces_on_shutdown" default="false"/>
  <!-- mapper_mode / map_file: mapping, or localization in a saved .tsd, see chain.launch. -->
  <arg name="mapper_mode" default="mapping"/>
  <arg name="map_file" default=""/>
  <!-- rviz: start rviz with rviz/reflection_classifier.rviz (needs the rviz package). -->
  <arg name="rviz" default="false"/>

  <param name="robot_description" textfile="$(arg model)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <include file="$(find reflection_classifier)/launch/chain.launch">
    <arg name="ip_address" value="$(arg ip_address)"/>
    <arg name="ip_port" value="$(arg ip_port)"/>
    <arg name="serial_port" value="$(arg serial_port)"/>
    <arg name="frame_id" value="laser"/>
    <arg name="base_frame" value="base_link"/>
    <arg name="map_prefix" value="$(arg map_prefix)"/>
    <arg name="surfaces_file" value="$(arg surfaces_file)"/>
    <arg name="save_surfaces_on_shutdown" value="$(arg save_surfaces_on_shutdown)"/>
    <arg name="mapper_mode" value="$(arg mapper_mode)"/>
    <arg name="map_file" value="$(arg map_file)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find reflection_classifier)/rviz/reflection_classifier.rviz"/>
</launch>
