<mujoco>
  <size nstack="1000000000"/>
</mujoco>
