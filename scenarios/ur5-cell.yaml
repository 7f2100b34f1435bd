# example-robot-data's UR5 (its URDF as published: MuJoCo drops the package:// meshes, the
# dynamics are the <inertial> elements) in a cell: a back wall and a side wall (half-spaces)
# and a crate (a box turned 30 degrees about z). Pieces: a sphere at the tool and a capsule
# along the forearm. The desired trajectory (paper type about a home pose) drives the tool
# through both walls and the crate and the forearm through the back wall; the file is
# installed by `make` (deps/pypi-requirements.txt). Keys: docs/scenario.md.
name: ur5-cell
duration: 20.0
control_rate: 1000.0
integrator: {method: rk4, substeps: 1}
robot: {type: mujoco, file: ../.venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf}
controller_model: {type: mujoco, file: ../.venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf}
initial_state:
  q: [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]
trajectory: {type: paper, amplitude: [0.6, 0.25, 0.3, 0.3, 0.3, 0.3], start: 1.0, omega: 0.9, half_cycles: 4, offset: [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]}
controller: {type: adaptive_super_twisting, c: 50, alpha: 30, rho: 50, kappa: 0.01, sigma0: 0.2, gamma_min: 0}
robot_geometry:
  tool: {body: wrist_3_link, pos: [0, 0.13, 0], radius: 0.05}
  forearm: {body: forearm_link, from: [0, 0, 0], to: [0, 0, 0.39225], radius: 0.05}
obstacles:
  back_wall: {type: half_space, normal: [0, -1, 0], offset: -0.33}
  side_wall: {type: half_space, normal: [1, 0, 0], offset: -0.03}
  crate: {type: box, pos: [0.17, -0.12, 0.86], size: [0.08, 0.08, 0.04], quat: [0.9659258, 0, 0, 0.2588190]}
collision:
  - {robot: tool, obstacle: [back_wall, side_wall], margin: 0.02, tolerance: 0.005}
  - {robot: forearm, obstacle: back_wall, margin: 0.02, tolerance: 0.005}
  - {robot: tool, obstacle: crate, margin: 0.02, tolerance: 0.005}
safety: {method: reference_governor}

compare:
  methods: [adaptive_super_twisting+none, adaptive_super_twisting+reference_governor,
            adaptive_super_twisting+cbf_qp_acceleration, pd+reference_governor,
            pd+cbf_qp_acceleration]
