<?xml version="1.0"?>
<!-- A black bowl 4.8 cm across and 3 cm high, drawn as a floor and eight wall panels.
     It collides as a solid octagonal prism (meshes/bowl_hull.obj): nothing is put in it,
     and the gripper (7.4 cm open) holds two flat faces firmly where thin panels slip. Two identical bowls make
     LIBERO-Spatial's scene. -->
<robot name="black_bowl">
  <material name="black"><color rgba="0.08 0.08 0.09 1"/></material>
  <link name="bowl">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.05"/><inertia ixx="0.00003" ixy="0" ixz="0" iyy="0.00003" iyz="0" izz="0.00004"/></inertial>
    <visual><origin xyz="0 0 0.003"/><geometry><cylinder radius="0.024" length="0.006"/></geometry><material name="black"/></visual>
    <visual><origin xyz="0.0215 0.0000 0.018" rpy="0 0 0.000000"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="0.0152 0.0152 0.018" rpy="0 0 0.785398"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="0.0000 0.0215 0.018" rpy="0 0 1.570796"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.0152 0.0152 0.018" rpy="0 0 2.356194"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.0215 0.0000 0.018" rpy="0 0 3.141593"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.0152 -0.0152 0.018" rpy="0 0 3.926991"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="-0.0000 -0.0215 0.018" rpy="0 0 4.712389"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <visual><origin xyz="0.0152 -0.0152 0.018" rpy="0 0 5.497787"/><geometry><box size="0.005 0.019 0.024"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="meshes/bowl_hull.obj"/></geometry></collision>
  </link>
</robot>
