<?xml version="1.0" encoding="utf-8"?>
<!--
  planar3r_paper.xml - the paper's planar 3R arm (horizontal plane) for MuJoCo (written for 2.2.2).
  Written for safetwist (issue 6). See models/README.md.

  Target: the paper's lumped inertial parameters and friction, as used by
  safetwist::model::Planar3rLumped (include/safetwist/model/planar3r_lumped.hpp):
    th = (th1..th6) = (1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047) [kg m^2]
    f_v = 2.6e-4 N m s/rad on every joint (viscous friction -> joint damping here).

  Physical parameters: the output of
    safetwist::model::planarArmFromLumped(Planar3rLumped::kPaperTheta,
                                          Planar3rLumped::paperViscousFriction())
  with its default LumpedToPhysicalChoices (m = (2, 1, 0.5) kg, l2 = 0.3 m,
  lc1 = 0.5 l1, l3 = 0.4 m), computed by a small program linked against
  build/libsafetwist_model.a and printed with 17 significant digits (%.17g), i.e.
    l1  = l2 th6 / th5                     = 0.43221787112851545 m
    lc3 = th5 / (m3 l2)                    = 0.18726666666666666 m
    I3  = th3 - m3 lc3^2                   = 0.16126559777777777 kg m^2
    lc2 = (th4 - m3 l1 l2) / (m2 l1)       = 0.25303747631990775 m
    I2  = th2 - I3 - m2 lc2^2 - m3 (l2^2 + lc3^2)            = 0.15197203557765215 kg m^2
    lc1 = 0.5 l1                           = 0.21610893556425773 m
    I1  = th1 - I2 - I3 - m1 lc1^2 - m2 (l1^2 + lc2^2)
              - m3 (l1^2 + l2^2 + lc3^2)   = 0.22907542375426806 kg m^2
  Forward check (lumpedFromPlanarArm / models/check_models.py): these numbers give back
    th1..th6 with |error| <= 3e-17 (well below 1e-9).

  Frames (PlanarArm conventions, include/safetwist/model/planar_arm.hpp):
    - the arm moves in the world x-y plane; every joint is a hinge about +z;
    - q_i is relative (angle of link i from link i-1); at q = 0 every link points along +x;
    - body link<i> has its origin at joint i and its x axis along link i;
      joint i+1 sits at (l_i, 0, 0) in link<i>; the COM at (lc_i, 0, 0).
  Inertia: diaginertia = (ixx, iyy, izz) about the COM; izz = I_i (the only entry the
    planar dynamics sees: the angular velocity is always along z, a principal axis).
    ixx = 1e-3 kg m^2 (small, positive) and iyy = izz: MuJoCo requires the triangle
    inequalities ixx + iyy >= izz etc., which small ixx AND small iyy would violate; these
    values (a link elongated along its x axis) satisfy them and do not enter M(q) or C(q,v).
  Gravity: 0. The arm is horizontal, so gravity (along -z) would do no work on z hinges;
    it is set to zero so that qfrc_bias is C(q,v) v exactly, without round-off from it.
  Damping: joint damping = f_v = 2.6e-4 N m s/rad (MuJoCo puts it in qfrc_passive, not in
    qfrc_bias). Armature 0, frictionloss 0, no joint limits, no contacts.
  Actuation: one <motor> per joint, gear 1, no ctrlrange: ctrl_i is the joint torque
    tau_i [N m]; alternatively write the torque to qfrc_applied and leave ctrl = 0.
-->
<mujoco model="planar3r_paper">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>

  <option timestep="0.001" integrator="RK4" gravity="0 0 0">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" limited="false" damping="2.6e-4" armature="0"
           frictionloss="0"/>
    <geom type="capsule" size="0.02" contype="0" conaffinity="0" group="1"/>
    <motor gear="1" ctrllimited="false" forcelimited="false"/>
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

  <actuator>
    <motor name="motor1" joint="joint1"/>
    <motor name="motor2" joint="joint2"/>
    <motor name="motor3" joint="joint3"/>
  </actuator>
</mujoco>
