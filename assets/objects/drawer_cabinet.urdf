<?xml version="1.0"?>
<!-- A low cabinet (16 x 18 x 10 cm) with one drawer that slides out towards -x (the
     cabinet's front) on the prismatic joint "slide", 0 (shut) to 0.13 m. The handle is a
     2 cm bar 5 cm in front of the drawer's face, so open fingers fit behind it. The
     joint's friction (N) holds the drawer where it is left. -->
<robot name="drawer_cabinet">
  <material name="wood"><color rgba="0.55 0.36 0.22 1"/></material>
  <material name="drawer"><color rgba="0.82 0.7 0.52 1"/></material>
  <material name="handle"><color rgba="0.2 0.2 0.22 1"/></material>
  <link name="cabinet">
    <visual><origin xyz="0 0 0.005"/><geometry><box size="0.16 0.18 0.01"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 0 0.095"/><geometry><box size="0.16 0.18 0.01"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 0.085 0.05"/><geometry><box size="0.16 0.01 0.08"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 -0.085 0.05"/><geometry><box size="0.16 0.01 0.08"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0.075 0 0.05"/><geometry><box size="0.01 0.16 0.08"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0 0.005"/><geometry><box size="0.16 0.18 0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.095"/><geometry><box size="0.16 0.18 0.01"/></geometry></collision>
    <collision><origin xyz="0 0.085 0.05"/><geometry><box size="0.16 0.01 0.08"/></geometry></collision>
    <collision><origin xyz="0 -0.085 0.05"/><geometry><box size="0.16 0.01 0.08"/></geometry></collision>
    <collision><origin xyz="0.075 0 0.05"/><geometry><box size="0.01 0.16 0.08"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="cabinet"/><child link="drawer"/>
    <origin xyz="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.13" effort="100" velocity="0.5"/>
    <dynamics damping="0" friction="3"/>
  </joint>
  <link name="drawer">
    <inertial><origin xyz="-0.01 0 0.03"/><mass value="0.3"/><inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0012"/></inertial>
    <visual><origin xyz="-0.0075 0 0.0145"/><geometry><box size="0.145 0.15 0.005"/></geometry><material name="drawer"/></visual>
    <visual><origin xyz="-0.0075 0.0725 0.038"/><geometry><box size="0.145 0.005 0.042"/></geometry><material name="drawer"/></visual>
    <visual><origin xyz="-0.0075 -0.0725 0.038"/><geometry><box size="0.145 0.005 0.042"/></geometry><material name="drawer"/></visual>
    <visual><origin xyz="0.0625 0 0.038"/><geometry><box size="0.005 0.15 0.042"/></geometry><material name="drawer"/></visual>
    <visual><origin xyz="-0.085 0 0.048"/><geometry><box size="0.01 0.17 0.074"/></geometry><material name="drawer"/></visual>
    <collision><origin xyz="-0.0075 0 0.0145"/><geometry><box size="0.145 0.15 0.005"/></geometry></collision>
    <collision><origin xyz="-0.0075 0.0725 0.038"/><geometry><box size="0.145 0.005 0.042"/></geometry></collision>
    <collision><origin xyz="-0.0075 -0.0725 0.038"/><geometry><box size="0.145 0.005 0.042"/></geometry></collision>
    <collision><origin xyz="0.0625 0 0.038"/><geometry><box size="0.005 0.15 0.042"/></geometry></collision>
    <collision><origin xyz="-0.085 0 0.048"/><geometry><box size="0.01 0.17 0.074"/></geometry></collision>
  </link>
  <joint name="handle_mount" type="fixed">
    <parent link="drawer"/><child link="handle"/>
    <origin xyz="-0.15 0 0.05"/>
  </joint>
  <link name="handle">
    <visual><origin xyz="0 0 0"/><geometry><box size="0.02 0.08 0.02"/></geometry><material name="handle"/></visual>
    <visual><origin xyz="0.035 0.03 0"/><geometry><box size="0.05 0.01 0.01"/></geometry><material name="handle"/></visual>
    <visual><origin xyz="0.035 -0.03 0"/><geometry><box size="0.05 0.01 0.01"/></geometry><material name="handle"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.02 0.08 0.02"/></geometry></collision>
    <collision><origin xyz="0.035 0.03 0"/><geometry><box size="0.05 0.01 0.01"/></geometry></collision>
    <collision><origin xyz="0.035 -0.03 0"/><geometry><box size="0.05 0.01 0.01"/></geometry></collision>
  </link>
</robot>
