# A 7-DoF Franka Panda at 1 kHz (issue 6): its joint position limits written as linear
# constraints, plus a coupled one (q2 + q4 <= -2, the paper's kind), with a desired
# trajectory that violates both joint 7's upper limit (it reaches 3.3 rad) and the coupled
# constraint (q2 + q4 reaches -0.9). Dynamics from models/panda.xml (Gaz et al. inertials)
# through MuJoCo, integrated by the simulator's RK4; the controller's model is the same file
# (exact, including gravity). Keys: docs/scenario.md.
name: panda-limits
duration: 20.0
control_rate: 1000.0
integrator: {method: rk4, substeps: 1}

robot: {type: mujoco, file: ../models/panda.xml}
controller_model: {type: mujoco, file: ../models/panda.xml}

initial_state:
  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]
  q_dot: [0, 0, 0, 0, 0, 0, 0]

# q_d = q_home + smoothstep(t / 2 s) A sin(2 pi 0.2 t): scenarios/data/make_panda_trajectory.py
trajectory: {type: csv, file: data/panda_trajectory.csv}

# The paper's law with the gamma >= 0 guard. alpha = 30 for this arm: with 10 the tracking
# error (0.043 rad rms) crosses the bounds by 0.018 despite the 0.05 rad margin.
controller:
  type: adaptive_super_twisting
  c: 50
  alpha: 30
  rho: 50
  kappa: 0.01
  sigma0: 0.2
  gamma_min: 0

constraints:
  - {w: [1, 0, 0, 0, 0, 0, 0], b: -2.8973, tolerance: 0.05}   # q1 <= 2.8973
  - {w: [-1, 0, 0, 0, 0, 0, 0], b: -2.8973, tolerance: 0.05}   # q1 >= -2.8973
  - {w: [0, 1, 0, 0, 0, 0, 0], b: -1.7628, tolerance: 0.05}   # q2 <= 1.7628
  - {w: [0, -1, 0, 0, 0, 0, 0], b: -1.7628, tolerance: 0.05}   # q2 >= -1.7628
  - {w: [0, 0, 1, 0, 0, 0, 0], b: -2.8973, tolerance: 0.05}   # q3 <= 2.8973
  - {w: [0, 0, -1, 0, 0, 0, 0], b: -2.8973, tolerance: 0.05}   # q3 >= -2.8973
  - {w: [0, 0, 0, 1, 0, 0, 0], b: 0.0698, tolerance: 0.05}   # q4 <= -0.0698
  - {w: [0, 0, 0, -1, 0, 0, 0], b: -3.0718, tolerance: 0.05}   # q4 >= -3.0718
  - {w: [0, 0, 0, 0, 1, 0, 0], b: -2.8973, tolerance: 0.05}   # q5 <= 2.8973
  - {w: [0, 0, 0, 0, -1, 0, 0], b: -2.8973, tolerance: 0.05}   # q5 >= -2.8973
  - {w: [0, 0, 0, 0, 0, 1, 0], b: -3.7525, tolerance: 0.05}   # q6 <= 3.7525
  - {w: [0, 0, 0, 0, 0, -1, 0], b: -0.0175, tolerance: 0.05}   # q6 >= -0.0175
  - {w: [0, 0, 0, 0, 0, 0, 1], b: -2.8973, tolerance: 0.05}   # q7 <= 2.8973
  - {w: [0, 0, 0, 0, 0, 0, -1], b: -2.8973, tolerance: 0.05}   # q7 >= -2.8973
  - {w: [0, 1, 0, 1, 0, 0, 0], b: 2.0, tolerance: 0.05}   # q2 + q4 <= -2

safety:
  method: reference_shaping

# A small torque disturbance on every joint (N m).
disturbance:
  sines:
    - {amplitude: [1.0, 1.0, 0.5, 0.5, 0.2, 0.2, 0.1], omega: [2, 3, 4, 5, 6, 7, 8]}
