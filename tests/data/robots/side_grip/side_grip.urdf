<?xml version="1.0"?>
<!-- A test robot built unlike the shipped one, so that nothing of the shipped
     robot's conventions is taken for granted: a round base, a column at the back,
     a 7-dof arm (alternating roll and pitch joints, about 0.75 m from shoulder
     to flange) and a hand whose fingers point along the hand link's x axis and
     close along its z axis. No tool link: the scene says where the tool frame is
     (robot.tool: {link: hand, approach: x, closing: z, xyz: [0.04, 0, 0]}).
     The base has no planar joint (ctamp adds virtual_base). -->
<robot name="side_grip">
  <link name="base">
    <inertial><mass value="35"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="column">
    <inertial><mass value="6"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.5"/></geometry>
    </collision>
  </link>
  <joint name="column_joint" type="fixed">
    <parent link="base"/><child link="column"/>
    <origin xyz="-0.1 0 0.35" rpy="0 0 0"/>
  </joint>
  <link name="shoulder_mount">
    <inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="mount_joint" type="fixed">
    <parent link="column"/><child link="shoulder_mount"/>
    <origin xyz="0.05 0 0.5" rpy="0 0 0"/>
  </joint>
  <link name="a1">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.034999999999999996" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="a1_joint" type="revolute">
    <parent link="shoulder_mount"/><child link="a1"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.5" effort="60"/>
  </joint>
  <link name="a2">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.155" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="a2_joint" type="revolute">
    <parent link="a1"/><child link="a2"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.5" effort="60"/>
  </joint>
  <link name="a3">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.030000000000000002" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="a3_joint" type="revolute">
    <parent link="a2"/><child link="a3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.5" effort="60"/>
  </joint>
  <link name="a4">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.26"/></geometry>
    </collision>
  </link>
  <joint name="a4_joint" type="revolute">
    <parent link="a3"/><child link="a4"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="2.3" velocity="1.5" effort="60"/>
  </joint>
  <link name="a5">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.030000000000000002" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="a5_joint" type="revolute">
    <parent link="a4"/><child link="a5"/>
    <origin xyz="0 0 0.26" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.5" effort="60"/>
  </joint>
  <link name="a6">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.034999999999999996" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="a6_joint" type="revolute">
    <parent link="a5"/><child link="a6"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.5" effort="60"/>
  </joint>
  <link name="a7">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="a7_joint" type="revolute">
    <parent link="a6"/><child link="a7"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.5" effort="60"/>
  </joint>
  <link name="hand">
    <inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.07 0.13"/></geometry>
    </collision>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="a7"/><child link="hand"/>
    <origin xyz="0 0 0.02" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <link name="finger_a">
    <inertial><mass value="0.05"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0.025 0 0.006" rpy="0 0 0"/>
      <geometry><box size="0.05 0.02 0.01"/></geometry>
    </collision>
  </link>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="hand"/><child link="finger_a"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.05" velocity="0.1" effort="40"/>
  </joint>
  <link name="finger_b">
    <inertial><mass value="0.05"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0.025 0 -0.006" rpy="0 0 0"/>
      <geometry><box size="0.05 0.02 0.01"/></geometry>
    </collision>
  </link>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="hand"/><child link="finger_b"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.05" velocity="0.1" effort="40"/>
    <mimic joint="finger_a_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
