<?xml version="1.0"?>
<!--
  robarch's own model of the case-study cell: a 3-axis overhead gantry (X, Y, Z
  prismatic) carrying an ABB IRB 4600-40/2.55 arm mounted upside down under the
  Z ram, with a tool changer on the flange.

  Units: metres and radians (URDF convention). robarch.geometry converts to
  millimetres on load.

  Gantry joint values are the world position of the arm mount point (the bottom
  of the Z ram): gantry_x, gantry_y along world x/y, gantry_z is the mount height.

  Arm dimensions follow the published IRB 4600-40/2.55 data sheet:
  J2 offset 175 mm forward and 495 mm up from J1's base, upper arm 1095 mm,
  J3-to-forearm offset 175 mm, forearm (J3 to wrist centre) 1270 mm, wrist centre
  to flange 135 mm. Axis limits from the same sheet: J1 +-180, J2 -90..+150,
  J3 -180..+75, J4 +-400, J5 -125..+120, J6 +-400 degrees.

  Collision geometry: one or more boxes per link (approximate envelopes).
  Inertials are placeholders (robarch does no dynamics; they keep simulators quiet).
-->
<robot name="gantry_irb4600">
  <link name="world"/>

  <joint name="gantry_x" type="prismatic">
    <parent link="world"/>
    <child link="gantry_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="10.0" effort="10000" velocity="1.0"/>
  </joint>
  <link name="gantry_x_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <!-- the bridge: spans the cell along y, high above the work area -->
    <collision>
      <origin xyz="0 2.25 9.0" rpy="0 0 0"/>
      <geometry><box size="0.5 12.0 0.6"/></geometry>
    </collision>
  </link>

  <joint name="gantry_y" type="prismatic">
    <parent link="gantry_x_link"/>
    <child link="gantry_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="7.0" effort="10000" velocity="1.0"/>
  </joint>
  <link name="gantry_y_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <!-- the carriage riding on the bridge -->
    <collision>
      <origin xyz="0 0 8.4" rpy="0 0 0"/>
      <geometry><box size="0.9 0.9 0.6"/></geometry>
    </collision>
  </link>

  <joint name="gantry_z" type="prismatic">
    <parent link="gantry_y_link"/>
    <child link="gantry_z_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="1.8" upper="7.0" effort="10000" velocity="0.5"/>
  </joint>
  <link name="gantry_z_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <!-- the Z ram: 7.5 m long, its frame at the arm mount (bottom end) -->
    <collision>
      <origin xyz="0 0 3.75" rpy="0 0 0"/>
      <geometry><box size="0.4 0.4 7.5"/></geometry>
    </collision>
  </link>

  <joint name="arm_mount" type="fixed">
    <parent link="gantry_z_link"/>
    <child link="base_link"/>
    <!-- upside down: the arm's z axis points to the ground -->
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="base_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="-0.05 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.7 0.6 0.2"/></geometry>
    </collision>
  </link>

  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1000" velocity="3.054"/>
  </joint>
  <link name="link_1">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="0.02 0 0.36" rpy="0 0 0"/>
      <geometry><box size="0.55 0.5 0.32"/></geometry>
    </collision>
  </link>

  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.175 0 0.495" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="2.6179938779914944" effort="1000" velocity="3.054"/>
  </joint>
  <link name="link_2">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="0 0 0.5475" rpy="0 0 0"/>
      <geometry><box size="0.22 0.3 1.1"/></geometry>
    </collision>
  </link>

  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 1.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="1.3089969389957472" effort="1000" velocity="3.054"/>
  </joint>
  <link name="link_3">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="0.0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.32 0.3"/></geometry>
    </collision>
  </link>

  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.175" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="1000" velocity="4.363"/>
  </joint>
  <link name="link_4">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="0.66 0 0" rpy="0 0 0"/>
      <geometry><box size="0.96 0.2 0.2"/></geometry>
    </collision>
  </link>

  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="1.27 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.1816615649929116" upper="2.0943951023931953" effort="1000" velocity="4.363"/>
  </joint>
  <link name="link_5">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="0.0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.18 0.22 0.18"/></geometry>
    </collision>
  </link>

  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.135 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="1000" velocity="6.283"/>
  </joint>
  <link name="link_6">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.16 0.16"/></geometry>
    </collision>
  </link>

  <joint name="flange" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <!-- tool0: z axis out of the flange -->
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool0"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>

  <joint name="tool_changer_mount" type="fixed">
    <parent link="tool0"/>
    <child link="tool_changer"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool_changer">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
  </link>

  <joint name="tool_changer_tip" type="fixed">
    <parent link="tool_changer"/>
    <child link="tool_interface"/>
    <!-- where a tool's attachment frame sits when the tool is locked on -->
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="tool_interface"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>
