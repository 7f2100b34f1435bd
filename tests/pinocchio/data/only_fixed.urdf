<?xml version="1.0"?>
<!-- No moving joint (refused: tests/pinocchio/cross_check_test.cpp). -->
<robot name="only_fixed">
  <link name="base"/>
  <joint name="mount" type="fixed">
    <parent link="base"/>
    <child link="tool"/>
  </joint>
  <link name="tool">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
