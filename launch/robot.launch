<launch>
  <!-- A real UTM-30LX-EW through the chain. -->
  <!-- ip_address: the scanner's address (factory default 192.168.0.10). -->
  <arg name="ip_address" default="192.168.0.10"/>
  <!-- ip_port: the scanner's SCIP port. -->
  <arg name="ip_port" default="10940"/>
  <include file="$(find reflection_classifier)/launch/chain.launch">
    <arg name="ip_address" value="$(arg ip_address)"/>
    <arg name="ip_port" value="$(arg ip_port)"/>
  </include>
</launch>
