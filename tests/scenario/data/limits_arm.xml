<!-- A 3-joint arm whose limits are known by hand (tests/scenario/model_limits_test.cpp):
     j1 a hinge in [-1, 2] rad with |tau| <= 30 N m; j2 a slide in [0, 0.4] m whose
     actuator force range [-100, 80] N is not symmetric (|tau| <= 80 is what holds on both
     sides); j3 a hinge without limits. A position servo on j1, a velocity servo on j2, a
     motor on j3 and a site at the tip. -->
<mujoco model="limits_arm">
  <compiler angle="radian"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="link1" pos="0 0 0.1">
      <joint name="j1" type="hinge" axis="0 0 1" range="-1 2" actuatorfrcrange="-30 30"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="2"/>
      <body name="link2" pos="0.3 0 0">
        <joint name="j2" type="slide" axis="1 0 0" range="0 0.4" actuatorfrcrange="-100 80"/>
        <geom type="box" size="0.05 0.03 0.03" mass="1.5"/>
        <body name="link3" pos="0.1 0 0">
          <joint name="j3" type="hinge" axis="0 1 0"/>
          <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02" mass="0.5"/>
          <site name="tip" pos="0.2 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="servo1" joint="j1" kp="500" kv="10"/>
    <velocity name="damper2" joint="j2" kv="20"/>
    <motor name="motor3" joint="j3" gear="1"/>
  </actuator>
</mujoco>
