# A wall in front of the arm (issue 5, the paper's Problem 2 with a nonlinear constraint):
# a 3-link planar arm in a horizontal plane whose desired trajectory (the paper's, q0 =
# [1.5, 0.6, 0.9]) swings the tip to y = 1.1 m; a wall at y = 0.8 m must not be crossed. The
# tip constraint n^T p(q) <= d is nonlinear in q; reference_governor keeps it (the other
# safety stages take linear joint constraints only). Keys: docs/scenario.md.
name: planar-wall
duration: 70.0
control_rate: 1000.0
integrator: {method: rk4, substeps: 1}

robot:
  type: planar_arm
  masses: [2.0, 1.2, 0.6]          # kg
  lengths: [0.5, 0.4, 0.3]         # m
  com_distances: [0.25, 0.2, 0.15]
  inertias: [0.05, 0.02, 0.01]     # kg m^2 about the centre of mass
  viscous_friction: 0.01

# The controller's model: every mass and inertia 20 % low.
controller_model: {type: robot, inertia_scale: 0.8}

initial_state: {q: [0, 0, 0], q_dot: [0, 0, 0]}

trajectory:
  type: paper
  amplitude: [1.5, 0.6, 0.9]
  start: 3.0
  omega: 0.39269908169872414

# The paper's law with the gamma >= 0 guard. alpha = 10 instead of the paper's 2: this arm
# is heavier than the paper's, and with alpha = 2 it tracks to 0.09 rad rms and its tip
# crosses the wall by 7 mm despite the 2 cm margin (`--set controller.alpha=2`).
controller:
  type: adaptive_super_twisting
  c: 50
  alpha: 10
  rho: 50
  kappa: 0.01
  sigma0: 0.2
  gamma_min: 0

# The tip's y <= 0.8 m (normal (0, 1), offset 0.8), 2 cm margin for the safety stage; the
# link lengths come from the robot.
workspace:
  - {normal: [0, 1], offset: 0.8, tolerance: 0.02}

safety:
  method: reference_governor

disturbance:
  sines:
    - {amplitude: [0.3, 0.2, 0.1], omega: [2, 4, 3]}
