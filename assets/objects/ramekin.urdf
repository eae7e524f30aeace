<?xml version="1.0"?>
<!-- A cream ramekin 6 cm across and 3 cm high, a fixture something can stand on. It
     collides as a 16-sided hull (meshes/ramekin_hull.obj): a hull resting on Bullet's
     cylinder keeps rocking. -->
<robot name="ramekin">
  <material name="cream"><color rgba="0.9 0.85 0.7 1"/></material>
  <link name="ramekin">
    <visual><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.03" length="0.03"/></geometry><material name="cream"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="meshes/ramekin_hull.obj"/></geometry></collision>
  </link>
</robot>
