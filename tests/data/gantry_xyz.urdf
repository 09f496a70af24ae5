<?xml version="1.0"?>
<!-- A Cartesian gantry: three prismatic joints (along x, along a frame turned by yaw pi/2 so its axis="1 0 0" runs along y, and down along -z) and a wrist turning about a tilted axis. Lengths and inertials made up for the tests. -->
<robot name="gantry_xyz">
  <link name="frame"/>
  <link name="bridge">
    <inertial>
      <origin xyz="0 0.5 0" rpy="0 0 0"/>
      <mass value="20.0"/>
      <inertia ixx="2.46667" ixy="0" ixz="0" iyy="0.133333" iyz="0" izz="2.46667"/>
    </inertial>
  </link>
  <link name="carriage">
    <inertial>
      <origin xyz="0.02 0.01 -0.05" rpy="0 0 0.4"/>
      <mass value="6.0"/>
      <inertia ixx="0.03125" ixy="0" ixz="0" iyy="0.0425" iyz="0" izz="0.05125"/>
    </inertial>
  </link>
  <link name="ram">
    <inertial>
      <origin xyz="0 0 -0.3" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.216667" ixy="0" ixz="0" iyy="0.216667" iyz="0" izz="0.00666667"/>
    </inertial>
  </link>
  <link name="wrist">
    <inertial>
      <origin xyz="0.01 0.02 -0.04" rpy="0.2 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00164" ixy="0" ixz="0" iyy="0.00164" iyz="0" izz="0.00128"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="x" type="prismatic">
    <parent link="frame"/>
    <child link="bridge"/>
    <origin xyz="0.1 -0.2 1.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" effort="500" velocity="1.0"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="bridge"/>
    <child link="carriage"/>
    <origin xyz="0.05 0 0.1" rpy="0 0 1.5707963267948966"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="300" velocity="1.0"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="carriage"/>
    <child link="ram"/>
    <origin xyz="0.02 0.03 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.6" effort="300" velocity="0.5"/>
  </joint>
  <joint name="w" type="revolute">
    <parent link="ram"/>
    <child link="wrist"/>
    <origin xyz="0 0 -0.7" rpy="0.3 -0.2 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="20" velocity="3.0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="wrist"/>
    <child link="tool"/>
    <origin xyz="0.01 0 -0.12" rpy="0 0.4 0"/>
  </joint>
</robot>
