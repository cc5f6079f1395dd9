<launch>
  <!-- A recorded bag through the chain on simulated time: rosbag play publishes /clock and the
       multi-echo scans, the pre-filter, post-filter and mapper run as on the robot. -->
  <!-- bag: absolute path of the bag to play. -->
  <arg name="bag"/>
  <!-- topic: the bag's sensor_msgs/MultiEchoLaserScan topic (horizontal_laser_2d in the
       cartographer recordings, echoes in bags from emulate_bag or the UrgDriver). -->
  <arg name="topic" default="echoes"/>
  <!-- rate: playback speed factor, 1 = as recorded. -->
  <arg name="rate" default="1.0"/>
  <!-- start_delay: seconds before playback starts, so that every node is subscribed. -->
  <arg name="start_delay" default="2.0"/>
  <!-- paused: start playback paused; the service /player/pause_playback (std_srvs/SetBool,
       false) starts it, e.g. once every node is up (the rostests do). -->
  <arg name="paused" default="false"/>
  <!-- wait_for_subscribers: publish only once every topic of the bag has a subscriber. -->
  <arg name="wait_for_subscribers" default="false"/>
  <!-- base_frame: see chain.launch; the laser frame is the bag's. -->
  <arg name="base_frame" default="base_link"/>
  <!-- initial_pose: the sensor's pose [x, y, yaw] in the map at the first scan. -->
  <arg name="initial_pose" default="[0.0, 0.0, 0.0]"/>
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

  <arg name="pause_flag" value="$(eval '--pause' if str(paused).lower() == 'true' else '')"/>
  <arg name="wait_flag"
       value="$(eval '--wait-for-subscribers' if str(wait_for_subscribers).lower() == 'true' else '')"/>
  <param name="use_sim_time" value="true"/>
  <!-- keep-alive: the player stays after the bag, so that its last messages reach their
       subscribers (an exiting player loses them) and the chain can still be asked to save. -->
  <node pkg="rosbag" type="play" name="player"
        args="--clock --keep-alive --rate $(arg rate) --delay $(arg start_delay) $(arg pause_flag) $(arg wait_flag) $(arg bag)">
    <remap from="$(arg topic)" to="echoes"/>
  </node>
  <include file="$(find reflection_classifier)/launch/chain.launch">
    <arg name="driver" value="false"/>
    <arg name="base_frame" value="$(arg base_frame)"/>
    <arg name="map_prefix" value="$(arg map_prefix)"/>
    <arg name="surfaces_file" value="$(arg surfaces_file)"/>
    <arg name="save_surfaces_on_shutdown" value="$(arg save_surfaces_on_shutdown)"/>
    <arg name="mapper_mode" value="$(arg mapper_mode)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="initial_pose" value="$(arg initial_pose)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find reflection_classifier)/rviz/reflection_classifier.rviz"/>
</launch>
