<!-- planar3r_passive.xml with its damping (0.3, 0.2, 0.1 N m s/rad) and armature (0.05, 0.03, 0.01 kg m^2) declared on position servos instead of the joints, as MuJoCo 4 allows (an actuator's armature and damping, times its gear squared, are the joint's): the dynamics are planar3r_passive's, and the servos' forces (kp (ctrl - q) - kv q') are not part of them. Gears 1, 2 and 0.5 (armature and damping given divided by gear^2). -->
<mujoco model="planar3r_actuator_passive">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 -9.81 0" timestep="0.001"/>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="joint1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.25 0 0" mass="2" diaginertia="0.025 0.025 0.05"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.02" contype="0" conaffinity="0"/>
      <body name="link2" pos="0.5 0 0">
        <joint name="joint2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.2 0 0" mass="1.2" diaginertia="0.01 0.01 0.02"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.02" contype="0" conaffinity="0"/>
        <body name="link3" pos="0.4 0 0">
          <joint name="joint3" type="hinge" axis="0 0 1"/>
          <inertial pos="0.15 0 0" mass="0.6" diaginertia="0.005 0.005 0.01"/>
          <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" contype="0" conaffinity="0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="servo1" joint="joint1" kp="500" kv="20" armature="0.05" damping="0.3"/>
    <position name="servo2" joint="joint2" gear="2" kp="100" kv="5" armature="0.0075"
              damping="0.05"/>
    <position joint="joint3" gear="0.5" kp="50" kv="2" armature="0.04" damping="0.4"/>
  </actuator>
</mujoco>
