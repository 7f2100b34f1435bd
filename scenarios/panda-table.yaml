# The Panda above a table, next to a ball, with its hand kept off its own upper arm: the
# task-space and self-collision barriers (docs/scenario.md, "Task-space and self-collision
# barriers"). The desired trajectory (scenarios/data/make_panda_table_trajectory.py) drives
# the hand 0.16 m through the table top, sweeps it through the ball and folds the elbow until
# the hand is in the upper arm: with safety.method none every barrier is broken; the
# reference governor (below) and cbf_qp keep them all, with the joint limits of the file.
# Dynamics from models/panda.xml through MuJoCo, integrated by the simulator's RK4.
name: panda-table
duration: 16.0
control_rate: 1000.0
integrator: {method: rk4, substeps: 1}

robot: {type: mujoco, file: ../models/panda.xml}
controller_model: {type: mujoco, file: ../models/panda.xml}

initial_state:
  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]
  q_dot: [0, 0, 0, 0, 0, 0, 0]

trajectory: {type: csv, file: data/panda_table_trajectory.csv}

controller:
  type: adaptive_super_twisting
  c: 50
  alpha: 30
  rho: 50
  kappa: 0.01
  sigma0: 0.2
  gamma_min: 0

# The joint limits of the file, 0.05 rad inside.
constraints:
  - {from_model: position_limits, margin: 0.05}

# Pieces of the robot: a sphere around the hand (6 cm radius, 16 cm out of the origin of
# link 7, the wrist's last link), and two capsules of the file.
robot_geometry:
  hand: {body: panda_link7, pos: [0, 0, 0.16], radius: 0.06}
  wrist: {geom: link6_visual}
  upper_arm: {geom: link2_visual}

obstacles:
  table: {type: half_space, normal: [0, 0, 1], offset: 0.30}   # the table top, z = 0.30 m
  ball: {type: sphere, pos: [0.506, 0.244, 0.409], radius: 0.08}

# Distances >= margin (m); the stage keeps margin + tolerance.
collision:
  - {robot: [hand, wrist], obstacle: table, margin: 0.02, tolerance: 0.005}
  - {robot: hand, obstacle: ball, margin: 0.02, tolerance: 0.005}
self_collision:
  pairs: [[hand, upper_arm]]
  margin: 0.02
  tolerance: 0.005

safety:
  method: reference_governor

compare:
  methods: [adaptive_super_twisting+none, adaptive_super_twisting+reference_governor,
            adaptive_super_twisting+cbf_qp_acceleration, adaptive_super_twisting+cbf_qp,
            pd+reference_governor, pd+cbf_qp_acceleration]
