# scenarios/paper-mujoco.yaml on planar3r_servos.xml: the paper's arm with the position
# servos of a published arm file (kp = 3500 on joint 1). By default the MuJoCo plant disables
# them and the run tracks as paper-mujoco.yaml; `integrator.file_actuators: keep` leaves them
# in, with ctrl = 0, and they drag the arm towards q = 0 (tests/scenario, tests/mujoco).
name: paper-servos
duration: 70.0
control_rate: 1000.0
integrator: {method: mujoco, substeps: 1}

robot:
  type: mujoco
  file: planar3r_servos.xml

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
