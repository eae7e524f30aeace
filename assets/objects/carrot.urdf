<?xml version="1.0"?>
<!-- A 12 cm carrot tapering from 3.2 cm to 1.8 cm, with a leafy top. Frame at its
     thick third, x towards the tip. -->
<robot name="carrot">
  <material name="orange"><color rgba="0.95 0.45 0.08 1"/></material>
  <material name="leaf"><color rgba="0.2 0.55 0.15 1"/></material>
  <link name="carrot">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.05"/>
      <inertia ixx="0.000005" ixy="0" ixz="0" iyy="0.00006" iyz="0" izz="0.00006"/></inertial>
    <visual><origin xyz="-0.02 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.016" length="0.04"/></geometry><material name="orange"/></visual>
    <visual><origin xyz="0.02 0 -0.003" rpy="0 1.5708 0"/><geometry><cylinder radius="0.013" length="0.04"/></geometry><material name="orange"/></visual>
    <visual><origin xyz="0.055 0 -0.007" rpy="0 1.5708 0"/><geometry><cylinder radius="0.009" length="0.03"/></geometry><material name="orange"/></visual>
    <visual><origin xyz="-0.048 0 0"/><geometry><box size="0.016 0.02 0.02"/></geometry><material name="leaf"/></visual>
    <collision><origin xyz="-0.02 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.016" length="0.04"/></geometry></collision>
    <collision><origin xyz="0.02 0 -0.003" rpy="0 1.5708 0"/><geometry><cylinder radius="0.013" length="0.04"/></geometry></collision>
    <collision><origin xyz="0.055 0 -0.007" rpy="0 1.5708 0"/><geometry><cylinder radius="0.009" length="0.03"/></geometry></collision>
  </link>
</robot>
