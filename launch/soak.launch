<launch>
  <!-- The chain under faults for scripts/soak.sh: the emulator in a process of its own (so the
       manager's CPU and memory are the chain's alone) drops the connection every
       drop_after_scans scans, breaks every corrupt_every_lines-th data line, and holds every
       delay_every_scans-th scan back by reply_delay_ms. -->
  <arg name="world" default="museum"/>
  <arg name="initial_pose" default="[2.6, 2.0, 0.0]"/>
  <arg name="port" default="10947"/>
  <arg name="drop_after_scans" default="7200"/>
  <arg name="corrupt_every_lines" default="20000"/>
  <arg name="delay_every_scans" default="500"/>
  <arg name="reply_delay_ms" default="300"/>
  <include file="$(find reflection_classifier)/launch/chain.launch">
    <arg name="ip_address" value="127.0.0.1"/>
    <arg name="ip_port" value="$(arg port)"/>
    <arg name="initial_pose" value="$(arg initial_pose)"/>
    <arg name="map_prefix" value="/tmp/reflection_classifier_soak_map"/>
  </include>
  <node pkg="reflection_classifier" type="scip_emulator" name="scip_emulator" output="screen">
    <param name="world" value="$(find reflection_classifier)/worlds/$(arg world).yaml"/>
    <param name="port" value="$(arg port)"/>
    <param name="publish_truth_tf" value="false"/>
    <param name="drop_after_scans" value="$(arg drop_after_scans)"/>
    <param name="corrupt_every_lines" value="$(arg corrupt_every_lines)"/>
    <param name="delay_every_scans" value="$(arg delay_every_scans)"/>
    <param name="reply_delay_ms" value="$(arg reply_delay_ms)"/>
  </node>
</launch>
