<?xml version="1.0"?>
<!-- A 3 cm yellow cube of 30 g. -->
<robot name="yellow_block">
  <link name="block">
    <inertial><mass value="0.03"/>
      <inertia ixx="0.0000045" ixy="0" ixz="0" iyy="0.0000045" iyz="0" izz="0.0000045"/></inertial>
    <visual><geometry><box size="0.03 0.03 0.03"/></geometry>
      <material name="yellow"><color rgba="0.95 0.85 0.1 1"/></material></visual>
    <collision><geometry><box size="0.03 0.03 0.03"/></geometry></collision>
  </link>
</robot>
