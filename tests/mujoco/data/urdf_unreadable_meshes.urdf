<?xml version="1.0"?>
<!-- A URDF whose meshes MuJoCo cannot read (tests/mujoco/urdf_meshes_test.cpp): a package://
     URI, as ROS packages name them, and a COLLADA file; the loader drops them. One hinge about
     z: M = izz + m |com|^2 = 0.05 + 2 * 0.3^2 = 0.23. -->
<robot name="urdf_unreadable_meshes">
  <link name="base">
    <visual><geometry><mesh filename="package://some_description/meshes/base.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://some_description/meshes/base.stl"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="10"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="meshes/arm.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://some_description/meshes/arm.stl"/></geometry></collision>
    <collision><geometry><box size="0.6 0.05 0.05"/></geometry></collision>
  </link>
</robot>
