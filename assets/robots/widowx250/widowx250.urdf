<?xml version="1.0"?>
<!-- WidowX 250 6-DoF arm with a parallel-jaw gripper, authored for gambench from the
     published link offsets (see DESIGN.md section 4). Primitive geometry; masses and
     inertias are plausible (boxes of the given mass). Joint q of each finger is the
     distance of the finger's outer edge from the gripper centreline; its pad's inner
     face sits 1 cm further in, so the jaw gap is 2 (q - 0.01) m. -->
<robot name="widowx250">
  <material name="body"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="accent"><color rgba="0.85 0.35 0.1 1"/></material>
  <material name="pad"><color rgba="0.05 0.05 0.05 1"/></material>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="1.0"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.0024"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.12 0.12 0.06"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.12 0.12 0.06"/></geometry></collision>
  </link>

  <joint name="waist" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.0716"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="3.14"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.48"/>
      <inertia ixx="0.00030" ixy="0" ixz="0" iyy="0.00030" iyz="0" izz="0.00040"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.045" length="0.04"/></geometry><material name="body"/></visual>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.03865"/><axis xyz="0 1 0"/>
    <limit lower="-1.8850" upper="1.9897" effort="20" velocity="3.14"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="0.025 0 0.125"/><mass value="0.43"/>
      <inertia ixx="0.0023" ixy="0" ixz="0" iyy="0.0023" iyz="0" izz="0.00015"/></inertial>
    <visual><origin xyz="0.025 0 0.125" rpy="0 0.197 0"/><geometry><box size="0.035 0.04 0.255"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0.025 0 0.125" rpy="0 0.197 0"/><geometry><box size="0.035 0.04 0.2"/></geometry></collision>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/><child link="upper_forearm_link"/>
    <origin xyz="0.04975 0 0.25"/><axis xyz="0 1 0"/>
    <limit lower="-2.1468" upper="1.6057" effort="15" velocity="3.14"/>
  </joint>
  <link name="upper_forearm_link">
    <inertial><origin xyz="0.0875 0 0"/><mass value="0.22"/>
      <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00058" iyz="0" izz="0.00058"/></inertial>
    <visual><origin xyz="0.0875 0 0"/><geometry><box size="0.175 0.035 0.035"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.12 0.035 0.035"/></geometry></collision>
  </link>

  <joint name="forearm_roll" type="revolute">
    <parent link="upper_forearm_link"/><child link="lower_forearm_link"/>
    <origin xyz="0.175 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="2" velocity="3.14"/>
  </joint>
  <link name="lower_forearm_link">
    <inertial><origin xyz="0.0375 0 0"/><mass value="0.17"/>
      <inertia ixx="0.00003" ixy="0" ixz="0" iyy="0.00010" iyz="0" izz="0.00010"/></inertial>
    <visual><origin xyz="0.0375 0 0"/><geometry><box size="0.075 0.032 0.032"/></geometry><material name="accent"/></visual>
  </link>

  <joint name="wrist_angle" type="revolute">
    <parent link="lower_forearm_link"/><child link="wrist_link"/>
    <origin xyz="0.075 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.7453" upper="2.1468" effort="5" velocity="3.14"/>
  </joint>
  <link name="wrist_link">
    <inertial><origin xyz="0.0325 0 0"/><mass value="0.08"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00003" iyz="0" izz="0.00003"/></inertial>
    <visual><origin xyz="0.0325 0 0"/><geometry><box size="0.065 0.03 0.03"/></geometry><material name="body"/></visual>
  </link>

  <joint name="wrist_rotate" type="revolute">
    <parent link="wrist_link"/><child link="gripper_link"/>
    <origin xyz="0.065 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="1" velocity="3.14"/>
  </joint>
  <link name="gripper_link">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.12"/>
      <inertia ixx="0.00006" ixy="0" ixz="0" iyy="0.00003" iyz="0" izz="0.00006"/></inertial>
    <visual><origin xyz="0.03 0 0"/><geometry><box size="0.05 0.085 0.035"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.05 0.085 0.035"/></geometry></collision>
  </link>

  <!-- The tool centre point between the finger pads. -->
  <joint name="ee_gripper" type="fixed">
    <parent link="gripper_link"/><child link="ee_gripper_link"/>
    <origin xyz="0.094 0 0"/>
  </joint>
  <link name="ee_gripper_link"/>

  <joint name="left_finger" type="prismatic">
    <parent link="gripper_link"/><child link="left_finger_link"/>
    <origin xyz="0.055 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0.015" upper="0.037" effort="60" velocity="0.5"/>
  </joint>
  <link name="left_finger_link">
    <inertial><origin xyz="0.03 -0.005 0"/><mass value="0.03"/>
      <inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/></inertial>
    <visual><origin xyz="0.025 -0.005 0"/><geometry><box size="0.048 0.01 0.022"/></geometry><material name="pad"/></visual>
    <collision><origin xyz="0.025 -0.005 0"/><geometry><box size="0.048 0.01 0.022"/></geometry></collision>
  </link>

  <joint name="right_finger" type="prismatic">
    <parent link="gripper_link"/><child link="right_finger_link"/>
    <origin xyz="0.055 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0.015" upper="0.037" effort="60" velocity="0.5"/>
  </joint>
  <link name="right_finger_link">
    <inertial><origin xyz="0.03 0.005 0"/><mass value="0.03"/>
      <inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/></inertial>
    <visual><origin xyz="0.025 0.005 0"/><geometry><box size="0.048 0.01 0.022"/></geometry><material name="pad"/></visual>
    <collision><origin xyz="0.025 0.005 0"/><geometry><box size="0.048 0.01 0.022"/></geometry></collision>
  </link>
</robot>
