# The arm of contact_full.xml stepped by MuJoCo, started with joint1 at 1 rad,
# where its spheres are in the wall (tests/mujoco/engine_cli_test.sh).
name: contact_full
duration: 0.05
control_rate: 1000.0
integrator: {method: mujoco, substeps: 1}
robot:
  type: mujoco
  file: contact_full.xml
controller_model:
  type: constant_inertia
  inertia: [0.8, 0.5, 0.35]
initial_state: {q: [1, 0, 0], q_dot: [0, 0, 0]}
trajectory:
  type: paper
  amplitude: [1.5, 0.6, 0.9]
  start: 3.0
  omega: 0.39269908169872414
controller:
  type: adaptive_super_twisting
  c: 50
  alpha: 2
  rho: 50
  kappa: 0.01
  sigma0: 0.2
  gamma0: 0
