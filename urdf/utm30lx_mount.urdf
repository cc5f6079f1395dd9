<?xml version="1.0"?>
<!-- A UTM-30LX-EW on a robot base. Edit the origin of laser_mount to your robot's mount (the
     scan plane must be horizontal for 2D mapping); the link names are the frames the chain
     uses: base_link (TsdMapper ~base_frame) and laser (UrgDriver ~frame_id). -->
<robot name="reflection_classifier_utm30lx">
  <link name="base_link"/>

  <!-- The scanner's body, 60 x 60 x 87 mm, 370 g; the scan plane lies 64 mm above its base. -->
  <link name="laser">
    <visual>
      <origin xyz="0 0 -0.021" rpy="0 0 0"/>
      <geometry>
        <box size="0.060 0.060 0.087"/>
      </geometry>
      <material name="hokuyo_black">
        <color rgba="0.1 0.1 0.1 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.021" rpy="0 0 0"/>
      <geometry>
        <box size="0.060 0.060 0.087"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.021" rpy="0 0 0"/>
      <mass value="0.37"/>
      <inertia ixx="3.4e-4" ixy="0" ixz="0" iyy="3.4e-4" iyz="0" izz="2.2e-4"/>
    </inertial>
  </link>

  <joint name="laser_mount" type="fixed">
    <parent link="base_link"/>
    <child link="laser"/>
    <origin xyz="0.20 0.0 0.30" rpy="0 0 0"/>
  </joint>
</robot>
