<?xml version="1.0"?>
<!--
  The 4-DOF arm of M. Takegaki, S. Arimoto, "A New Feedback Method for Dynamic Control of
  Manipulators", ASME J. Dyn. Sys., Meas., Control 103(2), 1981 [TA81], Table 1, exactly
  as agon's `ta81-arm` preset defines it (plant/src/chain/presets.rs `ta81_arm`,
  docs/models.md 3), so loading this file gives the preset's chain:

  | link | mass kg | Ix, Iy, Iz kg m^2     | length m | COM m |
  | 1    | 4.0     | 0.02, 0.02, 0.04      | 0        | 0     |
  | 2    | 2.0     | 0.06, 0.06, 0.008     | 0.6      | 0.3   |
  | 3    | 1.5     | 0.03, 0.03, 0.0025    | 0.5      | 0.25  |
  | 4    | 1.0     | 0.01, 0.01, 0.001     | 0.3      | 0.15  |

  Joint 1 yaws about z; joints 2-4 pitch about the local y axis; each link points along
  its local z, and at q = 0 the arm points straight up. Link 1's Ix = Iy = 0.02 (thin
  disc, Iz / 2) are not in the paper (it gives only Iz) and do not enter the dynamics.
  The joints are `continuous` because the paper gives no joint limits (the preset has
  none). `tool` is the arm's tip, 0.3 m along link 4 (the point [TA81]'s task map
  y = (x, y, z, phi_4) tracks). Gravity (0, 0, -9.8) m/s^2 is agon's default.
-->
<robot name="ta81_arm">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.06" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="tool"/>

  <joint name="theta1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="theta2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="theta3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="theta4" type="continuous">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="link4"/>
    <child link="tool"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
</robot>
