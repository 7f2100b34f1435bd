<?xml version="1.0" encoding="utf-8"?>
<!--
  panda.xml - Franka Emika Panda (7-DoF arm, no hand) for MuJoCo (written for 2.2.2).
  Written for safetwist (issue 6); models/panda.urdf describes the same robot
  (same frames, kinematics, inertials and limits). See models/README.md.

  KINEMATICS: Franka's published modified (Craig) Denavit-Hartenberg parameters
  (Franka Control Interface documentation, "Robot and interface specifications",
  Denavit-Hartenberg parameters table), frame i-1 -> frame i:
      T_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(q_i) TransZ(d_i)
      joint   a_{i-1} [m]  d_i [m]  alpha_{i-1} [rad]
        1       0          0.333      0
        2       0          0          -pi/2
        3       0          0.316      pi/2
        4       0.0825     0          pi/2
        5      -0.0825     0.384      -pi/2
        6       0          0          pi/2
        7       0.088      0          pi/2
      flange    0          0.107      0        (fixed)
  So body link<i> sits in link<i-1> at pos = (a, -d sin(alpha), d cos(alpha)) with
  orientation RotX(alpha) (quat "1 -1 0 0" = RotX(-pi/2), "1 1 0 0" = RotX(+pi/2);
  MuJoCo normalises quaternions), and joint i turns it about its own z axis.
  Body frames = Franka's link frames = the frames of franka_description.

  INERTIALS (links 1-7): identified by C. Gaz, M. Cognetti, A. Oliva, P. Robuffo
  Giordano, A. De Luca, "Dynamic Identification of the Franka Emika Panda Robot With
  Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 4(4),
  pp. 4147-4154, 2019, doi:10.1109/LRA.2019.2931248; values as listed in Tables VIII-IX
  of its supplementary material and in the authors' repository
  github.com/marcocognetti/FrankaEmikaPandaDynModel (matlab/ConvertDynPars2VREP/
  DynPars2VREP.m). Per link: mass [kg], centre of mass in the link frame [m], and the
  inertia tensor about the centre of mass in axes parallel to the link frame [kg m^2].
  Each tensor is written here in principal axes (quat + diaginertia, computed with numpy's
  eigh, 17 significant digits; R diag R^T reproduces the published tensor to ~1e-15
  relative, models/check_models.py) and the published tensor is kept in a comment
  (order Ixx Iyy Izz Ixy Ixz Iyz). Reason: MuJoCo 2.2.2 diagonalises a fullinertia with
  an iterative eigen-solver that reconstructs the tensor only to ~1e-7 relative per
  entry (M(q) off by ~2e-8 relative; MuJoCo 4.1 does it to rounding); principal axes
  given here are used as they are.
  panda.urdf keeps the published tensors verbatim.
  Link 1's COM z is 0: the component along joint 1's (vertical, fixed) axis cannot be
  identified and has no effect on the dynamics (franka_description uses -0.04762).
  The base link0 is fixed and has no inertial (it does not enter the dynamics).

  LIMITS (Franka datasheet / FCI "Limits for Panda"): joint position ranges on the joints;
  torque limits as the motors' ctrlrange; velocity limits have no MJCF field and are
  given in <custom> numeric "velocity_limit" (and torque again in "torque_limit").

  Not modelled: joint friction (Gaz et al. identify a sigmoidal friction model,
  tau_f = phi1/(1+exp(-phi2 (dq+phi3))) - phi1/(1+exp(-phi2 phi3)), not expressible as
  MuJoCo damping/frictionloss: damping = frictionloss = 0 here), rotor inertia
  (armature = 0), the hand/gripper, collision geometry. Visual geoms are simple capsules
  and spheres with contype = conaffinity = 0 and no mass (inertiafromgeom="false").
  Gravity along -z (the base is upright).
-->
<mujoco model="panda">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>

  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>

  <default>
    <joint type="hinge" axis="0 0 1" limited="true" damping="0" armature="0"
           frictionloss="0"/>
    <geom type="capsule" size="0.04" contype="0" conaffinity="0" group="1"
          rgba="0.9 0.9 0.9 1"/>
    <motor gear="1" ctrllimited="true" forcelimited="false"/>
  </default>

  <custom>
    <numeric name="velocity_limit" data="2.175 2.175 2.175 2.175 2.61 2.61 2.61"/>
    <numeric name="torque_limit" data="87 87 87 87 12 12 12"/>
  </custom>

  <worldbody>
    <body name="panda_link0" pos="0 0 0">
      <geom name="link0_visual" fromto="0 0 0 0 0 0.283" size="0.06"/>

      <!-- joint 1: a0 = 0, d1 = 0.333, alpha0 = 0 -->
      <body name="panda_link1" pos="0 0 0.333">
        <inertial mass="4.970684" pos="3.875e-03 2.081e-03 0"
                  quat="0.50121769234226765 -0.49386953843305775 -0.49224657463339216 -0.51241293275316802"
                  diaginertia="0.0085245562775430137 0.70343542923385627 0.70713701448860067"/>
        <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 7.0337e-01 7.0661e-01 9.1170e-03 -1.3900e-04 6.7720e-03 1.9169e-02 -->
        <joint name="panda_joint1" range="-2.8973 2.8973"/>
        <geom name="link1_visual" type="sphere" size="0.06"/>

        <!-- joint 2: a1 = 0, d2 = 0, alpha1 = -pi/2 -->
        <body name="panda_link2" pos="0 0 0" quat="1 -1 0 0">
          <inertial mass="0.646926" pos="-3.141e-03 -2.872e-02 3.495e-03"
                    quat="-0.20580509425502821 0.95345790472118985 0.032029992774809758 -0.21802836206834011"
                    diaginertia="0.0027342504979895161 0.028300106936833859 0.031032642565176634"/>
          <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 7.9620e-03 2.8110e-02 2.5995e-02 -3.9250e-03 1.0254e-02 7.0400e-04 -->
          <joint name="panda_joint2" range="-1.7628 1.7628"/>
          <geom name="link2_visual" fromto="0 0 0 0 -0.316 0"/>

          <!-- joint 3: a2 = 0, d3 = 0.316, alpha2 = pi/2 -->
          <body name="panda_link3" pos="0 -0.316 0" quat="1 1 0 0">
            <inertial mass="3.228604" pos="2.7518e-02 3.9252e-02 -6.6502e-02"
                      quat="0.50337486044499313 0.29041981889885593 0.49378178099675357 -0.64687682863000551"
                      diaginertia="0.0012463544407238334 0.041479257270665593 0.041501388288610566"/>
            <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 3.7242e-02 3.6155e-02 1.0830e-02 -4.7610e-03 -1.1396e-02 -1.2805e-02 -->
            <joint name="panda_joint3" range="-2.8973 2.8973"/>
            <geom name="link3_visual" fromto="0 0 0 0.0825 0 0"/>

            <!-- joint 4: a3 = 0.0825, d4 = 0, alpha3 = pi/2 -->
            <body name="panda_link4" pos="0.0825 0 0" quat="1 1 0 0">
              <inertial mass="3.587895" pos="-5.317e-02 1.04419e-01 2.7454e-02"
                        quat="0.0040275810074820563 0.52805582516622596 0.75330864432325484 -0.39200371233842191"
                        diaginertia="0.010620083333833179 0.028148276242039763 0.034959640424127039"/>
              <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 2.5853e-02 1.9552e-02 2.8323e-02 7.7960e-03 -1.3320e-03 8.6410e-03 -->
              <joint name="panda_joint4" range="-3.0718 -0.0698"/>
              <geom name="link4_visual_a" fromto="0 0 0 -0.0825 0 0"/>
              <geom name="link4_visual_b" fromto="-0.0825 0 0 -0.0825 0.384 0"/>

              <!-- joint 5: a4 = -0.0825, d5 = 0.384, alpha4 = -pi/2 -->
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <inertial mass="1.225946" pos="-1.1953e-02 4.1065e-02 -3.8437e-02"
                          quat="0.10835180238847324 0.74899007921421368 -0.091104973424404392 0.6472817253524108"
                          diaginertia="0.0080343704726079865 0.028853091260661556 0.036762538266730434"/>
                <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 3.5549e-02 2.9474e-02 8.6270e-03 -2.1170e-03 -4.0370e-03 2.2900e-04 -->
                <joint name="panda_joint5" range="-2.8973 2.8973"/>
                <geom name="link5_visual" type="sphere" size="0.05"/>

                <!-- joint 6: a5 = 0, d6 = 0, alpha5 = pi/2 -->
                <body name="panda_link6" pos="0 0 0" quat="1 1 0 0">
                  <inertial mass="1.666555" pos="6.0149e-02 -1.4117e-02 -1.0517e-02"
                            quat="0.98386767765031324 -0.091781101746886862 -0.14478662523995428 -0.051161072982611147"
                            diaginertia="0.0015978650692349981 0.0043103737041972458 0.0058427612265677551"/>
                  <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 1.9640e-03 4.3540e-03 5.4330e-03 1.0900e-04 -1.1580e-03 3.4100e-04 -->
                  <joint name="panda_joint6" range="-0.0175 3.7525"/>
                  <geom name="link6_visual" fromto="0 0 0 0.088 0 0" size="0.035"/>

                  <!-- joint 7: a6 = 0.088, d7 = 0, alpha6 = pi/2 -->
                  <body name="panda_link7" pos="0.088 0 0" quat="1 1 0 0">
                    <inertial mass="7.35522e-01" pos="1.0517e-02 -4.252e-03 6.1597e-02"
                              quat="0.091860790197955969 0.75398657508423572 0.015908110650689766 0.6502405492065817"
                              diaginertia="0.00451802998091931 0.010105477144356218 0.012734492874724472"/>
                    <!-- published tensor (Ixx Iyy Izz Ixy Ixz Iyz): 1.2516e-02 1.0027e-02 4.8150e-03 -4.2800e-04 -1.1960e-03 -7.4100e-04 -->
                    <joint name="panda_joint7" range="-2.8973 2.8973"/>
                    <geom name="link7_visual" fromto="0 0 0 0 0 0.107" size="0.03"/>
                    <!-- flange (franka_description's panda_link8): d_flange = 0.107 along z7 -->
                    <site name="flange" pos="0 0 0.107" size="0.01"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- ctrl_i = joint torque [N m], limited to the Panda's torque limits. -->
    <motor name="motor1" joint="panda_joint1" ctrlrange="-87 87"/>
    <motor name="motor2" joint="panda_joint2" ctrlrange="-87 87"/>
    <motor name="motor3" joint="panda_joint3" ctrlrange="-87 87"/>
    <motor name="motor4" joint="panda_joint4" ctrlrange="-87 87"/>
    <motor name="motor5" joint="panda_joint5" ctrlrange="-12 12"/>
    <motor name="motor6" joint="panda_joint6" ctrlrange="-12 12"/>
    <motor name="motor7" joint="panda_joint7" ctrlrange="-12 12"/>
  </actuator>
</mujoco>
