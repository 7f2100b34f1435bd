# Actuation: a one-tick delay and torque limits of 15, 8 and 4 N m (below the 33 N m
# spikes at the active-set changes of the paper's run).
# A sweep around scenarios/paper.yaml (issue 4): `safetwist sweep scenarios/robust-delay-saturation.yaml
# --runs 100 --seed 1 --out out/robust-delay-saturation`. Keys: docs/scenario.md.
name: robust-delay-saturation
duration: 70.0          # s
control_rate: 1000.0    # Hz, zero-order hold between ticks
integrator: {method: rk4, substeps: 1}

robot:
  type: planar3r_lumped
  theta: [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047]
  viscous_friction: 2.6e-4        # N m s/rad, every joint

# The authors' crude model: M^ = diag(0.8, 0.5, 0.35), with the true C and F.
controller_model:
  type: constant_inertia
  inertia: [0.8, 0.5, 0.35]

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

# tau_d = [0.3 sin 2t, 0.2 sin 4t, 0.1 sin 3t] (the authors' simulation).
disturbance:
  sines:
    - {amplitude: [0.3, 0.2, 0.1], omega: [2, 4, 3]}

actuation:
  delay_ticks: 1
  torque_limit: [15, 8, 4]
