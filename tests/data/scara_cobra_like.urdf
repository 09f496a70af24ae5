<?xml version="1.0"?>
<!-- A SCARA arm laid out like an Adept Cobra s600 (base 0.387 m, links 0.325 and 0.275 m, a quill sliding down 0.21 m and turning without limits about the same line): parallel, anti-parallel and coincident axes, a prismatic joint along axis="0 0 -1" and a continuous joint. Inertials guessed. -->
<robot name="scara_cobra_like">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.126513" ixy="0" ixz="0" iyy="0.126513" iyz="0" izz="0.0533333"/>
    </inertial>
  </link>
  <link name="inner_link">
    <inertial>
      <origin xyz="0.16 0 0.03" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.00683333" ixy="0" ixz="0" iyy="0.0693333" iyz="0" izz="0.0708333"/>
    </inertial>
  </link>
  <link name="outer_link">
    <inertial>
      <origin xyz="0.13 0.01 0.02" rpy="0 0 0.2"/>
      <mass value="3.0"/>
      <inertia ixx="0.00325" ixy="0" ixz="0" iyy="0.02845" iyz="0" izz="0.02925"/>
    </inertial>
  </link>
  <link name="quill">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.007575" ixy="0" ixz="0" iyy="0.007575" iyz="0" izz="0.00015"/>
    </inertial>
  </link>
  <link name="flange_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00018"/>
    </inertial>
  </link>
  <link name="tool0"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="inner_link"/>
    <origin xyz="0 0 0.387" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.8325957145940461" upper="1.8325957145940461" effort="100" velocity="6"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="inner_link"/>
    <child link="outer_link"/>
    <origin xyz="0.325 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.748893571891069" upper="2.748893571891069" effort="100" velocity="6"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="outer_link"/>
    <child link="quill"/>
    <origin xyz="0.275 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.21" effort="300" velocity="1.1"/>
  </joint>
  <joint name="j4" type="continuous">
    <parent link="quill"/>
    <child link="flange_link"/>
    <origin xyz="0 0 -0.25" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="flange_tool" type="fixed">
    <parent link="flange_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
</robot>
