"""The task-space barriers from Python: a scenario with robot_geometry, obstacles, collision
and self_collision runs through safetwist.run, each barrier's value comes back in the log
arrays (phi_<name> = -(distance - margin)), and summary.json's per-barrier minimum distance
and violation time are those of the arrays. Without a safety stage the table and the
self-collision barrier are broken; with the governor they hold."""
import pathlib

import numpy as np
import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
PANDA_TABLE = str(ROOT / "scenarios" / "panda-table.yaml")

# A build without MuJoCo (no safetwist.MujocoModel) refuses task-space barriers at load.
pytestmark = pytest.mark.skipif(not hasattr(safetwist, "MujocoModel"), reason="needs MuJoCo")


def run(method):
    # 13 s: the hand through the table (1-4 s), the ball (6-9 s) and the upper arm (9-12 s)
    s = safetwist.load_scenario(PANDA_TABLE, ["duration=13", f"safety.method={method}"])
    result = safetwist.run(s)
    assert result["status"] == "ok"
    return result["log"], result["summary"]


@pytest.fixture(scope="module")
def unsafe():
    return run("none")


@pytest.fixture(scope="module")
def governed():
    return run("reference_governor")


def test_each_barrier_has_its_log_column(unsafe):
    log, summary = unsafe
    names = [b["name"] for b in summary["task_space"]["barriers"]]
    assert names == ["hand-table", "wrist-table", "hand-ball", "hand-upper_arm"]
    for name in names:
        column = log["phi_" + name]
        assert column.dtype == np.float64 and column.shape == log["t"].shape


def test_summary_distances_are_those_of_the_arrays(unsafe):
    log, summary = unsafe
    dt = log["t"][1] - log["t"][0]
    for b in summary["task_space"]["barriers"]:
        phi = log["phi_" + b["name"]]
        assert b["min_distance"] == pytest.approx(b["margin"] - phi.max(), abs=1e-15)
        assert b["violation_time"] == pytest.approx(np.count_nonzero(phi > 0) * dt, abs=1e-12)
    worst = max(log["phi_" + b["name"]].max() for b in summary["task_space"]["barriers"])
    assert summary["max_constraint_value"] >= worst


def test_without_a_stage_every_barrier_breaks_and_the_governor_keeps_them(unsafe, governed):
    for (log, summary), broken in ((unsafe, True), (governed, False)):
        for b in summary["task_space"]["barriers"]:
            peak = log["phi_" + b["name"]].max()
            if broken:
                assert peak > 0.01, b["name"]  # more than a centimetre inside the margin
            else:
                assert peak <= -0.004, b["name"]  # the 5 mm tolerance, less rounding
