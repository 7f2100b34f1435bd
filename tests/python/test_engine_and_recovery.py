"""MuJoCo's errors and warnings from Python, and the controller's recovery contract
(tracking_controller.hpp): run by ctest as python.pytest."""
import json
import math
import pathlib

import numpy as np
import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "mujoco" / "data"
PAPER = str(ROOT / "scenarios" / "paper.yaml")
# A build without MuJoCo (SAFETWIST_WITH_MUJOCO=OFF) has no MujocoModel and refuses these
# scenarios.
needs_mujoco = pytest.mark.skipif(not hasattr(safetwist, "MujocoModel"),
                                  reason="safetwist was built without MuJoCo")


@needs_mujoco
def test_a_mujoco_error_is_an_exception_and_the_interpreter_goes_on(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo's own handler would write MUJOCO_LOG.TXT here
    scenario = safetwist.load_scenario(str(DATA / "stack_overflow.yaml"))
    with pytest.raises(safetwist.EngineError, match=r"MuJoCo: mj_stackAlloc: out of memory, stack overflow") as error:
        safetwist.run(scenario)
    assert isinstance(error.value, RuntimeError)
    assert "returned engine_error" in str(error.value)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    # Still alive, and a second run fails the same way.
    with pytest.raises(safetwist.EngineError):
        safetwist.run(scenario)
    # Inside compare a failed run is that method's result.
    result = safetwist.compare(str(DATA / "stack_overflow.yaml"), ["adaptive_super_twisting+none"])
    assert result["methods"]["adaptive_super_twisting+none"]["status"] == "engine_error"


@needs_mujoco
def test_mujoco_warnings_are_in_the_summary_of_mujoco_runs_only(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = safetwist.run(safetwist.load_scenario(str(DATA / "contact_full.yaml")))
    assert result["status"] == "ok"
    assert result["summary"]["mujoco_warnings"] > 0
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    paper = safetwist.run(safetwist.load_scenario(PAPER, ["duration=0.1"]))
    assert "mujoco_warnings" not in paper["summary"]


def paper_controller():
    return safetwist.AdaptiveSuperTwisting(safetwist.Planar3rLumped.paper(),
                                           safetwist.AdaptiveSuperTwistingGains.defaults(3))


def test_a_huge_or_zero_period_is_invalid_and_leaves_the_controller_usable():
    controller, twin = paper_controller(), paper_controller()
    q, v = np.array([0.1, -0.2, 0.3]), np.array([0.2, 0.1, -0.1])
    zeros = np.zeros(3)
    for c in (controller, twin):
        assert c.step(q, v, zeros, zeros, zeros, 1e-3)[1] == "ok"
    gamma = controller.gamma.copy()
    for dt in (1e308, 0.0, -1e-3, math.inf, math.nan, 1.5):
        tau, status = controller.step(q, v, zeros, zeros, zeros, dt)
        assert status == "invalid_period", dt
        assert np.array_equal(tau, zeros)
    assert np.array_equal(controller.gamma, gamma)
    for _ in range(5):
        tau, status = controller.step(q, v, zeros, zeros, zeros, 1e-3)
        tau_twin, _ = twin.step(q, v, zeros, zeros, zeros, 1e-3)
        assert status == "ok" and np.array_equal(tau, tau_twin) and np.all(tau != 0.0)


def test_forward_dynamics_reports_a_non_finite_torque():
    robot = safetwist.Planar3rLumped.paper()
    a, status = robot.forward_dynamics(np.zeros(3), np.zeros(3), np.array([0.0, np.nan, 0.0]))
    assert status == "non_finite_input"
    a, status = robot.forward_dynamics(np.zeros(3), np.zeros(3), np.full(3, 1e308))
    assert status == "non_finite_output"
    a, status = robot.forward_dynamics(np.zeros(3), np.zeros(3), np.ones(3))
    assert status == "ok" and np.all(np.isfinite(a))


def test_gains_for_an_impossible_joint_count_are_refused():
    for dof in (-1, 0, 1001):
        with pytest.raises(safetwist.ConfigError, match=f"expected 1 to 1000 joints, got {dof}"):
            safetwist.AdaptiveSuperTwistingGains.defaults(dof)
    assert len(safetwist.AdaptiveSuperTwistingGains.defaults(2).alpha) == 2
