<launch>
  <!-- The emulator with a chosen world instead of the scanner, through the same chain. -->
  <!-- world: name of a file in worlds/ (experiment1, drive_by, drive_by_mirror, museum, ...). -->
  <arg name="world" default="museum"/>
  <!-- world_file: a world file anywhere (a generated scene's); overrides world. -->
  <arg name="world_file" default="$(find reflection_classifier)/worlds/$(arg world).yaml"/>
  <!-- rate: simulation time scale, 1 = real time. -->
  <arg name="rate" default="1.0"/>
  <!-- seed: noise seed of the emulator; -1 takes the world's own. -->
  <arg name="seed" default="-1"/>
  <!-- port: TCP port the emulator serves SCIP 2.0 on (127.0.0.1 only). -->
  <arg name="port" default="10940"/>
  <!-- initial_pose: the world's first sensor pose [x, y, yaw], so that the mapper's map lines
       up with the emulator's (and its ground_truth/world markers); museum's by default. -->
  <arg name="initial_pose" default="[2.6, 2.0, 0.0]"/>
  <!-- rviz: start rviz with rviz/reflection_classifier.rviz (needs the rviz package). -->
  <arg name="rviz" default="false"/>
  <!-- map_prefix: where the mapper's save_map service writes the map files. -->
  <arg name="map_prefix" default="$(env HOME)/reflection_classifier_map"/>
  <!-- surfaces_file / save_surfaces_on_shutdown: the known surfaces, see chain.launch. -->
  <arg name="surfaces_file" default=""/>
  <arg name="save_surfaces_on_shutdown" default="false"/>
  <!-- mapper_mode / map_file: mapping, or localization in a saved .tsd, see chain.launch. -->
  <arg name="mapper_mode" default="mapping"/>
  <arg name="map_file" default=""/>

  <include file="$(find reflection_classifier)/launch/chain.launch">
    <arg name="ip_address" value="127.0.0.1"/>
    <arg name="ip_port" value="$(arg port)"/>
    <arg name="map_prefix" value="$(arg map_prefix)"/>
    <arg name="surfaces_file" value="$(arg surfaces_file)"/>
    <arg name="save_surfaces_on_shutdown" value="$(arg save_surfaces_on_shutdown)"/>
    <arg name="mapper_mode" value="$(arg mapper_mode)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="initial_pose" value="$(arg initial_pose)"/>
  </include>
  <node pkg="nodelet" type="nodelet" name="scip_emulator"
        args="load reflection_classifier/ScipEmulator reflection_classifier_manager" output="screen">
    <param name="world" value="$(arg world_file)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="seed" value="$(arg seed)" if="$(eval seed >= 0)"/>
    <param name="port" value="$(arg port)"/>
    <!-- The mapper estimates map->odom; the truth goes to ground_truth/* only. -->
    <param name="publish_truth_tf" value="false"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find reflection_classifier)/rviz/reflection_classifier.rviz"/>
</launch>
