<launch>
  <!-- The filter chain behind a scanner: UrgDriver and PreFilter in one nodelet manager.
       Included by robot.launch and demo.launch; not meant to be started on its own. -->
  <!-- manager: name of the nodelet manager to load into (started here). -->
  <arg name="manager" default="reflection_classifier_manager"/>
  <!-- ip_address / ip_port: the scanner (or the emulator) to connect to. -->
  <arg name="ip_address" default="192.168.0.10"/>
  <arg name="ip_port" default="10940"/>
  <!-- frame_id: frame of the laser scans. -->
  <arg name="frame_id" default="laser"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="urg_driver"
        args="load reflection_classifier/UrgDriver $(arg manager)" output="screen">
    <param name="ip_address" value="$(arg ip_address)"/>
    <param name="ip_port" value="$(arg ip_port)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="prefilter"
        args="load reflection_classifier/PreFilter $(arg manager)" output="screen">
    <rosparam command="load" file="$(find reflection_classifier)/config/prefilter.yaml"/>
  </node>
</launch>
