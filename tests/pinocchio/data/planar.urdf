<?xml version="1.0"?>
<!-- A planar base (refused: tests/pinocchio/cross_check_test.cpp). -->
<robot name="planar">
  <link name="world"/>
  <joint name="table" type="planar">
    <axis xyz="0 0 1"/>
    <parent link="world"/>
    <child link="base"/>
  </joint>
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
