"""Tests of the Python bindings (issue 9), run by ctest as python.pytest.

They compare against the C++ command-line program (SAFETWIST_CLI, set by ctest) on the
same scenario to the last bit, check shapes and dtypes, that C++ errors arrive as
safetwist.ConfigError with the C++ message, and that a controller driven step by step
from Python gives the torques of the C++ loop.
"""
import csv
import importlib.util
import json
import os
import pathlib
import subprocess
import tempfile

import numpy as np
import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("SAFETWIST_CLI", str(ROOT / "build" / "bin" / "safetwist"))
PAPER = str(ROOT / "scenarios" / "paper.yaml")


def read_log_csv(path):
    """log.csv as column name -> float64 array, parsed exactly (shortest round-trip text)."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: np.array([float(r[j]) for r in body]) for j, name in enumerate(header)}


@pytest.fixture(scope="module")
def cli_paper_run():
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "paper"
        subprocess.run([CLI, "run", PAPER, "--out", str(out), "--no-figures", "--quiet"],
                       check=True, capture_output=True)
        yield read_log_csv(out / "log.csv"), json.loads((out / "summary.json").read_text())


def test_run_matches_the_cli_to_the_last_bit(cli_paper_run):
    cli_log, cli_summary = cli_paper_run
    result = safetwist.run(safetwist.load_scenario(PAPER))
    assert result["status"] == "ok"
    assert list(result["log"].keys()) == list(cli_log.keys())
    for name, column in cli_log.items():
        # bit for bit: the same doubles, not merely close ones
        assert np.array_equal(result["log"][name], column), name
    # summary.json: the same document but for where it was loaded from (the CLI is given
    # the same path, so even that agrees)
    assert result["summary"] == cli_summary


def test_log_shapes_and_dtypes():
    s = safetwist.load_scenario(PAPER, ["duration=0.5"])
    result = safetwist.run(s)
    log = result["log"]
    ticks = 501  # 0.5 s at 1 kHz, both ends
    for name, column in log.items():
        assert column.dtype == np.float64, name
        assert column.shape == (ticks,), name
    assert log["t"][-1] == 0.5
    assert s.dof == 3


def test_errors_arrive_with_the_cpp_message():
    with pytest.raises(safetwist.ConfigError) as python_error:
        safetwist.load_scenario(PAPER, ["controller.c=-1"])
    cli = subprocess.run([CLI, "run", PAPER, "--set", "controller.c=-1", "--out",
                          tempfile.mkdtemp() + "/x"], capture_output=True, text=True)
    assert cli.returncode == 2
    assert str(python_error.value) in cli.stderr
    assert isinstance(python_error.value, ValueError)
    with pytest.raises(safetwist.ConfigError, match="expected 3 values, got 2"):
        safetwist.Planar3rLumped.paper().mass_matrix(np.zeros(2))
    controller = safetwist.AdaptiveSuperTwisting(safetwist.Planar3rLumped.paper(),
                                                 safetwist.AdaptiveSuperTwistingGains.defaults(3))
    with pytest.raises(safetwist.ConfigError, match="qr_dot: expected 3 values, got 4"):
        controller.step(np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(4), np.zeros(3), 1e-3)
    # a non-finite input is not an error but the documented safe torque and a status
    tau, status = controller.step(np.full(3, np.nan), np.zeros(3), np.zeros(3), np.zeros(3),
                                  np.zeros(3), 1e-3)
    assert status == "non_finite_input" and np.array_equal(tau, np.zeros(3))
    with pytest.raises(safetwist.ConfigError, match="gains.alpha|controller.alpha"):
        gains = safetwist.AdaptiveSuperTwistingGains.defaults(3)
        gains.alpha = np.array([2.0, -1.0, 2.0])
        safetwist.AdaptiveSuperTwisting(safetwist.Planar3rLumped.paper(), gains)


def test_model_mass_bias_and_inverse_dynamics_agree():
    robot = safetwist.Planar3rLumped.paper()
    rng = np.random.default_rng(1)
    q, v, a = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
    mass = robot.mass_matrix(q)
    assert mass.shape == (3, 3) and mass.dtype == np.float64
    assert np.array_equal(mass, mass.T)
    tau = robot.inverse_dynamics(q, v, a)
    assert np.allclose(tau, mass @ a + robot.bias(q, v), rtol=0, atol=1e-12)
    a_back, status = robot.forward_dynamics(q, v, tau)
    assert status == "ok"
    assert np.allclose(a_back, a, rtol=0, atol=1e-10)


def test_controller_stepped_from_python_gives_the_cpp_torques():
    # The paper's scenario without its safety stage: the reference is q_d, the measurement
    # the state (no noise), and the applied torque the controller's (no limits, no delay).
    # The same controller, driven from Python with the logged state and the trajectory's
    # q_d, q_d', q_d'', must give the logged torques bit for bit, tick after tick (its
    # integrator and adapted gain evolve the same way).
    # sigma0 = 0: no boundary layer, so gamma adapts from the first tick (with the paper's
    # 0.2 it stays 0 here, README).
    s = safetwist.load_scenario(PAPER, ["duration=4", "safety.method=none", "controller.sigma0=0"])
    log = safetwist.run(s)["log"]
    # the scenario's law rebuilt from its parameters through the registry
    controller = safetwist.make_controller(s.controller_type, s.controller_model(),
                                           s.controller_parameters)
    assert isinstance(controller, safetwist.AdaptiveSuperTwisting)
    assert isinstance(s.controller(), safetwist.AdaptiveSuperTwisting)  # the scenario's own

    def joints(prefix):
        return np.stack([log[f"{prefix}{i}"] for i in (1, 2, 3)], axis=1)

    q, q_dot, tau_cpp = joints("q"), joints("q_dot"), joints("tau")
    ticks = len(log["t"])
    assert ticks == 4001
    for k in range(ticks):
        qd, qd_dot, qd_ddot = s.desired(log["t"][k])
        tau, status = controller.step(q[k], q_dot[k], qd, qd_dot, qd_ddot, s.control_period)
        assert status == "ok"
        assert np.array_equal(tau, tau_cpp[k]), k
    # the adaptive gain did move (so its update was reproduced, not only a fixed law)
    assert np.abs(controller.gamma).max() > 1.0


def test_shaper_projects_onto_the_tightened_set():
    shaper = safetwist.ReferenceShaper(3, [
        safetwist.LinearConstraint(np.array([1.0, 1.0, 1.0]), -3.0, 0.1),
        safetwist.LinearConstraint(np.array([-1.0, -1.0, -1.0]), -3.0, 0.1)])
    qr, qr_dot, qr_ddot, status = shaper.shape(np.array([2.0, 2.0, 2.0]), np.ones(3), np.ones(3))
    assert status == "ok"
    # the projection of (2, 2, 2) onto q1 + q2 + q3 <= 2.9 moves along (1, 1, 1)
    assert np.allclose(qr, np.full(3, 2.9 / 3), rtol=0, atol=1e-15)
    # on the face the velocity keeps only its tangential part: (1, 1, 1) is normal
    assert np.allclose(qr_dot, np.zeros(3), rtol=0, atol=1e-15)


def test_scenario_from_a_dict_without_yaml():
    # The example's dict (examples/safety_layer_on_off.py) is the paper's scenario with the
    # gamma >= 0 guard: the same motion as paper.yaml with that override, bit for bit.
    spec = importlib.util.spec_from_file_location(
        "safety_layer_on_off", ROOT / "examples" / "safety_layer_on_off.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    from_dict = safetwist.run(safetwist.scenario_from_dict(
        example.paper_scenario(8.0, "reference_shaping")))  # q_d leaves S at 7 s
    from_file = safetwist.run(safetwist.load_scenario(
        PAPER, ["duration=8", "controller.gamma_min=0"]))
    assert list(from_dict["log"]) == list(from_file["log"])
    for name, column in from_file["log"].items():
        assert np.array_equal(from_dict["log"][name], column), name
    with pytest.raises(safetwist.ConfigError, match="duration"):
        safetwist.scenario_from_dict(example.paper_scenario(-1.0, "none"))


def test_plot_draws_a_run_made_in_python(tmp_path):
    import safetwist.plot

    result = safetwist.run(safetwist.load_scenario(PAPER, ["duration=5"]))
    safetwist.plot.plot_run(result, str(tmp_path))
    for name in ("fig1_reference", "fig2_constraint", "fig3_gamma", "fig4_tracking_error",
                 "fig5_torque"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000, name
    with pytest.raises(ValueError, match="expected a safetwist output directory"):
        safetwist.plot.plot(str(tmp_path))  # figures only: not an output directory


def test_scenario_accessors():
    s = safetwist.load_scenario(PAPER)
    assert s.name == "paper"
    assert s.controller_type == "adaptive_super_twisting"
    assert s.control_period == 1e-3
    q, v, a = s.desired(10.0)
    assert q.shape == v.shape == a.shape == (3,)
    parameters = s.controller_parameters
    assert np.array_equal(parameters["c"], np.full(3, 50.0))
    assert np.array_equal(parameters["alpha"], np.full(3, 2.0))
    assert parameters["sigma0"] == 0.2 and parameters["gamma_min"] is None


def test_compare_and_sweep_match_the_cli_byte_for_byte(tmp_path):
    methods = ["pd+reference_shaping", "adaptive_super_twisting+cbf_qp"]
    overrides = ["duration=5"]
    cli = lambda *args: subprocess.run([CLI, *args, "--quiet", "--no-figures"],  # noqa: E731
                                       check=True, capture_output=True)
    cli("compare", PAPER, "--out", str(tmp_path / "c"), "--methods", ",".join(methods),
        "--set", overrides[0])
    result = safetwist.compare(PAPER, methods, overrides)
    assert result["comparison_csv"] == (tmp_path / "c" / "comparison.csv").read_text()
    assert list(result["methods"]) == methods
    assert result["table"]["max_constraint_value"].shape == (2,)
    for name in methods:
        on_disk = json.loads((tmp_path / "c" / "methods" / name / "summary.json").read_text())
        assert result["methods"][name]["summary"] == on_disk

    mismatch = str(ROOT / "scenarios" / "robust-mismatch.yaml")
    cli("sweep", mismatch, "--runs", "4", "--seed", "7", "--jobs", "2", "--set", "duration=3",
        "--out", str(tmp_path / "s"))
    swept = safetwist.sweep(safetwist.load_scenario(mismatch, ["duration=3"]), 4, seed=7, jobs=2)
    assert swept["runs_csv"] == (tmp_path / "s" / "runs.csv").read_text()
    assert swept["summary_json"] == (tmp_path / "s" / "summary.json").read_text()
    assert swept["runs"]["max_constraint_value"].shape == (4,)
    with pytest.raises(safetwist.ConfigError, match="method 'nope'|nope"):
        safetwist.compare(PAPER, ["nope"])


def test_any_law_of_a_scenario_steps_from_python():
    # PD (not bound by its own class) through the TrackingController interface, against the
    # C++ loop's torques, bit for bit.
    s = safetwist.load_scenario(PAPER, ["duration=2", "safety.method=none",
                                        "controller={type: pd, kp: 2500, kd: 100}"])
    log = safetwist.run(s)["log"]
    controller = s.controller()
    assert controller.type_name == "pd" and controller.dof == 3
    for k in range(len(log["t"])):
        qd, qd_dot, qd_ddot = s.desired(log["t"][k])
        q = np.array([log[f"q{i}"][k] for i in (1, 2, 3)])
        q_dot = np.array([log[f"q_dot{i}"][k] for i in (1, 2, 3)])
        tau, status = controller.step(q, q_dot, qd, qd_dot, qd_ddot, s.control_period)
        assert status == "ok"
        assert np.array_equal(tau, [log[f"tau{i}"][k] for i in (1, 2, 3)]), k


def test_planar_arm_with_gravity_holds_still_under_its_gravity_torque():
    # A 2-link arm in a vertical plane: at rest, the torque that holds it is its gravity
    # torque; for a straight horizontal arm that is g (m1 lc1 + m2 (l1 + lc2)) and g m2 lc2.
    arm = safetwist.PlanarArm(masses=[2.0, 1.0], lengths=[0.5, 0.4], com_distances=[0.25, 0.2],
                              inertias=[0.05, 0.02], gravity=[0.0, -9.81])
    tau = arm.inverse_dynamics(np.zeros(2), np.zeros(2), np.zeros(2))
    assert np.allclose(tau, [9.81 * (2.0 * 0.25 + 1.0 * (0.5 + 0.2)), 9.81 * 1.0 * 0.2],
                       rtol=0, atol=1e-12)
    a, status = arm.forward_dynamics(np.zeros(2), np.zeros(2), tau)
    assert status == "ok" and np.allclose(a, 0.0, atol=1e-12)
    with pytest.raises(safetwist.ConfigError,
                       match=r"planar_arm.lengths: expected 2 values \(one per link\), got 1"):
        safetwist.PlanarArm(masses=[2.0, 1.0], lengths=[0.5], com_distances=[0.25, 0.2],
                            inertias=[0.05, 0.02])
