<?xml version="1.0"?>
<!-- A folded kitchen towel, 14 x 14 cm, 4 mm thick, lying flat. -->
<robot name="towel">
  <link name="towel">
    <visual><origin xyz="0 0 0.002"/><geometry><box size="0.14 0.14 0.004"/></geometry>
      <material name="towel_blue"><color rgba="0.25 0.45 0.75 1"/></material></visual>
    <collision><origin xyz="0 0 0.002"/><geometry><box size="0.14 0.14 0.004"/></geometry></collision>
  </link>
</robot>
