<?xml version="1.0"?>
<!-- A 15 cm spoon: an 11 cm handle (8 mm thick, so the pads find purchase) and a 4 cm bowl. The link frame sits at the
     handle's middle, x along the spoon, so a grasp across x holds it there. -->
<robot name="spoon">
  <material name="steel"><color rgba="0.78 0.8 0.82 1"/></material>
  <link name="spoon">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.03"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.00006" iyz="0" izz="0.00006"/></inertial>
    <visual><origin xyz="-0.015 0 0"/><geometry><box size="0.11 0.012 0.008"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.055 0 0"/><geometry><cylinder radius="0.02" length="0.008"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="-0.015 0 0"/><geometry><box size="0.11 0.012 0.008"/></geometry></collision>
    <collision><origin xyz="0.055 0 0"/><geometry><cylinder radius="0.02" length="0.008"/></geometry></collision>
  </link>
</robot>
