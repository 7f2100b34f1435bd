"""The task-space figures (safetwist.task_space_figures): a run with task-space barriers gets
fig_task_space_3d.png and fig_task_space_distance.png and a run without them exactly today's
figures; the distance drawn is margin - phi from log.csv (its minimum and violated time are
summary.json's); the obstacle geometry drawn (box corners, a half-space's square) follows
position, rotation and sizes; the comparisons (compare --logs, --task-space-compare)."""
import csv
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from safetwist import task_space_figures as tsf

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("SAFETWIST_CLI", str(ROOT / "build" / "bin" / "safetwist"))
PAPER_FIGURES = ["fig1_reference.png", "fig2_constraint.png", "fig3_gamma.png",
                 "fig4_tracking_error.png", "fig5_torque.png"]
TASK_SPACE_FIGURES = ["fig_task_space_3d.png", "fig_task_space_distance.png"]

# The Panda with every obstacle type (the capsule moving), a capsule piece and a
# self-collision pair; without a safety stage the hand passes through the ball's margin.
SCENARIO = """\
name: task-space-figures
duration: 2.0
control_rate: 1000.0
integrator: {{method: rk4, substeps: 1}}
robot: {{type: mujoco, file: {model}}}
controller_model: {{type: mujoco, file: {model}}}
initial_state:
  q: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]
trajectory: {{type: paper, amplitude: [0.3, 0.4, 0.2, 0.3, 0.2, 0.2, 0.2], start: 0.5,
             omega: 1.5, half_cycles: 2, offset: [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]}}
controller: {{type: adaptive_super_twisting, c: 50, alpha: 30, rho: 50, kappa: 0.01,
             sigma0: 0.2, gamma_min: 0}}
robot_geometry:
  hand: {{site: flange, radius: 0.05}}
  wrist: {{body: panda_link6, from: [0, 0, -0.05], to: [0, 0, 0.05], radius: 0.04}}
  uparm: {{body: panda_link3, from: [0, 0, -0.1], to: [0, 0, 0.0], radius: 0.05}}
obstacles:
  table: {{type: half_space, normal: [0, 0, 1], offset: 0.3}}
  ball: {{type: sphere, pos: [0.45, 0.25, 0.55], radius: 0.08}}
  crate: {{type: box, pos: [0.3, -0.35, 0.45], size: [0.06, 0.08, 0.1],
          quat: [0.9238795, 0, 0, 0.3826834]}}
  post: {{type: cylinder, from: [0.7, 0, 0.3], to: [0.7, 0, 0.7], radius: 0.04}}
  arm: {{type: capsule, from: [0.55, -0.2, 0.75], to: [0.55, 0.2, 0.75], radius: 0.05,
        motion: {{sines: [{{amplitude: [0, 0.3, 0], frequency: 0.5}}]}}}}
collision:
  - {{robot: hand, obstacle: table, margin: 0.02}}
  - {{robot: hand, obstacle: ball, margin: 0.02}}
  - {{robot: wrist, obstacle: arm, margin: 0.02}}
  - {{robot: hand, obstacle: crate, margin: 0.01}}
  - {{robot: wrist, obstacle: post, margin: 0.01}}
self_collision: {{margin: 0.02, pairs: [[wrist, uparm]]}}
safety: {{method: reference_governor}}
"""


def cli(*args):
    return subprocess.run([CLI, *args, "--quiet"], capture_output=True, text=True, check=True)


def figures(directory):
    return sorted(p.name for p in (directory / "figures").glob("*.png"))


def read_exact(path):
    """A CSV file as column name -> float64 array, each value parsed on its own."""
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Directories of the scenario run without a safety stage and with the governor."""
    import safetwist
    # A build without MuJoCo (no safetwist.MujocoModel) refuses the robot file and its
    # task-space keys at load: the tests that need a run are skipped there.
    if not hasattr(safetwist, "MujocoModel"):
        pytest.skip("needs MuJoCo (a robot file and task-space barriers)")
    tmp = tmp_path_factory.mktemp("task_space")
    scenario = tmp / "scenario.yaml"
    scenario.write_text(SCENARIO.format(model=ROOT / "models" / "panda.xml"))
    cli("run", str(scenario), "--out", str(tmp / "none"), "--set", "safety.method=none")
    cli("run", str(scenario), "--out", str(tmp / "governor"))
    return {"scenario": scenario, "none": tmp / "none", "governor": tmp / "governor"}


def test_a_task_space_run_draws_the_task_space_figures(runs):
    for name in ("none", "governor"):
        assert figures(runs[name]) == sorted(PAPER_FIGURES + TASK_SPACE_FIGURES), name
        for figure in TASK_SPACE_FIGURES:
            data = (runs[name] / "figures" / figure).read_bytes()
            assert data.startswith(b"\x89PNG") and len(data) > 10000, figure


def test_a_run_without_task_space_draws_todays_figures(tmp_path):
    cli("run", str(ROOT / "scenarios" / "paper.yaml"), "--out", str(tmp_path / "paper"),
        "--set", "duration=1")
    assert figures(tmp_path / "paper") == PAPER_FIGURES


def test_the_distance_drawn_is_margin_minus_phi(runs):
    directory = runs["none"]
    summary = json.loads((directory / "summary.json").read_text())
    log = tsf.load_table(directory / "log.csv")  # what the figure reads
    exact = read_exact(directory / "log.csv")
    period = 1.0 / summary["control_rate"]
    violated_somewhere = False
    for barrier in summary["task_space"]["barriers"]:
        distance, violated = tsf.barrier_distance(log, barrier)
        phi = exact[f"phi_{barrier['name']}"]
        np.testing.assert_array_equal(distance, barrier["margin"] - phi)
        np.testing.assert_array_equal(violated, phi > 0)
        # the figure's minimum and red time are summary.json's, computed by the C++ side
        assert distance.min() == barrier["min_distance"], barrier["name"]
        assert np.count_nonzero(violated) * period == pytest.approx(
            barrier["violation_time"], abs=1e-12), barrier["name"]
        # the red spans are exactly the violating rows
        covered = np.zeros(len(violated), dtype=bool)
        for first, last in tsf.spans(violated):
            assert not covered[first:last + 1].any()
            covered[first:last + 1] = True
        np.testing.assert_array_equal(covered, violated)
        violated_somewhere |= bool(violated.any())
    assert violated_somewhere  # without a safety stage the hand enters the ball's margin


def test_the_paths_drawn_come_from_task_space_csv(runs):
    directory = runs["none"]
    summary = json.loads((directory / "summary.json").read_text())
    positions = read_exact(directory / "task_space.csv")
    pieces = {p["name"]: p for p in summary["task_space"]["pieces"]}
    hand = tsf.piece_path(positions, pieces["hand"])
    np.testing.assert_array_equal(hand[:, 2], positions["hand_z0"])
    wrist = tsf.piece_path(positions, pieces["wrist"])  # a capsule: its core's midpoint
    np.testing.assert_allclose(wrist[:, 1], 0.5 * (positions["wrist_y0"] + positions["wrist_y1"]),
                               rtol=0, atol=1e-15)
    obstacles = {o["name"]: o for o in summary["task_space"]["obstacles"]}
    ticks = len(positions["t"])
    arm = tsf.obstacle_centres(positions, obstacles["arm"], ticks)
    # the sines: y = 0.3 sin(2 pi 0.5 t) about the centre (0.55, 0, 0.75)
    np.testing.assert_allclose(arm[:, 1], 0.3 * np.sin(np.pi * positions["t"]), atol=1e-12)
    np.testing.assert_array_equal(tsf.obstacle_centres(positions, obstacles["ball"], ticks),
                                  np.tile([0.45, 0.25, 0.55], (ticks, 1)))


def test_the_scene_drawn_agrees_with_the_barriers(runs):
    """The obstacles as drawn (position, rotation, sizes) and the hand's path give back the
    distances of the C++ barriers: the drawing's conventions are the barriers'."""
    directory = runs["none"]
    summary = json.loads((directory / "summary.json").read_text())
    log = tsf.load_table(directory / "log.csv")
    positions = tsf.load_table(directory / "task_space.csv")
    barriers = {b["name"]: b for b in summary["task_space"]["barriers"]}
    obstacles = {o["name"]: o for o in summary["task_space"]["obstacles"]}
    hand_piece = next(p for p in summary["task_space"]["pieces"] if p["name"] == "hand")
    hand, radius = tsf.piece_path(positions, hand_piece), hand_piece["radius"]

    def local(obstacle):  # the hand's centre in the obstacle's frame
        return (hand - obstacle["position"]) @ tsf.rotation(obstacle)

    table, ball, crate = obstacles["table"], obstacles["ball"], obstacles["crate"]
    drawn = {
        "hand-table": local(table)[:, 2] - radius,
        "hand-ball": np.linalg.norm(hand - ball["position"], axis=1) - ball["radius"] - radius,
        # outside the box (its barrier's distance stays positive): the clamped excess
        "hand-crate": np.linalg.norm(np.maximum(np.abs(local(crate)) - crate["half_sizes"], 0.0),
                                     axis=1) - radius,
    }
    for name, distance in drawn.items():
        np.testing.assert_allclose(distance, tsf.barrier_distance(log, barriers[name])[0],
                                   rtol=0, atol=1e-12, err_msg=name)


def test_box_corners_follow_position_rotation_and_half_sizes():
    # 90 degrees about z: local x -> world y, local y -> world -x (row-major, local to world)
    box = {"type": "box", "position": [1.0, 2.0, 3.0],
           "rotation": [0, -1, 0, 1, 0, 0, 0, 0, 1], "half_sizes": [0.1, 0.2, 0.3]}
    corners = tsf.box_corners(box)
    # corner k: local (+-0.1, +-0.2, +-0.3), bit 0 of k the sign of x, bit 1 of y, bit 2 of z
    expected = [[1.2, 1.9, 2.7], [1.2, 2.1, 2.7], [0.8, 1.9, 2.7], [0.8, 2.1, 2.7],
                [1.2, 1.9, 3.3], [1.2, 2.1, 3.3], [0.8, 1.9, 3.3], [0.8, 2.1, 3.3]]
    np.testing.assert_allclose(corners, expected, rtol=0, atol=1e-15)
    # at another centre (a moving box) only the translation changes
    np.testing.assert_allclose(tsf.box_corners(box, [0, 0, 0]), np.array(expected) - [1, 2, 3],
                               rtol=0, atol=1e-15)
    # each face of BOX_FACES is a planar cycle: consecutive corners differ along one axis
    for face in tsf.BOX_FACES:
        for a, b in zip(face, face[1:] + face[:1]):
            assert np.count_nonzero(np.abs(corners[a] - corners[b]) > 1e-12) == 1


def test_the_half_space_square_lies_on_the_plane_and_covers_the_paths():
    # the plane x + z = 1 (normal (1, 0, 1) / sqrt 2), frame with local z = the normal
    s = np.sqrt(0.5)
    plane = {"type": "half_space", "position": [0.5, 0.0, 0.5],
             "rotation": [s, 0, s, 0, 1, 0, -s, 0, s]}
    points = np.array([[0.0, -1.0, 0.0], [2.0, 0.5, 2.0], [1.0, 0.0, -3.0]])
    square = tsf.half_space_square(plane, points, pad=0.1)
    normal = np.array([s, 0.0, s])
    np.testing.assert_allclose((square - plane["position"]) @ normal, 0.0, atol=1e-15)
    # in the plane's frame (local x = (s, 0, -s), local y = (0, 1, 0)) the points project to
    # x = 0, 0, 4 s and y = -1, 0.5, 0: extents [0, 4 s] and [-1, 0.5], centre (2 s, -0.25)
    corner_x = (square - plane["position"]) @ np.array([s, 0.0, -s])
    corner_y = square[:, 1]
    # a square: side = the larger extent (4 s = 2.83 > 1.5) + 2 pad, centred on the extents
    np.testing.assert_allclose(sorted(set(np.round(corner_x, 12))),
                               [2 * s - 2 * s - 0.1, 2 * s + 2 * s + 0.1], atol=1e-12)
    np.testing.assert_allclose(sorted(set(np.round(corner_y, 12))),
                               [-0.25 - 2 * s - 0.1, -0.25 + 2 * s + 0.1], atol=1e-12)


def test_compare_with_logs_draws_the_distances_per_method(runs, tmp_path):
    methods = "scenario+none,scenario+reference_governor"
    cli("compare", str(runs["scenario"]), "--methods", methods, "--out", str(tmp_path / "logs"),
        "--logs")
    cli("compare", str(runs["scenario"]), "--methods", methods, "--out", str(tmp_path / "plain"))
    common = ["compare_constraint.png", "compare_error.png", "compare_torque.png"]
    # compare writes each method's task_space.csv; with the logs: the 3-D comparison and the
    # distances per method
    assert figures(tmp_path / "logs") == sorted(
        common + ["compare_task_space_3d.png", "compare_task_space_distance.png"])
    assert figures(tmp_path / "plain") == common  # without the logs: as before
    for method in ("scenario+none", "scenario+reference_governor"):
        assert (tmp_path / "logs" / "methods" / method / "task_space.csv").is_file()
    # redrawn from the directory by safetwist.plot: the same figures
    redrawn = tmp_path / "redrawn"
    subprocess.run([sys.executable, "-P", "-m", "safetwist.plot", str(tmp_path / "logs"),
                    str(redrawn)], check=True, capture_output=True)
    assert sorted(p.name for p in redrawn.glob("*.png")) == sorted(
        common + ["compare_task_space_3d.png", "compare_task_space_distance.png"])


def test_a_run_made_in_python_gets_the_distances(runs, tmp_path):
    import safetwist
    import safetwist.plot

    result = safetwist.run(safetwist.load_scenario(str(runs["scenario"]), ["duration=0.5"]))
    safetwist.plot.plot_run(result, str(tmp_path))
    # no task_space.csv from Python: the distances, not the 3-D paths
    assert sorted(p.name for p in tmp_path.glob("*.png")) == sorted(
        PAPER_FIGURES + ["fig_task_space_distance.png"])


def test_task_space_compare_of_run_directories(runs, tmp_path):
    out = tmp_path / "cmp" / "paths.png"
    plot = [sys.executable, "-P", "-m", "safetwist.plot", "--task-space-compare"]
    done = subprocess.run(plot + [str(runs["none"]), str(runs["governor"]), str(out)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes().startswith(b"\x89PNG")
    # a run without task space: refused by name, nothing written
    cli("run", str(ROOT / "scenarios" / "paper.yaml"), "--out", str(tmp_path / "paper"),
        "--set", "duration=0.2", "--no-figures")
    bad = tmp_path / "bad.png"
    done = subprocess.run(plot + [str(runs["none"]), str(tmp_path / "paper"), str(bad)],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert "paper: no task_space.csv" in done.stderr
    assert not bad.exists()
