<?xml version="1.0"?>
<!-- A 3-joint arm whose limits are known by hand (tests/scenario/model_limits_test.cpp):
     j1 revolute in [-1.5, 1.5] rad, 3 rad/s, 40 N m; j2 revolute in [-0.5, 2.5] rad,
     1.5 rad/s, 20 N m; j3 prismatic in [0, 0.3] m, 0.2 m/s, 100 N. What is not a joint's
     <limit> must not be read as one:
     <joint name="j1" type="revolute"><limit lower="-9" upper="9" velocity="99" effort="99"/></joint>
     (in this comment), and the <joint> of the <transmission> below. -->
<robot name="limits_arm">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="3" effort="40"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort='20' velocity='1.5' lower='-0.5' upper='2.5'/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="j3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.2 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" velocity="0.2" effort="100"/>
  </joint>
  <transmission name="t2">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j2">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <limit velocity="77"/>
    </joint>
    <actuator name="m2"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
