<?xml version="1.0" ?>
<!-- FANUC LR Mate 200iD for the URDF import tests, laid out as ROS-Industrial's fanuc_lrmate200id_support
     lays it out (base_link, link_1..link_6 with frames parallel to base_link, axes 0 1 0, 0 -1 0, -1 0 0;
     flange and tool0 on link_6, a base frame at the J2 height). Geometry from FANUC's data sheet: J1 at
     330 mm, shoulder offset 50 mm, upper arm 330 mm, elbow offset 35 mm, forearm 335 mm, flange 80 mm;
     limits and speeds as the support package gives them. FANUC publishes no link inertias: the masses
     are an estimated split of the 25 kg arm, the inertias solid cylinders. -->
<robot name="fanuc_lrmate200id">
  <link name="base_link">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/base_link.stl"/></geometry></visual>
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.032150000000000005" ixy="0" ixz="0" iyy="0.032150000000000005" iyz="0" izz="0.024300000000000002"/>
    </inertial>
  </link>
  <link name="link_1">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/link_1.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/collision/link_1.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0.02 0 -0.06" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.0222" ixy="0" ixz="0" iyy="0.0222" iyz="0" izz="0.0144"/>
    </inertial>
  </link>
  <link name="link_2">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/link_2.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/collision/link_2.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0 -0.03 0.165" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.04850000000000001" ixy="0" ixz="0" iyy="0.04850000000000001" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <link name="link_3">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/link_3.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/collision/link_3.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0.03 0 0.03" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.004375" ixy="0" ixz="0" iyy="0.006387500000000001" iyz="0" izz="0.006387500000000001"/>
    </inertial>
  </link>
  <link name="link_4">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/link_4.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/collision/link_4.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0.17 0 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.01975" iyz="0" izz="0.01975"/>
    </inertial>
  </link>
  <link name="link_5">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/link_5.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/collision/link_5.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001259375" ixy="0" ixz="0" iyy="0.0009187500000000002" iyz="0" izz="0.001259375"/>
    </inertial>
  </link>
  <link name="link_6">
    <visual><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/visual/link_6.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://fanuc_lrmate200id_support/meshes/collision/link_6.stl"/></geometry></collision>
    <inertial>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00013499999999999997" ixy="0" ixz="0" iyy="7.75e-05" iyz="0" izz="7.75e-05"/>
    </inertial>
  </link>
  <link name="base"/>
  <link name="flange"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.330" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.965" upper="2.965" effort="0" velocity="7.85"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0.050 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.745329" upper="2.530727" effort="0" velocity="6.63"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0 0 0.330" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.450966" upper="4.886922" effort="0" velocity="9.08"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.315" upper="3.315" effort="0" velocity="9.6"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin xyz="0.335 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.181662" upper="2.181662" effort="0" velocity="9.51"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.283185" upper="6.283185" effort="0" velocity="17.45"/>
  </joint>
  <joint name="base_link-base" type="fixed">
    <origin xyz="0 0 0.33" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="base"/>
  </joint>
  <joint name="joint_6-flange" type="fixed">
    <origin xyz="0.080 0 0" rpy="0 0 0"/>
    <parent link="link_6"/>
    <child link="flange"/>
  </joint>
  <joint name="link_6-tool0" type="fixed">
    <origin xyz="0 0 0" rpy="3.141592653589793 -1.5707963267948966 0"/>
    <parent link="flange"/>
    <child link="tool0"/>
  </joint>
</robot>
