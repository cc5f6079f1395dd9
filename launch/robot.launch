<launch>
  <!-- A real UTM-30LX-EW through the chain. -->
  <!-- ip_address: the scanner's address (factory default 192.168.0.10). -->
  <arg name="ip_address" default="192.168.0.10"/>
  <!-- ip_port: the scanner's SCIP port. -->
  <arg name="ip_port" default="10940"/>
  <!-- rviz: start rviz with rviz/reflection_classifier.rviz (needs the rviz package). -->
  <arg name="rviz" default="false"/>
  <include file="$(find reflection_classifier)/launch/chain.launch">
    <arg name="ip_address" value="$(arg ip_address)"/>
    <arg name="ip_port" value="$(arg ip_port)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find reflection_classifier)/rviz/reflection_classifier.rviz"/>
</launch>
