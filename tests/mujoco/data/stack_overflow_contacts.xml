<!-- A planar 3R arm (hinges about z) whose first link carries 30 small spheres along x, and a
     wall. MuJoCo's memory (arena and stack, <size memory>) is made small: enough for the free arm,
     not for the constraint solver once the spheres touch the wall: mj_step then reports
     'mj_stackAlloc: out of memory, stack overflow at PrimalAllocate' through mju_error. (MuJoCo 4.1
     fits fewer contacts into a smaller arena and warns instead; 29600 bytes lie in the band,
     28800 to 30400, where the contacts fit and the solver's stack does not.) -->
<mujoco model="stack_overflow_contacts">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 0" timestep="0.001"/>
  <size memory="29600"/>
  <worldbody>
    <!-- the half-space y > 0.1: no contact at q = 0 (where MuJoCo's compiler evaluates the
         model), 30 sphere contacts when joint1 is turned to about 1 rad -->
    <geom name="wall" type="plane" pos="0 0.1 0" zaxis="0 -1 0" size="2 2 0.1"/>
    <body name="link1" pos="0 0 0">
      <joint name="joint1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.25 0 0" mass="2" diaginertia="0.025 0.025 0.05"/>
      <geom type="sphere" pos="0.050 0 0" size="0.01"/>
      <geom type="sphere" pos="0.065 0 0" size="0.01"/>
      <geom type="sphere" pos="0.080 0 0" size="0.01"/>
      <geom type="sphere" pos="0.095 0 0" size="0.01"/>
      <geom type="sphere" pos="0.110 0 0" size="0.01"/>
      <geom type="sphere" pos="0.125 0 0" size="0.01"/>
      <geom type="sphere" pos="0.140 0 0" size="0.01"/>
      <geom type="sphere" pos="0.155 0 0" size="0.01"/>
      <geom type="sphere" pos="0.170 0 0" size="0.01"/>
      <geom type="sphere" pos="0.185 0 0" size="0.01"/>
      <geom type="sphere" pos="0.200 0 0" size="0.01"/>
      <geom type="sphere" pos="0.215 0 0" size="0.01"/>
      <geom type="sphere" pos="0.230 0 0" size="0.01"/>
      <geom type="sphere" pos="0.245 0 0" size="0.01"/>
      <geom type="sphere" pos="0.260 0 0" size="0.01"/>
      <geom type="sphere" pos="0.275 0 0" size="0.01"/>
      <geom type="sphere" pos="0.290 0 0" size="0.01"/>
      <geom type="sphere" pos="0.305 0 0" size="0.01"/>
      <geom type="sphere" pos="0.320 0 0" size="0.01"/>
      <geom type="sphere" pos="0.335 0 0" size="0.01"/>
      <geom type="sphere" pos="0.350 0 0" size="0.01"/>
      <geom type="sphere" pos="0.365 0 0" size="0.01"/>
      <geom type="sphere" pos="0.380 0 0" size="0.01"/>
      <geom type="sphere" pos="0.395 0 0" size="0.01"/>
      <geom type="sphere" pos="0.410 0 0" size="0.01"/>
      <geom type="sphere" pos="0.425 0 0" size="0.01"/>
      <geom type="sphere" pos="0.440 0 0" size="0.01"/>
      <geom type="sphere" pos="0.455 0 0" size="0.01"/>
      <geom type="sphere" pos="0.470 0 0" size="0.01"/>
      <geom type="sphere" pos="0.485 0 0" size="0.01"/>
      <body name="link2" pos="0.5 0 0">
        <joint name="joint2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.2 0 0" mass="1.2" diaginertia="0.01 0.01 0.02"/>
        <body name="link3" pos="0.4 0 0">
          <joint name="joint3" type="hinge" axis="0 0 1"/>
          <inertial pos="0.15 0 0" mass="0.6" diaginertia="0.005 0.005 0.01"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
