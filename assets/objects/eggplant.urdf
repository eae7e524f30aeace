<?xml version="1.0"?>
<!-- A 14 cm eggplant, 4 cm thick: a cylinder with rounded ends. Frame at its middle. -->
<robot name="eggplant">
  <material name="purple"><color rgba="0.32 0.1 0.38 1"/></material>
  <material name="stem"><color rgba="0.25 0.45 0.15 1"/></material>
  <link name="eggplant">
    <inertial><mass value="0.08"/>
      <inertia ixx="0.000016" ixy="0" ixz="0" iyy="0.00012" iyz="0" izz="0.00012"/></inertial>
    <visual><origin rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.1"/></geometry><material name="purple"/></visual>
    <visual><origin xyz="0.05 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="purple"/></visual>
    <visual><origin xyz="-0.05 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="purple"/></visual>
    <visual><origin xyz="-0.072 0 0"/><geometry><box size="0.012 0.012 0.012"/></geometry><material name="stem"/></visual>
    <collision><origin rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.1"/></geometry></collision>
    <collision><origin xyz="0.05 0 0"/><geometry><sphere radius="0.02"/></geometry></collision>
    <collision><origin xyz="-0.05 0 0"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
</robot>
