<?xml version="1.0"?>
<!-- Franka Emika Panda with its hand, for the URDF import tests, laid out as franka_description
     lays it out: each joint frame is turned from the one before by an rpy of +-pi/2, after
     Franka's published modified-DH table (d1 = 0.333, d3 = 0.316, a3 = 0.0825, a4 = -0.0825,
     d5 = 0.384, a6 = 0.088, flange d = 0.107 m) and its joint limits. Inertials approximate (of the
     size franka_description gives; the tests check the import, not these values). Visual meshes
     are named only to be ignored. -->
<robot name="panda">
  <link name="panda_link0">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link0.dae"/></geometry></visual>
    <inertial>
      <origin xyz="-0.025566 -2.88e-05 0.057332" rpy="0 0 0"/>
      <mass value="2.814271"/>
      <inertia ixx="0.0075" ixy="-1e-05" ixz="-0.0012" iyy="0.0105" iyz="0" izz="0.0105"/>
    </inertial>
  </link>
  <link name="panda_link1">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link1.dae"/></geometry></visual>
    <inertial>
      <origin xyz="0 -0.0324958 -0.0675818" rpy="0 0 0"/>
      <mass value="2.74"/>
      <inertia ixx="0.0180416" ixy="0" ixz="0" iyy="0.0159136" iyz="0.0046884" izz="0.0062069"/>
    </inertial>
  </link>
  <link name="panda_link2">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link2.dae"/></geometry></visual>
    <inertial>
      <origin xyz="0 -0.06861 0.0322285" rpy="0 0 0"/>
      <mass value="2.74"/>
      <inertia ixx="0.0182856" ixy="0" ixz="0" iyy="0.00621358" iyz="-0.00472844" izz="0.0161514"/>
    </inertial>
  </link>
  <link name="panda_link3">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link3.dae"/></geometry></visual>
    <inertial>
      <origin xyz="0.0469893 0.0316374 -0.031704" rpy="0 0 0"/>
      <mass value="2.38"/>
      <inertia ixx="0.00771377" ixy="-0.00248491" ixz="-0.00332148" iyy="0.00989108" iyz="-0.00217796" izz="0.00811723"/>
    </inertial>
  </link>
  <link name="panda_link4">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link4.dae"/></geometry></visual>
    <inertial>
      <origin xyz="-0.0360446 0.0336853 0.031882" rpy="0 0 0"/>
      <mass value="2.38"/>
      <inertia ixx="0.00799664" ixy="0.00347096" ixz="-0.00241223" iyy="0.00825391" iyz="0.00235774" izz="0.0102515"/>
    </inertial>
  </link>
  <link name="panda_link5">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link5.dae"/></geometry></visual>
    <inertial>
      <origin xyz="0 0.0610427 -0.104176" rpy="0 0 0"/>
      <mass value="2.74"/>
      <inertia ixx="0.030371" ixy="6.50284e-07" ixz="-1.05129e-05" iyy="0.0288752" iyz="-0.00775653" izz="0.00444846"/>
    </inertial>
  </link>
  <link name="panda_link6">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link6.dae"/></geometry></visual>
    <inertial>
      <origin xyz="0.0510509 0.009108 0.0106343" rpy="0 0 0"/>
      <mass value="1.55"/>
      <inertia ixx="0.00303336" ixy="-0.000437277" ixz="0.000629257" iyy="0.00404479" iyz="0.000130472" izz="0.00558234"/>
    </inertial>
  </link>
  <link name="panda_link7">
    <visual><geometry><mesh filename="package://franka_description/meshes/visual/link7.dae"/></geometry></visual>
    <inertial>
      <origin xyz="0.0109695 0.0107965 0.0650412" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="0.000888868" ixy="-0.00012239" ixz="3.98699e-05" iyy="0.000888001" iyz="-9.33825e-05" izz="0.0007176"/>
    </inertial>
  </link>
  <link name="panda_link8">
  </link>
  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
  </link>
  <link name="panda_hand_tcp">
  </link>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0.015 0.022" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 -0.015 0.022" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" effort="100" velocity="0.2"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" effort="100" velocity="0.2"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>
</robot>
