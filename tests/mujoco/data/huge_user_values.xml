<!-- nuser_jnt = 1e8 user values per joint: MuJoCo 2.2.2 would allocate 2.4 GB for the three
     joints of this arm at load; safetwist refuses the size before MuJoCo reads the file. -->
<mujoco model="huge_user_values">
  <compiler angle="radian" inertiafromgeom="false"/>
  <size nuser_jnt="100000000"/>
  <worldbody>
    <body name="link1">
      <joint name="joint1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.25 0 0" mass="2" diaginertia="0.025 0.025 0.05"/>
    </body>
  </worldbody>
</mujoco>
