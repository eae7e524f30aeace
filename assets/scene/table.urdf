<?xml version="1.0"?>
<!-- A table top whose upper surface is z = 0 of its link frame. -->
<robot name="table">
  <link name="table_top">
    <visual><origin xyz="0 0 -0.02"/><geometry><box size="1.2 1.2 0.04"/></geometry>
      <material name="wood"><color rgba="0.62 0.48 0.33 1"/></material></visual>
    <collision><origin xyz="0 0 -0.02"/><geometry><box size="1.2 1.2 0.04"/></geometry></collision>
  </link>
</robot>
