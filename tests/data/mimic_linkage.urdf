<?xml version="1.0"?>
<!-- A 4-joint arm with mimic joints off the chain, for the URDF import tests: a balancer bar on link_1
     that follows joint_2 (multiplier -0.5, offset 0.2 rad) with a rod sliding in it that follows joint_2
     too (multiplier 0.1, offset 0.05 m), and a two-finger gripper on link_4 whose second finger follows the
     first (multiplier -1, offset 0.01 m), the first finger not on the chain (tip = tool). Every moving
     body has a mass. Lengths and inertials made up for the tests. -->
<robot name="mimic_linkage">
  <link name="base_link"/>
  <link name="link_1">
    <inertial><origin xyz="0 0.02 0.15" rpy="0 0 0"/><mass value="8.0"/>
      <inertia ixx="0.1" ixy="0.001" ixz="0" iyy="0.12" iyz="0.002" izz="0.05"/></inertial>
  </link>
  <link name="link_2">
    <inertial><origin xyz="0.2 0 0.01" rpy="0.1 0 0"/><mass value="5.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/></inertial>
  </link>
  <link name="link_3">
    <inertial><origin xyz="0.15 0.01 0" rpy="0 0 0"/><mass value="3.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial>
  </link>
  <link name="link_4">
    <inertial><origin xyz="0.03 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="tool"/>
  <link name="bar">
    <inertial><origin xyz="-0.1 0 0.05" rpy="0 0.3 0"/><mass value="2.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="rod">
    <inertial><origin xyz="-0.05 0 0" rpy="0 0 0"/><mass value="0.8"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
  </link>
  <link name="finger_a">
    <inertial><origin xyz="0.02 0.01 0" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="finger_b">
    <inertial><origin xyz="0.02 -0.01 0" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/><parent link="base_link"/><child link="link_1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0.05 0 0.2" rpy="0 0 0"/><parent link="link_1"/><child link="link_2"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.2" effort="100" velocity="2"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/><parent link="link_2"/><child link="link_3"/><axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0.3 0 0" rpy="0 0 0"/><parent link="link_3"/><child link="link_4"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0.08 0 0" rpy="0 1.5707963267948966 0"/><parent link="link_4"/><child link="tool"/>
  </joint>
  <joint name="joint_2_bar" type="revolute">
    <origin xyz="-0.05 0.08 0.2" rpy="0 0 0"/><parent link="link_1"/><child link="bar"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="0" velocity="0"/>
    <mimic joint="joint_2" multiplier="-0.5" offset="0.2"/>
  </joint>
  <joint name="joint_2_rod" type="prismatic">
    <origin xyz="-0.2 0 0.1" rpy="0 0.3 0"/><parent link="bar"/><child link="rod"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" effort="0" velocity="0"/>
    <mimic joint="joint_2" multiplier="0.1" offset="0.05"/>
  </joint>
  <joint name="joint_4_finger_a" type="prismatic">
    <origin xyz="0.06 0 0" rpy="0 0 0"/><parent link="link_4"/><child link="finger_a"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <joint name="joint_4_finger_b" type="prismatic">
    <origin xyz="0.06 0 0" rpy="0 0 0"/><parent link="link_4"/><child link="finger_b"/><axis xyz="0 -1 0"/>
    <limit lower="-0.03" upper="0.05" effort="20" velocity="0.1"/>
    <mimic joint="joint_4_finger_a" multiplier="-1" offset="0.01"/>
  </joint>
</robot>
