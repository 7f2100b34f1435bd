<?xml version="1.0" encoding="utf-8"?>
<!--
  planar3r_servos.xml - the paper's arm (models/planar3r_paper.xml: the same bodies, joints,
  inertias and damping) with position servos in place of its three motors, as published arm
  files carry them. A test fixture (tests/scenario, tests/mujoco): with
  `integrator: {method: mujoco}` the plant disables these actuators by default and the arm
  tracks as the plain one; `file_actuators: keep` leaves them in, with ctrl = 0, and they
  drag the arm towards q = 0. Their bias terms (-kp q - kv q') must not reach MujocoModel's
  dynamics either.
-->
<mujoco model="planar3r_servos">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>

  <option timestep="0.001" integrator="RK4" gravity="0 0 0">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" limited="false" damping="2.6e-4" armature="0"
           frictionloss="0"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" group="1"/>
  </default>

  <custom>
    <!-- The lumped parameters this file reproduces, and the friction (for tests). -->
    <numeric name="lumped_theta" data="1.0425 0.4398 0.1788 0.1742 0.02809 0.04047"/>
    <numeric name="viscous_friction" data="2.6e-4 2.6e-4 2.6e-4"/>
  </custom>

  <worldbody>
    <body name="link1" pos="0 0 0">
      <!-- m1 = 2 kg (choice), lc1 = 0.5 l1, I1 from th1 -->
      <inertial pos="0.21610893556425773 0 0" mass="2"
                diaginertia="1e-3 0.22907542375426806 0.22907542375426806"/>
      <joint name="joint1"/>
      <geom name="link1" fromto="0 0 0 0.43221787112851545 0 0" rgba="0.8 0.3 0.3 1"/>

      <!-- joint 2 at l1 = l2 th6 / th5 -->
      <body name="link2" pos="0.43221787112851545 0 0">
        <!-- m2 = 1 kg (choice), lc2 from th4, I2 from th2 -->
        <inertial pos="0.25303747631990775 0 0" mass="1"
                  diaginertia="1e-3 0.15197203557765215 0.15197203557765215"/>
        <joint name="joint2"/>
        <geom name="link2" fromto="0 0 0 0.3 0 0" rgba="0.3 0.8 0.3 1"/>

        <!-- joint 3 at l2 = 0.3 m (choice) -->
        <body name="link3" pos="0.3 0 0">
          <!-- m3 = 0.5 kg (choice), lc3 from th5, I3 from th3 -->
          <inertial pos="0.18726666666666666 0 0" mass="0.5"
                    diaginertia="1e-3 0.16126559777777777 0.16126559777777777"/>
          <joint name="joint3"/>
          <geom name="link3" fromto="0 0 0 0.4 0 0" rgba="0.3 0.3 0.8 1"/>
          <!-- tool tip at l3 = 0.4 m (choice; does not enter th) -->
          <site name="tip" pos="0.4 0 0" size="0.01"/>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Servos as published arm files carry them (position control, ctrl = the target angle):
       joint 1 in the form MuJoCo Menagerie's arms use (a general actuator with an affine
       bias: force = kp ctrl - kp q - kv q', clamped to forcerange), kp = 3500 as on its UR5e;
       joints 2 and 3 as <position> servos, softer for their lighter links. With ctrl = 0
       they pull the arm towards q = 0. -->
  <actuator>
    <general name="shoulder" joint="joint1" gaintype="fixed" biastype="affine"
             gainprm="3500" biasprm="0 -3500 -350" forcelimited="true" forcerange="-150 150"/>
    <position name="elbow" joint="joint2" kp="800" kv="40" forcelimited="true"
              forcerange="-60 60"/>
    <position name="wrist" joint="joint3" kp="300" kv="10" forcelimited="true"
              forcerange="-28 28"/>
  </actuator>
</mujoco>
