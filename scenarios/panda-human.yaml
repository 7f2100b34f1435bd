# The Panda at work next to a person: a capsule "forearm" (5 cm radius, 30 cm long) sweeps
# through the arm's workspace as a sum of sines, and the hand and the forearm of the robot
# must stay 5 cm away from it. The barriers move: the governor and cbf_qp keep h' = grad h^T
# q' + h_t and the h_t, h_tt terms in their conditions (docs/scenario.md, "Task-space and
# self-collision barriers"). The desired trajectory ignores the person.
name: panda-human
duration: 12.0
control_rate: 1000.0
integrator: {method: rk4, substeps: 1}

robot: {type: mujoco, file: ../models/panda.xml}
controller_model: {type: mujoco, file: ../models/panda.xml}

initial_state:
  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]

# A reach to the side and back, twice: q1 swings by +-0.8 rad about 0 (paper type: 1 s at
# rest, then ramps and oscillation, omega = 1 rad/s).
trajectory:
  type: paper
  amplitude: [0.4, 0.15, 0.0, 0.15, 0.0, 0.0, 0.0]
  start: 1.0
  omega: 1.0
  half_cycles: 2
  offset: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]

controller:
  type: adaptive_super_twisting
  c: 50
  alpha: 30
  rho: 50
  kappa: 0.01
  sigma0: 0.2
  gamma_min: 0

constraints:
  - {from_model: position_limits, margin: 0.05}

robot_geometry:
  hand: {body: panda_link7, pos: [0, 0, 0.16], radius: 0.06}
  forearm: {geom: link4_visual_b}

obstacles:
  person_forearm:
    type: capsule
    from: [0.45, 0.55, 0.35]
    to: [0.45, 0.25, 0.45]
    radius: 0.05
    motion:
      sines:
        - {amplitude: [0.0, -0.25, 0.05], frequency: 0.2, phase: 0.0}
        - {amplitude: [0.05, 0.0, 0.0], frequency: 0.5, phase: 1.0}

collision:
  - {robot: [hand, forearm], obstacle: person_forearm, margin: 0.05, tolerance: 0.005}

safety:
  method: reference_governor

compare:
  methods: [adaptive_super_twisting+none, adaptive_super_twisting+reference_governor,
            adaptive_super_twisting+cbf_qp_acceleration, pd+reference_governor,
            pd+cbf_qp_acceleration]
