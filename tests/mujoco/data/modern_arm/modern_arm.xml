<!-- A 3-DoF arm written for the tests in the way today's published arm files are (MuJoCo 3 and
     later; e.g. the KUKA iiwa 14 of MuJoCo Menagerie, which Debian's MuJoCo 2.2.2 refused with
     "XML Error: invalid keyword: 'implicitfast'"): integrator implicitfast, autolimits, nested
     default classes, materials, a mesh directory, visual and collision geoms, sites, a contact
     exclusion, actuatorfrcrange on the joints, position servos written as general actuators with
     an affine bias and a force range, and a keyframe. The numbers are made up; every link has an
     explicit inertial, so the meshes do not enter the dynamics. -->
<mujoco model="modern_arm">
  <compiler angle="radian" meshdir="assets" autolimits="true"/>
  <option integrator="implicitfast" timestep="0.002"/>

  <default>
    <default class="arm">
      <material specular="0.5" shininess="0.25"/>
      <joint axis="0 0 1" damping="0.5" armature="0.1"/>
      <general gaintype="fixed" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
      <default class="visual">
        <geom type="mesh" mesh="link" contype="0" conaffinity="0" group="2" material="gray"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3"/>
      </default>
      <site size="0.001" rgba="1 0 0 1" group="4"/>
    </default>
  </default>

  <asset>
    <material name="gray" rgba="0.4 0.4 0.4 1"/>
    <mesh name="link" file="link.obj"/>
  </asset>

  <worldbody>
    <body name="base" childclass="arm">
      <inertial mass="5" pos="0 0 0.05" diaginertia="0.02 0.02 0.02"/>
      <geom class="visual"/>
      <body name="link1" pos="0 0 0.1">
        <inertial mass="4" pos="0 0 0.15" diaginertia="0.05 0.05 0.01"/>
        <joint name="joint1" axis="0 0 1" range="-2.9 2.9" actuatorfrcrange="-176 176"/>
        <geom class="visual"/>
        <geom class="collision" size="0.05" fromto="0 0 0 0 0 0.3"/>
        <body name="link2" pos="0 0 0.3">
          <inertial mass="3" pos="0 0 0.15" diaginertia="0.03 0.03 0.008"/>
          <joint name="joint2" axis="0 1 0" range="-2.0 2.0" actuatorfrcrange="-176 176"/>
          <geom class="visual"/>
          <geom class="collision" size="0.04" fromto="0 0 0 0 0 0.3"/>
          <body name="link3" pos="0 0 0.3">
            <inertial mass="1.5" pos="0 0 0.08" diaginertia="0.01 0.01 0.004"/>
            <joint name="joint3" axis="0 1 0" range="-2.0 2.0" actuatorfrcrange="-110 110"/>
            <geom class="visual"/>
            <geom class="collision" size="0.03" fromto="0 0 0 0 0 0.15"/>
            <site name="tool" pos="0 0 0.16"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base" body2="link1"/>
  </contact>

  <actuator>
    <general class="arm" name="servo1" joint="joint1" ctrlrange="-2.9 2.9" forcerange="-176 176"/>
    <general class="arm" name="servo2" joint="joint2" ctrlrange="-2.0 2.0" forcerange="-176 176"/>
    <general class="arm" name="servo3" joint="joint3" ctrlrange="-2.0 2.0" forcerange="-110 110"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0.5 -1.0" ctrl="0 0.5 -1.0"/>
  </keyframe>
</mujoco>
