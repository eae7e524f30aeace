<?xml version="1.0"?>
<!-- A white plate 12 cm across and 1.2 cm high, 200 g (it can be pushed). It collides as a 16-sided hull
     (meshes/small_plate_hull.obj): hull on hull rests still where a hull on Bullet's
     cylinder keeps rocking. -->
<robot name="small_plate">
  <material name="white"><color rgba="0.92 0.92 0.9 1"/></material>
  <link name="plate">
    <inertial><origin xyz="0 0 0.006"/><mass value="0.2"/><inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00036"/></inertial>
    <visual><origin xyz="0 0 0.006"/><geometry><cylinder radius="0.06" length="0.012"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="meshes/small_plate_hull.obj"/></geometry></collision>
  </link>
</robot>
