<?xml version="1.0"?>
<!-- A KUKA KR 6 R900 sixx laid out as ROS-Industrial's kuka_experimental lays it out: joint frames not rotated, axes along -z, y and -x (axis="0 0 -1", "-1 0 0"), lengths from the arm's data sheet (0.400, 0.025, 0.455, 0.035, 0.420, 0.080 m), tool0 turned by pitch pi/2. Inertials are boxes of guessed sizes and masses (the tests check the import, not these values). -->
<robot name="kuka_kr6_like">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.1" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.065" ixy="0" ixz="0" iyy="0.065" iyz="0" izz="0.09"/>
    </inertial>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0.01 0.005 -0.05" rpy="0 0 0.3"/>
      <mass value="4.0"/>
      <inertia ixx="0.0316333" ixy="0" ixz="0" iyy="0.0341667" iyz="0" izz="0.0241333"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0.22 0.01 0.02" rpy="0.1 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0084" ixy="0" ixz="0" iyy="0.0771167" iyz="0" izz="0.0771167"/>
    </inertial>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.04 -0.01 0.03" rpy="0 0.2 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.00708333" ixy="0" ixz="0" iyy="0.00877083" iyz="0" izz="0.0076875"/>
    </inertial>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="0.2 0.004 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.019335" iyz="0" izz="0.019335"/>
    </inertial>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0.02 0 0.003" rpy="0.3 0.2 0.1"/>
      <mass value="0.8"/>
      <inertia ixx="0.000853333" ixy="0" ixz="0" iyy="0.000853333" iyz="0" izz="0.000853333"/>
    </inertial>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00012" ixy="0" ixz="0" iyy="6.66667e-05" iyz="0" izz="6.66667e-05"/>
    </inertial>
  </link>
  <link name="flange"/>
  <link name="tool0"/>
  <link name="base"/>
  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.400" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="369" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.3161255787892263" upper="0.7853981633974483" effort="369" velocity="5.235987755982989"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.455 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.722713633111154" effort="369" velocity="6.283185307179586"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="369" velocity="6.649704450098396"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.420 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="369" velocity="6.771877497737998"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.080 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="369" velocity="10.733774899765127"/>
  </joint>
  <joint name="joint_a6-flange" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="link_6-tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="base_link-base" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0.400" rpy="0 0 0"/>
  </joint>
</robot>
