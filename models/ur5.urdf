<?xml version="1.0"?>
<!--
  A UR5-like 6-DOF arm, written for agon's model zoo (issue 13). Not a copy of any file;
  the numbers come from these published sources:

  - Kinematics (joint origins): Universal Robots' nominal DH parameters for the UR5,
    d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823
    (Universal Robots, "DH parameters for calculations of kinematics and dynamics";
    the same values as ros-industrial/universal_robot ur_description/config/ur5/
    physical_parameters.yaml `dh_parameters`), placed in URDF frames as in that
    package's config/ur5/default_kinematics.yaml (commit a7a2c54, 2024-03-20); the
    ~1e-11 m residues of that file's numeric conversion are dropped here.
  - Masses: Universal Robots' published UR5 link masses (same file, `inertia_parameters`):
    shoulder 3.7, upper arm 8.393, forearm 2.275, wrist 1 1.219, wrist 2 1.219,
    wrist 3 0.1879 kg; base 4.0 kg (fixed, it does not enter the dynamics).
  - Inertias: solid cylinders I = m (3 r^2 + l^2) / 12 (transverse), m r^2 / 2 (axial),
    with the radii and lengths of that file's `inertia_parameters.links` and the inertial
    origins of ur_description/urdf/inc/ur_macro.xacro (upper arm at (-a2/2, 0, 0.136),
    forearm at (-a3/2, 0, elbow_offset = 0.0165), both rotated rpy (0, pi/2, 0) so the
    cylinder axis runs along the link; wrist 3 at (0, 0, -l/2)); printed to 10 digits.
  - Frames: `base` (REP-103 base frame, yawed by pi) beside `base_link`, `flange` and
    `tool0` on wrist 3, as in ur_macro.xacro; `ft_frame` on wrist 3 (rpy (pi, 0, 0)) as in
    UniversalRobots/Universal_Robots_ROS2_Description urdf/ur_macro.xacro. `base` and
    `ft_frame` are massless side branches (base_link and wrist_3_link each have two
    child joints); the chain's tip is `tool0`.
  - Limits: ur_description config/ur5/joint_limits.yaml (+-2 pi, elbow +-pi;
    150 / 150 / 150 / 28 / 28 / 28 N m; pi rad/s).

  Gravity is not part of URDF; agon uses (0, 0, -9.8) m/s^2.
-->
<robot name="ur5">
  <link name="base_link"/>
  <link name="base_link_inertia">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.004433333333" ixy="0" ixz="0" iyy="0.004433333333" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.01497235833" ixy="0" ixz="0" iyy="0.01497235833" iyz="0" izz="0.01040625"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.136" rpy="0 1.5707963267948966 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.1338858354" ixy="0" ixz="0" iyy="0.1338858354" iyz="0" izz="0.0151074"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.196125 0 0.0165" rpy="0 1.5707963267948966 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.03121680352" ixy="0" ixz="0" iyy="0.03121680352" iyz="0" izz="0.004095"/>
    </inertial>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.002013889583" ixy="0" ixz="0" iyy="0.002013889583" iyz="0" izz="0.0021942"/>
    </inertial>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.001831039583" ixy="0" ixz="0" iyy="0.001831039583" iyz="0" izz="0.0021942"/>
    </inertial>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 -0.01525" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="8.062475833e-05" ixy="0" ixz="0" iyy="8.062475833e-05" iyz="0" izz="0.0001321171875"/>
    </inertial>
  </link>
  <link name="flange"/>
  <link name="tool0"/>
  <!-- side branches: massless frames beside the chain -->
  <link name="base"/>
  <link name="ft_frame"/>

  <joint name="base_link-base_link_inertia" type="fixed">
    <parent link="base_link"/>
    <child link="base_link_inertia"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.09465 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0823 0" rpy="1.5707963267948966 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
  </joint>
  <joint name="flange-tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
  </joint>
  <!-- side branches -->
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <joint name="wrist_3_link-ft_frame" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ft_frame"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
</robot>
