<?xml version="1.0"?>
<!--
  vigil mobile manipulator, primitive geometry only.
  Base: Pioneer 3-DX footprint (0.45 x 0.38 m), driven as a unicycle through the planar joints
  base_x / base_y / base_yaw (velocity drives; the root is fixed to the world).
  Arm: 6-DoF chain with the proportions of a Kinova Jaco 2 (0.90 m from shoulder to grasp centre),
  two prismatic fingers (visual only; grasps attach the object, see hal/sim/grasp.py).
  Head: pan-tilt unit (PTU-46-17.5) on a mast, RGB-D camera on the tilt link.
  Joint limits of the arm and the pan-tilt are set from the config at load time.
-->
<robot name="vigil_robot">
  <material name="base_red"><color rgba="0.70 0.12 0.10 1"/></material>
  <material name="dark"><color rgba="0.12 0.12 0.14 1"/></material>
  <material name="arm_grey"><color rgba="0.30 0.32 0.36 1"/></material>
  <material name="silver"><color rgba="0.75 0.76 0.78 1"/></material>

  <link name="world_root">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="base_x_link">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="base_y_link">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="base_x" type="prismatic">
    <parent link="world_root"/><child link="base_x_link"/>
    <axis xyz="1 0 0"/><limit lower="-50" upper="50" effort="1000" velocity="2"/>
  </joint>
  <joint name="base_y" type="prismatic">
    <parent link="base_x_link"/><child link="base_y_link"/>
    <axis xyz="0 1 0"/><limit lower="-50" upper="50" effort="1000" velocity="2"/>
  </joint>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.16"/><mass value="9.0"/>
      <inertia ixx="0.15" iyy="0.2" izz="0.25" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.16"/><geometry><box size="0.45 0.38 0.20"/></geometry><material name="base_red"/></visual>
    <visual><origin xyz="0 0.205 0.095" rpy="1.5708 0 0"/><geometry><cylinder radius="0.095" length="0.04"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 -0.205 0.095" rpy="1.5708 0 0"/><geometry><cylinder radius="0.095" length="0.04"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0 0 0.27"/><geometry><box size="0.44 0.36 0.02"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.17"/><geometry><box size="0.45 0.38 0.22"/></geometry></collision>
  </link>
  <joint name="base_yaw" type="continuous">
    <parent link="base_y_link"/><child link="base_link"/><axis xyz="0 0 1"/>
  </joint>

  <!-- mast and pan-tilt head -->
  <link name="mast_link">
    <inertial><origin xyz="0 0 0.42"/><mass value="1.0"/><inertia ixx="0.05" iyy="0.05" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.42"/><geometry><box size="0.05 0.05 0.84"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="0 0 0.42"/><geometry><box size="0.05 0.05 0.84"/></geometry></collision>
  </link>
  <joint name="mast_mount" type="fixed">
    <parent link="base_link"/><child link="mast_link"/><origin xyz="-0.15 0 0.28"/>
  </joint>
  <link name="pan_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.4"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.08 0.06 0.06"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="pan_joint" type="revolute">
    <parent link="mast_link"/><child link="pan_link"/><origin xyz="0 0 0.84"/>
    <axis xyz="0 0 1"/><limit lower="-2.775" upper="2.775" effort="20" velocity="5"/>
  </joint>
  <link name="tilt_link">
    <inertial><mass value="0.3"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.02 0 0.02"/><geometry><box size="0.04 0.18 0.04"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="tilt_joint" type="revolute">
    <parent link="pan_link"/><child link="tilt_link"/><origin xyz="0 0 0.08"/>
    <!-- axis -y: a positive tilt looks up -->
    <axis xyz="0 -1 0"/><limit lower="-0.82" upper="0.54" effort="20" velocity="5"/>
  </joint>
  <link name="camera_link">
    <inertial><mass value="0.2"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="-0.01 0 0"/><geometry><box size="0.035 0.18 0.03"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="tilt_link"/><child link="camera_link"/><origin xyz="0.04 0 0.05"/>
  </joint>

  <!-- 6-DoF arm -->
  <link name="arm_base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.05" length="0.10"/></geometry><material name="arm_grey"/></visual>
  </link>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/><child link="arm_base_link"/><origin xyz="0.12 0 0.28"/>
  </joint>
  <link name="arm_link_1">
    <inertial><origin xyz="0 0 0.09"/><mass value="0.7"/><inertia ixx="0.003" iyy="0.003" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.09"/><geometry><cylinder radius="0.045" length="0.175"/></geometry><material name="arm_grey"/></visual>
    <collision><origin xyz="0 0 0.09"/><geometry><cylinder radius="0.045" length="0.175"/></geometry></collision>
  </link>
  <joint name="arm_joint_1" type="revolute">
    <parent link="arm_base_link"/><child link="arm_link_1"/><origin xyz="0 0 0.10"/>
    <axis xyz="0 0 1"/><limit lower="-3.1416" upper="3.1416" effort="40" velocity="1.5"/>
  </joint>
  <link name="arm_link_2">
    <inertial><origin xyz="0 0 0.205"/><mass value="0.9"/><inertia ixx="0.013" iyy="0.013" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.205"/><geometry><cylinder radius="0.04" length="0.41"/></geometry><material name="arm_grey"/></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.205"/><geometry><cylinder radius="0.04" length="0.33"/></geometry></collision>
  </link>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/><child link="arm_link_2"/><origin xyz="0 0 0.1755"/>
    <axis xyz="0 1 0"/><limit lower="-2.2" upper="2.2" effort="40" velocity="1.5"/>
  </joint>
  <link name="arm_link_3">
    <inertial><origin xyz="0 0 0.125"/><mass value="0.6"/><inertia ixx="0.004" iyy="0.004" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.125"/><geometry><cylinder radius="0.035" length="0.25"/></geometry><material name="arm_grey"/></visual>
    <visual><geometry><sphere radius="0.045"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.125"/><geometry><cylinder radius="0.035" length="0.17"/></geometry></collision>
  </link>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/><child link="arm_link_3"/><origin xyz="0 0 0.41"/>
    <axis xyz="0 1 0"/><limit lower="-2.6" upper="2.6" effort="30" velocity="1.5"/>
  </joint>
  <link name="arm_link_4">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.3"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.03" length="0.08"/></geometry><material name="arm_grey"/></visual>
  </link>
  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/><child link="arm_link_4"/><origin xyz="0 0 0.25"/>
    <axis xyz="0 0 1"/><limit lower="-3.1416" upper="3.1416" effort="20" velocity="2"/>
  </joint>
  <link name="arm_link_5">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.3"/><inertia ixx="0.0004" iyy="0.0004" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.03" length="0.06"/></geometry><material name="arm_grey"/></visual>
    <visual><geometry><sphere radius="0.035"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_4"/><child link="arm_link_5"/><origin xyz="0 0 0.08"/>
    <axis xyz="0 1 0"/><limit lower="-2.6" upper="2.6" effort="20" velocity="2"/>
  </joint>
  <link name="hand_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.4"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.06 0.14 0.05"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.06 0.14 0.05"/></geometry></collision>
  </link>
  <joint name="arm_joint_6" type="revolute">
    <parent link="arm_link_5"/><child link="hand_link"/><origin xyz="0 0 0.06"/>
    <axis xyz="0 0 1"/><limit lower="-3.1416" upper="3.1416" effort="20" velocity="2"/>
  </joint>
  <link name="finger_left_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.05"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.006 0.05"/><geometry><box size="0.03 0.012 0.10"/></geometry><material name="silver"/></visual>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand_link"/><child link="finger_left_link"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.08" effort="50" velocity="0.2"/>
  </joint>
  <link name="finger_right_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.05"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 -0.006 0.05"/><geometry><box size="0.03 0.012 0.10"/></geometry><material name="silver"/></visual>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand_link"/><child link="finger_right_link"/><origin xyz="0 0 0.05"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.08" effort="50" velocity="0.2"/>
  </joint>
  <!-- grasp centre: between the finger pads, 0.90 m from the shoulder when the arm is straight -->
  <link name="grasp_link">
    <inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="grasp_frame" type="fixed">
    <parent link="hand_link"/><child link="grasp_link"/><origin xyz="0 0 0.10"/>
  </joint>
</robot>
