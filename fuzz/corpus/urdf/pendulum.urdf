<?xml version="1.0"?>
<!-- A test model with closed-form dynamics (tests/cli/test_model_cli.cpp): a base, an arm
     hinged about y at the base origin, a slider moving along the arm (prismatic, axis -z of
     the arm) and a tip welded to the slider. At theta = 0 the arm hangs straight down. -->
<robot name="pendulum">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.4"/>
      <mass value="1.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="slider" type="prismatic">
    <parent link="arm"/>
    <child link="slide"/>
    <origin xyz="0 0 -0.8"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="10"/>
  </joint>
  <link name="slide">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="tip_fixed" type="fixed">
    <parent link="slide"/>
    <child link="tip"/>
    <origin xyz="0 0 -0.1"/>
  </joint>
  <link name="tip">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
