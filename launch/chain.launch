<launch>
  <!-- The whole chain behind a scanner, in one nodelet manager: UrgDriver -> PreFilter ->
       PostFilter, and TsdMapper on the pre-filter's mapping scan (it provides map->odom, or
       map->base_link / map->laser without odometry, for the PostFilter). Included by
       robot.launch, demo.launch and replay.launch; not meant to be started on its own. -->
  <!-- manager: name of the nodelet manager to start and load into. -->
  <arg name="manager" default="reflection_classifier_manager"/>
  <!-- manager_prefix: launch-prefix of the manager (fleet_robot.launch delays a robot with it). -->
  <arg name="manager_prefix" default=""/>
  <!-- ip_address / ip_port: the scanner (or the emulator) to connect to. -->
  <arg name="ip_address" default="192.168.0.10"/>
  <arg name="ip_port" default="10940"/>
  <!-- serial_port: a serial or USB scanner (/dev/ttyACM0) instead of TCP; empty for TCP. -->
  <arg name="serial_port" default=""/>
  <!-- frame_id: frame of the laser scans. -->
  <arg name="frame_id" default="laser"/>
  <!-- map_prefix: where the mapper's save_map service writes PREFIX.pgm/.yaml/.png/.tsd. -->
  <arg name="map_prefix" default="$(env HOME)/reflection_classifier_map"/>
  <!-- surfaces_file: the building's known surfaces (a PostFilter save_surfaces file or a
       classify_bag report), loaded at start when it exists; empty for none. -->
  <arg name="surfaces_file" default=""/>
  <!-- save_surfaces_on_shutdown: write the surfaces back to surfaces_file when the chain stops. -->
  <arg name="save_surfaces_on_shutdown" default="false"/>
  <!-- mapper_mode: mapping (build the map) or localization (register against map_file, a .tsd
       written by save_map, and leave it unchanged). -->
  <arg name="mapper_mode" default="mapping"/>
  <arg name="map_file" default=""/>
  <!-- initial_pose: the sensor's pose [x, y, yaw] in the map at the first scan. -->
  <arg name="initial_pose" default="[0.0, 0.0, 0.0]"/>
  <!-- driver: start the UrgDriver; false when the echoes come from elsewhere (a bag). -->
  <arg name="driver" default="true"/>
  <!-- odom_frame: the odometry frame (robot1/odom in a fleet). -->
  <arg name="odom_frame" default="odom"/>
  <!-- shared_surfaces_topic: the topic a fleet's post-filters share their surfaces on; empty for
       a robot on its own. -->
  <arg name="shared_surfaces_topic" default=""/>
  <!-- base_frame: the frame the laser is mounted on; without odometry the mapper publishes
       map->base_frame when tf has base_frame->laser, else map->laser. -->
  <arg name="base_frame" default="base_link"/>

  <!-- MALLOC_ARENA_MAX: glibc gives the manager's threads up to 8 malloc arenas per core, and
       the memory a classification run or a map rebuild frees then stays spread over them; two
       keep the manager's RSS near what it holds. MALLOC_MMAP_THRESHOLD_: blocks of 1 MiB and
       more (a history message's arrays, a run's tables) are mapped and go back to the system
       when freed; glibc otherwise raises the threshold to 32 MiB after the first such free and
       serves them from the arenas. -->
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"
        launch-prefix="$(arg manager_prefix)">
    <env name="MALLOC_ARENA_MAX" value="2"/>
    <env name="MALLOC_MMAP_THRESHOLD_" value="1048576"/>
  </node>
  <node if="$(arg driver)" pkg="nodelet" type="nodelet" name="urg_driver"
        args="load reflection_classifier/UrgDriver $(arg manager)" output="screen">
    <rosparam command="load" file="$(find reflection_classifier)/config/urg_driver.yaml"/>
    <param name="ip_address" value="$(arg ip_address)"/>
    <param name="ip_port" value="$(arg ip_port)"/>
    <param name="serial_port" value="$(arg serial_port)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="prefilter"
        args="load reflection_classifier/PreFilter $(arg manager)" output="screen">
    <rosparam command="load" file="$(find reflection_classifier)/config/prefilter.yaml"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="postfilter"
        args="load reflection_classifier/PostFilter $(arg manager)" output="screen">
    <rosparam command="load" file="$(find reflection_classifier)/config/postfilter.yaml"/>
    <param name="surfaces_file" value="$(arg surfaces_file)"/>
    <param name="save_surfaces_on_shutdown" value="$(arg save_surfaces_on_shutdown)"/>
    <param name="shared_surfaces_topic" value="$(arg shared_surfaces_topic)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="tsd_mapper"
        args="load reflection_classifier/TsdMapper $(arg manager)" output="screen">
    <remap from="scan" to="prefilter/scan"/>
    <rosparam command="load" file="$(find reflection_classifier)/config/tsd_mapper.yaml"/>
    <param name="save_prefix" value="$(arg map_prefix)"/>
    <param name="mode" value="$(arg mapper_mode)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
  </node>
</launch>
