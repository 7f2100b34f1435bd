<mujoco>
  <size memory="64G"/>
</mujoco>
