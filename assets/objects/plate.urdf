<?xml version="1.0"?>
<!-- A plate of 17 cm diameter, 1.2 cm high. -->
<robot name="plate">
  <link name="plate">
    <visual><origin xyz="0 0 0.006"/><geometry><cylinder radius="0.085" length="0.012"/></geometry>
      <material name="porcelain"><color rgba="0.95 0.95 0.93 1"/></material></visual>
    <collision><origin xyz="0 0 0.006"/><geometry><cylinder radius="0.085" length="0.012"/></geometry></collision>
  </link>
</robot>
