<?xml version="1.0"?>
<!-- An open yellow basket, 20 x 14 cm inside, walls 6 cm high. -->
<robot name="yellow_basket">
  <material name="basket"><color rgba="0.95 0.8 0.15 1"/></material>
  <link name="basket">
    <visual><origin xyz="0 0 0.0025"/><geometry><box size="0.21 0.15 0.005"/></geometry><material name="basket"/></visual>
    <visual><origin xyz="0.1025 0 0.03"/><geometry><box size="0.005 0.15 0.06"/></geometry><material name="basket"/></visual>
    <visual><origin xyz="-0.1025 0 0.03"/><geometry><box size="0.005 0.15 0.06"/></geometry><material name="basket"/></visual>
    <visual><origin xyz="0 0.0725 0.03"/><geometry><box size="0.21 0.005 0.06"/></geometry><material name="basket"/></visual>
    <visual><origin xyz="0 -0.0725 0.03"/><geometry><box size="0.21 0.005 0.06"/></geometry><material name="basket"/></visual>
    <collision><origin xyz="0 0 0.0025"/><geometry><box size="0.21 0.15 0.005"/></geometry></collision>
    <collision><origin xyz="0.1025 0 0.03"/><geometry><box size="0.005 0.15 0.06"/></geometry></collision>
    <collision><origin xyz="-0.1025 0 0.03"/><geometry><box size="0.005 0.15 0.06"/></geometry></collision>
    <collision><origin xyz="0 0.0725 0.03"/><geometry><box size="0.21 0.005 0.06"/></geometry></collision>
    <collision><origin xyz="0 -0.0725 0.03"/><geometry><box size="0.21 0.005 0.06"/></geometry></collision>
  </link>
</robot>
