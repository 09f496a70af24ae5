<?xml version="1.0" ?>
<!-- Staubli TX2-60 for the URDF import tests, laid out as ROS-Industrial's staubli_experimental packages lay
     out the TX arms (base_link, link_1..link_6 with frames parallel to base_link, flange and tool0 on
     link_6). Geometry from Staubli's data sheet: J1 at 375 mm, no shoulder offset, arm 290 mm, the 20 mm
     lateral offset between J2 and J3 (an ortho-parallel arm with b != 0), forearm 310 mm, flange 70 mm;
     limits and speeds from the data sheet (J5 -121/+132.5 deg). Staubli publishes no link inertias: the
     masses are an estimated split of the 51.4 kg arm, the inertias solid cylinders. -->
<robot name="staubli_tx2_60">
  <link name="base_link">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/base_link.stl"/></geometry></visual>
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="14.0"/>
      <inertia ixx="0.13999999999999999" ixy="0" ixz="0" iyy="0.13999999999999999" iyz="0" izz="0.07"/>
    </inertial>
  </link>
  <link name="link_1">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/link_1.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://staubli_tx2_60_support/meshes/collision/link_1.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 0.03 -0.03" rpy="0 0 0"/>
      <mass value="11.0"/>
      <inertia ixx="0.05894166666666668" ixy="0" ixz="0" iyy="0.05894166666666668" iyz="0" izz="0.04455"/>
    </inertial>
  </link>
  <link name="link_2">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/link_2.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://staubli_tx2_60_support/meshes/collision/link_2.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 0.09 0.145" rpy="0 0 0"/>
      <mass value="9.0"/>
      <inertia ixx="0.071175" ixy="0" ixz="0" iyy="0.071175" iyz="0" izz="0.0162"/>
    </inertial>
  </link>
  <link name="link_3">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/link_3.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://staubli_tx2_60_support/meshes/collision/link_3.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 0.02 0.06" rpy="0 0 0"/>
      <mass value="7.0"/>
      <inertia ixx="0.029633333333333334" ixy="0" ixz="0" iyy="0.029633333333333334" iyz="0" izz="0.012599999999999998"/>
    </inertial>
  </link>
  <link name="link_4">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/link_4.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://staubli_tx2_60_support/meshes/collision/link_4.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.011658333333333335" ixy="0" ixz="0" iyy="0.011658333333333335" iyz="0" izz="0.00405"/>
    </inertial>
  </link>
  <link name="link_5">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/link_5.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://staubli_tx2_60_support/meshes/collision/link_5.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0014" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0014"/>
    </inertial>
  </link>
  <link name="link_6">
    <visual><geometry><mesh filename="package://staubli_tx2_60_support/meshes/visual/link_6.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://staubli_tx2_60_support/meshes/collision/link_6.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00010333333333333333" ixy="0" ixz="0" iyy="0.00010333333333333333" iyz="0" izz="0.00017999999999999998"/>
    </inertial>
  </link>
  <link name="base"/>
  <link name="flange"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.375" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="7.592"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2252947962927703" upper="2.2252947962927703" effort="0" velocity="7.156"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0 0.020 0.290" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4870941840919194" upper="2.4870941840919194" effort="0" velocity="9.425"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0 0 0.225" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="0" velocity="17.366"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin xyz="0 0 0.085" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.111848394913139" upper="2.3125612588924866" effort="0" velocity="18.588"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="0" velocity="25.22"/>
  </joint>
  <joint name="base_link-base" type="fixed">
    <origin xyz="0 0 0.375" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="base"/>
  </joint>
  <joint name="joint_6-flange" type="fixed">
    <origin xyz="0 0 0.070" rpy="0 0 0"/>
    <parent link="link_6"/>
    <child link="flange"/>
  </joint>
  <joint name="link_6-tool0" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="flange"/>
    <child link="tool0"/>
  </joint>
</robot>
