<?xml version="1.0"?>
<!-- A test arm for the Pinocchio backend (tests/pinocchio): a prismatic, a revolute and a
     continuous joint, each with <dynamics damping> (and friction, which neither backend
     models), unaligned axes, rotated inertial frames with products of inertia, a link with
     mass attached by a fixed joint (merged into link3) and a massless tool frame (a site). -->
<robot name="damped_arm">
  <link name="base"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.4" velocity="1.5" effort="200"/>
    <dynamics damping="2.0" friction="0.3"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.02 -0.01 0.05" rpy="0.1 0.2 -0.3"/>
      <mass value="3.0"/>
      <inertia ixx="0.03" iyy="0.04" izz="0.05" ixy="0.002" ixz="-0.001" iyz="0.003"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="carriage"/>
    <child link="upper_arm"/>
    <origin xyz="0 0.05 0.1" rpy="0.4 -0.2 0.1"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.0" upper="1.5" velocity="3.0" effort="40"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.15 0 0.01" rpy="0 0.3 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" iyy="0.02" izz="0.021" ixy="0.0005" ixz="0" iyz="-0.0004"/>
    </inertial>
  </link>
  <joint name="wrist" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0 0 0.5"/>
    <axis xyz="1 0 0"/>
    <limit velocity="4.0" effort="5"/>
    <dynamics damping="0.1" friction="0.05"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.1 0.01 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" iyy="0.006" izz="0.0065" ixy="0" ixz="0.0002" iyz="0"/>
    </inertial>
  </link>
  <joint name="hand_mount" type="fixed">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.2 0 0" rpy="0.2 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.03 0 0.01" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0003" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/>
    <child link="tcp"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
