<!-- An MJCF file whose mesh file is missing: refused as before (tests/mujoco/urdf_meshes_test.cpp);
     only a URDF loses the meshes MuJoCo cannot read. -->
<mujoco model="mjcf_missing_mesh">
  <asset><mesh name="arm" file="no_such_mesh.stl"/></asset>
  <worldbody>
    <body name="arm">
      <joint name="hinge" type="hinge" axis="0 0 1"/>
      <geom type="mesh" mesh="arm"/>
      <inertial pos="0.3 0 0" mass="2" diaginertia="0.01 0.05 0.05"/>
    </body>
  </worldbody>
</mujoco>
