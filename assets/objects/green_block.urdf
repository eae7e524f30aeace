<?xml version="1.0"?>
<!-- A 3 cm green cube of 30 g (wood-like density). -->
<robot name="green_block">
  <link name="block">
    <inertial><origin xyz="0 0 0"/><mass value="0.03"/>
      <inertia ixx="0.0000045" ixy="0" ixz="0" iyy="0.0000045" iyz="0" izz="0.0000045"/></inertial>
    <visual><geometry><box size="0.03 0.03 0.03"/></geometry>
      <material name="green"><color rgba="0.1 0.7 0.2 1"/></material></visual>
    <collision><geometry><box size="0.03 0.03 0.03"/></geometry></collision>
  </link>
</robot>
