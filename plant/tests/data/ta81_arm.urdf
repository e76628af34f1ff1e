<?xml version="1.0"?>
<!--
  The 4-DOF arm of Takegaki & Arimoto 1981 [TA81] Table 1, as restated in MODELS.md 3.
  Link 1 yaws about z; links 2-4 pitch about the local y axis and point along local z.
  Link 1's Ix = Iy = 0.02 (thin disc, Iz/2) are not in the paper and do not enter
  the dynamics (link 1 only rotates about z).

  To exercise the loader, this file describes the same mass distribution in a
  roundabout way (the test checks it gives the preset's M, C, g):
  - the base link carries an inertial, which belongs to the fixed world and is ignored;
  - link 2's inertial frame is rotated about z (Ix = Iy, so the tensor is unchanged);
  - link 3 (1.5 kg, COM 0.25, I = diag(0.03, 0.03, 0.0025)) is split into two 0.75 kg
    halves at 0.15 and 0.35 joined by a fixed joint, each with
    I = diag(0.0075, 0.0075, 0.00125): 2 * 0.0075 + 2 * 0.75 * 0.1^2 = 0.03;
    the fixed joint also yaws the frame by 1.2 rad, undone by joint 4's origin;
  - a massless tool frame at the tip hangs on a fixed joint.
-->
<robot name="ta81_arm">
  <link name="base_link">
    <inertial>
      <mass value="10.0"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0.7"/>
      <mass value="2.0"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.15"/>
      <mass value="0.75"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.00125"/>
    </inertial>
  </link>
  <link name="link3_outer">
    <inertial>
      <mass value="0.75"/>
      <inertia ixx="0.0075" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.00125"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.15"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="tool"/>

  <joint name="theta1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="50" velocity="3"/>
  </joint>
  <joint name="theta3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="3"/>
  </joint>
  <joint name="link3_split" type="fixed">
    <parent link="link3"/>
    <child link="link3_outer"/>
    <origin xyz="0 0 0.35" rpy="0 0 1.2"/>
  </joint>
  <joint name="theta4" type="revolute">
    <parent link="link3_outer"/>
    <child link="link4"/>
    <origin xyz="0 0 0.15" rpy="0 0 -1.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="link4"/>
    <child link="tool"/>
    <origin xyz="0 0 0.3"/>
  </joint>
</robot>
