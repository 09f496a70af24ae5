<?xml version="1.0" encoding="utf-8"?>
<!-- Yaskawa Motoman GP8 for the URDF import tests, as a CAD exporter (SolidWorks to URDF) writes an arm:
     every link's frame is the part's own, turned from the arm's axes, so every joint origin has an rpy and
     no joint axis is along a frame axis. Geometry from Yaskawa's data sheet and motoman_gp8_support: S at
     330 mm, shoulder offset 40 mm, lower arm 345 mm, elbow offset 40 mm, forearm 340 mm, flange 80 mm;
     limits and speeds from the data sheet. Yaskawa publishes no link inertias: the masses are an
     estimated split of the 32 kg arm, the inertias solid cylinders, written in the turned frames.
     Numbers to full double precision, as an exporter working in doubles writes them. -->
<robot name="motoman_gp8">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.05"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/base.STL"/></geometry></visual>
  </link>
  <link name="S_link">
    <inertial>
      <origin xyz="0.06161322817557876 0.04602465794798859 0.022034994317102017" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.019525992862415926" ixy="-0.0038400479973001076" ixz="-0.001838480492207651" iyy="0.021798177207293594" iyz="-0.0013733322908642104" izz="0.02400916326362382"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/S_link.STL"/></geometry></visual>
  </link>
  <joint name="S_joint" type="revolute">
    <origin xyz="0 0 0.33" rpy="-2.0173120613613755 0.8791003471024421 -0.20565870101575046"/>
    <parent link="base"/>
    <child link="S_link"/>
    <axis xyz="-0.7701653521947345 -0.5753082243498573 -0.2754374289637752"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="0" velocity="7.941248"/>
  </joint>
  <link name="L_link">
    <inertial>
      <origin xyz="0.12252535852695447 -0.08333955579296194 0.08568579204321483" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.028419415506472204" ixy="0.01962254226334888" ixz="-0.01854326824403707" iyy="0.05221169406608689" iyz="0.01044299235008374" izz="0.0533938904274409"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/L_link.STL"/></geometry></visual>
  </link>
  <joint name="L_joint" type="revolute">
    <origin xyz="0.024976111537876794 -0.030728056431736067 -0.005655121605729105" rpy="2.438529502606682 -0.37654790330133203 -2.570404959040487"/>
    <parent link="S_link"/>
    <child link="L_link"/>
    <axis xyz="0.5927547161725085 0.3830330646699805 -0.7084684310714005"/>
    <limit lower="-1.1344640137963142" upper="2.530727415391778" effort="0" velocity="6.719518"/>
  </joint>
  <link name="U_link">
    <inertial>
      <origin xyz="0.010368492909038065 0.006720238431584798 0.03387230063367231" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.005364760872465215" ixy="0.00016961341382312853" ixz="0.000386317381966096" iyy="0.005214033582793387" iyz="-0.0005943861443733493" izz="0.004121205544741399"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/U_link.STL"/></geometry></visual>
  </link>
  <joint name="U_joint" type="revolute">
    <origin xyz="0.2727132719611152 -0.15358363883734705 0.14513627106186153" rpy="2.6375699236741776 -0.88936024081862 -0.5575359901303292"/>
    <parent link="L_link"/>
    <child link="U_link"/>
    <axis xyz="0.3610666293112401 0.8874115388790942 -0.2865861997062268"/>
    <limit lower="-1.2217304763960306" upper="3.3161255787892263" effort="0" velocity="9.075712"/>
  </joint>
  <link name="R_link">
    <inertial>
      <origin xyz="0.1456984855000484 0.004766292475591687 -0.0874598981192484" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.005906570230627612" ixy="-0.0003753348690709002" ixz="0.006887271307341951" iyy="0.017367721521221444" iyz="0.00022530604416977029" izz="0.013245708248150944"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/R_link.STL"/></geometry></visual>
  </link>
  <joint name="R_joint" type="revolute">
    <origin xyz="0.03590485535072818 -0.009896737330993277 0.014590954473392592" rpy="2.8212427675953977 -0.580863598640868 1.8509494462017975"/>
    <parent link="U_link"/>
    <child link="R_link"/>
    <axis xyz="-0.8570499147061671 -0.028037014562304036 0.5144699889367552"/>
    <limit lower="-3.3161255787892263" upper="3.3161255787892263" effort="0" velocity="9.599311"/>
  </joint>
  <link name="B_link">
    <inertial>
      <origin xyz="-0.0003417536077322939 0.013754282563865917 0.014515609378353216" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0010074992742952662" ixy="3.2278984727014016e-07" ixz="-3.0587698143301806e-07" iyy="0.0008639246853163515" iyz="0.00013605255628432706" izz="0.0008785760403883816"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/B_link.STL"/></geometry></visual>
  </link>
  <joint name="B_joint" type="revolute">
    <origin xyz="0.2913969710000967 0.009532584951183254 -0.17491979623849674" rpy="-1.3761362857505028 -0.3073198446493 -1.367766909579319"/>
    <parent link="R_link"/>
    <child link="B_link"/>
    <axis xyz="0.0016319119575620806 -0.7258663022536126 0.6878338811922757"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="0" velocity="9.599311"/>
  </joint>
  <link name="T_link">
    <inertial>
      <origin xyz="-0.00501904749609704 0.005392854257227249 0.006762121352965206" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="6.132315447776322e-05" ixy="-1.0375680135011863e-05" ixz="-1.3010106493880001e-05" iyy="6.281510286521606e-05" iyz="1.3979068388386511e-05" izz="6.919507599035406e-05"/>
    </inertial>
    <visual><geometry><mesh filename="package://gp8_description/meshes/T_link.STL"/></geometry></visual>
  </link>
  <joint name="T_joint" type="revolute">
    <origin xyz="-0.0013670144309291254 0.055017130255463675 0.05806243751341289" rpy="-1.7613260360847804 -1.1524139287436883 -2.5016652286043395"/>
    <parent link="B_link"/>
    <child link="T_link"/>
    <axis xyz="-0.501904749609704 0.5392854257227249 0.6762121352965206"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="17.453293"/>
  </joint>
  <link name="tool0"/>
  <joint name="T_joint-tool0" type="fixed">
    <origin xyz="5.551115123125783e-17 -5.551115123125783e-17 -1.1102230246251565e-16" rpy="-2.420392275097822 -0.450110049877284 -1.9325659133363178"/>
    <parent link="T_link"/>
    <child link="tool0"/>
  </joint>
</robot>
