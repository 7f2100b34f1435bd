# The paper's scenario under stronger uncertainty, for the comparison of issue 3: the crude
# constant-inertia M^ of the paper with a Coriolis/centrifugal model whose lumped
# parameters are off by -40 % and no friction, and a disturbance fifteen times the paper's
# plus a faster term (peaks of 6, 4 and 2.1 N m, against an rms torque of about 3 N m in
# the paper's run). Everything else as scenarios/paper.yaml. Keys: docs/scenario.md.
name: paper-uncertain
duration: 70.0          # s
control_rate: 1000.0    # Hz, zero-order hold between ticks
integrator: {method: rk4, substeps: 1}

robot:
  type: planar3r_lumped
  theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]
  viscous_friction: 2.6e-4        # N m s/rad, every joint

# M^ = diag(0.8, 0.5, 0.35) as in the paper; C^ from th scaled by 0.6; F^ = 0.
controller_model:
  type: constant_inertia
  inertia: [0.8, 0.5, 0.35]
  bias_model:
    type: planar3r_lumped
    theta: [0.6255, 0.26388, 0.10728, 0.10452, 0.016854, 0.024282]

initial_state: {q: [0, 0, 0], q_dot: [0, 0, 0]}

trajectory:
  type: paper
  amplitude: [1.5, 0.6, 0.9]      # q0
  start: 3.0                      # s
  omega: 0.39269908169872414      # pi/8 rad/s

controller:
  type: adaptive_super_twisting
  c: 50
  alpha: 2
  rho: 50
  kappa: 0.01
  sigma0: 0.2
  gamma0: 0

# -3 <= q1 + q2 + q3 <= 3, tightened by delta = 0.1 (eq. 34-35).
constraints:
  - {w: [1, 1, 1], b: -3, tolerance: 0.1}
  - {w: [-1, -1, -1], b: -3, tolerance: 0.1}

safety:
  method: reference_shaping

# Fifteen times the authors' tau_d, plus a faster term (N m, rad/s).
disturbance:
  sines:
    - {amplitude: [4.5, 3.0, 1.5], omega: [2, 4, 3]}
    - {amplitude: [1.5, 1.0, 0.6], omega: [11, 13, 17]}
