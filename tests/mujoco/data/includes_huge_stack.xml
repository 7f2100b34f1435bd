<!-- The size that would make mj_makeData allocate 8 GB (nstack = 1e9 numbers) sits in an
     included file: the limits apply to included files too. -->
<mujoco model="includes_huge_stack">
  <include file="huge_stack_size.xml"/>
  <worldbody>
    <body name="link1">
      <joint name="joint1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.25 0 0" mass="2" diaginertia="0.025 0.025 0.05"/>
    </body>
  </worldbody>
</mujoco>
