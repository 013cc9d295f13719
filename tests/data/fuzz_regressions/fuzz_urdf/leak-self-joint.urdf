<?xml version="1.0"?>
<!-- A mobile manipulator for ctamp: a four-wheeled base, a fixed mast, a 6-dof arm
     (reach about 0.8 m from the shoulder) and a parallel gripper. The base has no
     planar joint: ctamp adds the virtual planar joint "virtual_base" above base_link.
     Units: metres, radians, rad/s or m/s, N m or N. -->
<robot name="mobile_manipulator">

  <!-- Base: frame on the floor under the base centre, x forward. The shell is a
       chamfered box 0.6 x 0.5 x 0.3 m (meshes/base_shell.stl), 8 cm above the floor. -->
  <link name="base_link">
    <inertial><mass value="40.0"/><inertia ixx="0.01" ix‰="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.23" rpy="0 0 0"/>
      <geometry><mesh filename="package://mobile_manipulator/meshes/base_shell.stl" scale="1 1 1"/></geometry>
    </collision>
  </link>
  <link name="wheel_front_left">
    <inertial><mass value="1.4"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wheel_front_left_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_front_left"/>
    <origin xyz="0.2 0.28 0.1" rpy="0 0 0"/>
  </joint>
  <link name="wheel_front_right">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wheel_front_right_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_front_right"/>
    <origin xyz="0.2 -0.28 0.1" rpy="0 0 0"/>
  </joint>
  <link name="wheel_rear_left">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rear_left_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_rear_left"/>
    <origin xyz="-0.2 0.28 0.1" rpy="0 0 0"/>
  </joint>
  <link name="wheel_rear_right">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rear_right_joint" type="fixed">
    <parent link="base_link"/><child link="wheel_rear_right"/>
    <origin xyz="-0.2 -0.28 0.1" rpy="0 0 0"/>
  </joint>

  <!-- Mast: fixed, on top of the base (base top at z = 0.38). -->
  <link name="torso_link">
    <inertial><mass value="8.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.18 0.22 0.5"/></geometry>
    </collision>
  </link>
  <joint name="torso_joint" type="fixed">
    <parent link="base_link"/><child link="torso_link"/>
    <origin xyz="0 0 0.38" rpy="0 0 0"/>
  </joint>
  <link name="arm_base_link">
    <inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="torso_link"/><child link="arm_base_link"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>

  <!-- Arm: pan, shoulder, elbow, forear<geometry>ist pitch, wrist roll. Straight up at q = 0. -->
  <link name="arm_link_1">
    <inertial><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_0" type="revolute">
    <parent link="arm_base_link"/><child link="arm_link_1"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.5" effort="150"/>
  </joint>
  <link name="arm_link_2">
    <inertial><mass value="2.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.31"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/><child link="arm_link_2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.5" effort="150"/>
  </joint>
  <link name="arm_link_3">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.13"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/><child link="arm_link_3"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" velocity="1.8" effort="80"/>
  </joint>
  <link name="arm_link_4">
    <inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.13"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/><child link="arm_link_4"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.0" effort="30"/>
  </joint>
  <link name="arm_link_5">
    <inertial><mass value="0.8"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_5"/><child link="arm_link_5"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="30"/>
  </joint>
  <link name="arm_link_6">
    <inertial><mass value="0.3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="arm_joint_6" type="revolute">
    <parent link="arm_link_5"/><child link="arm_link_6"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.0" effort="20"/>
  </joint>

  <!-- Gripper: palm, tool frame on the palm face (z = approach, y = closing),
       two fingers sliding along +-y, 0 = closed, 0.05 = open (10 cm between the fingers). -->
  <link name="gripper_palm">
    <inertial><mass value="0.4"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.05 0.14 0.04"/></geometry>
    </collision>
  </link>
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="arm_link_6"/><child link="gripper_palm"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="tool_link"/>
  <joint name="tool_joint" type="fixed">
    <parent link="gripper_palm"/><child link="tool_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="left_finger">
    <inertial><mass value="0.05"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 0.006 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_palm"/><child link="left_finger"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" velocity="0.1" effort="40"/>
  </joint>
  <link name="right_finger">
    <inertial><mass value="0.05"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision>
      <origin xyz="0 -0.006 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_palm"/><child link="right_finger"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" velocity="0.1" effort="40"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
