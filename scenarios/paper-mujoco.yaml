# The paper's scenario (scenarios/paper.yaml) on a MuJoCo plant (issue 6): the paper's arm
# in MJCF (models/planar3r_paper.xml) stepped by mj_step (RK4 from the file), the torque
# through qfrc_applied, the disturbance held over each 1 ms step. With
# `--set 'integrator={method: rk4}'` the simulator's RK4 integrates the same MuJoCo dynamics
# and the run equals paper.yaml to rounding. Keys: docs/scenario.md.
name: paper-mujoco
duration: 70.0
control_rate: 1000.0
integrator: {method: mujoco, substeps: 1}

robot:
  type: mujoco
  file: ../models/planar3r_paper.xml

# The authors' crude model: M^ = diag(0.8, 0.5, 0.35), with the bias of the plant (MuJoCo).
controller_model:
  type: constant_inertia
  inertia: [0.8, 0.5, 0.35]

initial_state: {q: [0, 0, 0], q_dot: [0, 0, 0]}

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

constraints:
  - {w: [1, 1, 1], b: -3, tolerance: 0.1}
  - {w: [-1, -1, -1], b: -3, tolerance: 0.1}

safety:
  method: reference_shaping

disturbance:
  sines:
    - {amplitude: [0.3, 0.2, 0.1], omega: [2, 4, 3]}
