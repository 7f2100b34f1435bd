"""The registries through the Python bindings, run by ctest as python.pytest.

Every registered entry of every kind must be complete (a summary, documentation, text for
every parameter; a tracking law at least one comparison preset), reachable from Python (a
generated callable whose docstring is the registered text) and buildable: each law is built
with its defaults (when it has no required parameter) and with each of its presets' values
on the paper's arm, and stepped in closed loop. make_controller validates as the scenario
loader does, with the same messages.
"""
import pathlib
import re

import numpy as np
import pytest

import safetwist

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "scenarios" / "paper.yaml")

# Every kind bound so far: (what the test calls it, the registry, the generated module).
KINDS = [
    ("tracking law", safetwist.tracking_laws, safetwist.controllers),
    ("safety stage", safetwist.safety_stages, safetwist.stages),
    ("model type", safetwist.model_types, safetwist.models),
    ("trajectory type", safetwist.trajectory_types, safetwist.trajectories),
]


def words(text):
    """The text with its whitespace collapsed (docstrings are wrapped)."""
    return " ".join(text.split())


def all_entries():
    return [(kind, entry, module) for kind, entries, module in KINDS for entry in entries()]


@pytest.mark.parametrize("kind,entry,module", all_entries(),
                         ids=lambda x: getattr(x, "name", None) if not isinstance(x, str) else x)
def test_every_registered_entry_is_documented_and_bound(kind, entry, module):
    assert entry.summary.strip(), f"{kind} {entry.name}: no summary"
    assert entry.documentation.strip(), f"{kind} {entry.name}: no documentation"
    for p in entry.parameters:
        assert p.text.strip(), f"{kind} {entry.name}: parameter {p.key} has no text"
    if kind in ("tracking law", "safety stage"):
        assert entry.presets, f"{kind} {entry.name}: no comparison preset"
        for preset in entry.presets:
            assert preset.text.strip(), f"{kind} {entry.name}: preset {preset.name} has no text"
    # the generated callable, documented from the same text as the C++ documentation
    build = getattr(module, entry.name)
    doc = words(build.__doc__)
    assert words(entry.summary) in doc
    assert words(entry.documentation) in doc
    for p in entry.parameters:
        assert words(p.text) in doc, p.key
        assert p.key in build.__signature__.parameters
    # the docs table (docs/scenario.md) shows what Python shows
    table = entry.schema.markdown_table()
    for p in entry.parameters:
        row = next(line for line in table.splitlines() if line.startswith(f"| `{p.key}` |"))
        assert p.describe().replace("|", "\\|") in row and p.text.replace("|", "\\|") in row


def test_names_are_unique_within_a_kind():
    for kind, entries, _ in KINDS:
        names = [e.name for e in entries()]
        assert len(names) == len(set(names)), kind
        assert names, kind


def closed_loop(controller, s, ticks=1000, start=3.0):
    """The paper's arm under `controller`, tracking the scenario's q_d from q_d(start) for
    `ticks` control periods (semi-implicit Euler on the plant's forward dynamics); returns the
    largest tracking error and the torques."""
    robot = safetwist.Planar3rLumped.paper()
    dt = s.control_period
    q, q_dot, _ = s.desired(start)
    q = q + 0.01  # start off the reference
    q_dot = q_dot.copy()
    worst, torques = 0.0, []
    for k in range(ticks):
        qd, qd_dot, qd_ddot = s.desired(start + k * dt)
        tau, status = controller.step(q, q_dot, qd, qd_dot, qd_ddot, dt)
        assert status == "ok", k
        assert np.all(np.isfinite(tau)), k
        torques.append(tau)
        a, status = robot.forward_dynamics(q, q_dot, tau)
        assert status == "ok", k
        q_dot = q_dot + dt * a
        q = q + dt * q_dot
        worst = max(worst, float(np.abs(q - qd).max()))
    return worst, np.array(torques)


@pytest.mark.parametrize("law", safetwist.tracking_laws(), ids=lambda law: law.name)
def test_every_law_builds_and_steps_with_its_example_values(law):
    # Whatever its parameters, a registered law is built from Python by its schema alone and
    # steps without an error: finite torques, status ok.
    s = safetwist.load_scenario(PAPER, ["safety.method=none"])
    example = law.schema.example(3)
    assert list(example) == law.schema.keys
    controller = getattr(safetwist.controllers, law.name)(safetwist.Planar3rLumped.paper(),
                                                          **example)
    assert controller.type_name == law.name
    closed_loop(controller, s, ticks=100)


@pytest.mark.parametrize("law", safetwist.tracking_laws(), ids=lambda law: law.name)
def test_every_law_builds_and_tracks_from_python(law):
    s = safetwist.load_scenario(PAPER, ["safety.method=none"])
    arm = safetwist.Planar3rLumped.paper()
    built = 0
    if all(p.presence != "required" for p in law.parameters):
        controller = safetwist.make_controller(law.name, arm)
        assert controller.type_name == law.name and controller.dof == 3
        worst, torques = closed_loop(controller, s)
        # started 0.01 rad off: every law pulls the arm back onto the reference
        assert worst < 0.05, worst
        assert np.abs(torques).max() > 0.0
        built += 1
    for preset in law.presets:
        preset_scenario = safetwist.load_scenario(PAPER,
                                                  ["safety.method=none"] + preset.overrides(s))
        assert preset_scenario.controller_type == law.name, preset.name
        parameters = preset_scenario.controller_parameters
        # on the scenario's controller model (the paper's crude constant-inertia one), as the
        # loader's own build of the same block
        controller = safetwist.make_controller(law.name, preset_scenario.controller_model(),
                                               parameters)
        twin = preset_scenario.controller()
        worst, torques = closed_loop(controller, s)
        assert worst < 0.05, (preset.name, worst)
        _, twin_torques = closed_loop(twin, s)
        assert np.array_equal(torques, twin_torques), preset.name
        built += 1
    assert built >= 1


def loader_error(block, section="controller"):
    """The loader's message for a controller (or safety) block, from its key on (no file
    position, no hint)."""
    with pytest.raises(safetwist.ConfigError) as error:
        safetwist.load_scenario(PAPER, [f"{section}={block}"])
    message = str(error.value)
    message = message[message.index(f": {section}.") + 2:]
    return re.sub(r" \(hint: .*\)$", "", message)


@pytest.mark.parametrize("block,parameters", [
    ("{type: pd, kp: -1, kd: 20}", {"kp": -1, "kd": 20}),
    ("{type: pd, kp: [1, 2], kd: 20}", {"kp": [1, 2], "kd": 20}),
    ("{type: pd, kp: [1, -2, 3], kd: 20}", {"kp": np.array([1.0, -2.0, 3.0]), "kd": 20}),
    ("{type: pd, kp: abc, kd: 20}", {"kp": "abc", "kd": 20}),
    ("{type: pd, kd: 20}", {"kd": 20}),
    ("{type: pd, kp: {a: 1}, kd: 20}", {"kp": {"a": 1}, "kd": 20}),
    ("{type: pd, kp: [1, [2], 3], kd: 20}", {"kp": [1, [2], 3], "kd": 20}),
    ("{type: adaptive_super_twisting, kappa: [1, 2, 3]}", {"kappa": [1, 2, 3]}),
    ("{type: adaptive_super_twisting, alpha: [2, 0, 2]}", {"alpha": (2, 0, 2)}),
    ("{type: adaptive_super_twisting, gamma_min: 1}", {"gamma_min": 1.0}),
    ("{type: shtessel_adaptive_super_twisting, alpha0: 0.5}", {"alpha0": 0.5}),
    ("{type: sliding_mode, k: 1, phi: -1}", {"k": 1, "phi": -1}),
])
def test_make_controller_refuses_what_the_loader_refuses_with_its_message(block, parameters):
    expected = loader_error(block)
    law = re.search(r"type: (\w+)", block).group(1)
    with pytest.raises(safetwist.ConfigError) as error:
        safetwist.make_controller(law, safetwist.Planar3rLumped.paper(), parameters)
    assert re.sub(r" \(hint: .*\)$", "", str(error.value)) == expected
    assert isinstance(error.value, ValueError)


def test_a_parameter_error_names_its_key_and_entry():
    with pytest.raises(safetwist.ConfigError) as error:
        safetwist.controllers.adaptive_super_twisting(safetwist.Planar3rLumped.paper(),
                                                      alpha=[2.0, -1.0, 2.0])
    assert str(error.value) == "controller.alpha[2]: expected > 0, got -1"
    assert (error.value.key, error.value.index) == ("controller.alpha", 2)
    with pytest.raises(safetwist.ConfigError, match=r"controller.nope: unknown key"):
        safetwist.make_controller("pd", safetwist.Planar3rLumped.paper(), kp=1, kd=1, nope=1)
    with pytest.raises(safetwist.ConfigError, match=r"unknown controller type 'x' \(known: "):
        safetwist.make_controller("x", safetwist.Planar3rLumped.paper())
    with pytest.raises(TypeError, match="both"):
        safetwist.make_controller("pd", safetwist.Planar3rLumped.paper(), {"kp": 1}, kp=2, kd=1)


def test_scenario_parameters_round_trip_through_make_controller():
    # Every key of the scenario's law, complete; absent optional ones are None; a dict and
    # keywords give the same law.
    s = safetwist.load_scenario(PAPER, ["controller.gamma_min=0", "controller.c=[40, 50, 60]"])
    parameters = s.controller_parameters
    law = next(law for law in safetwist.tracking_laws() if law.name == s.controller_type)
    assert list(parameters) == law.schema.keys
    assert parameters["gamma_min"] == 0.0
    assert np.array_equal(parameters["c"], [40.0, 50.0, 60.0])
    defaults = law.schema.defaults(3)
    assert defaults["gamma_min"] is None and np.array_equal(defaults["c"], np.full(3, 50.0))
    arm = s.controller_model()
    by_dict = safetwist.make_controller(s.controller_type, arm, parameters)
    by_keywords = getattr(safetwist.controllers, s.controller_type)(arm, **parameters)
    _, a = closed_loop(by_dict, s, ticks=200)
    _, b = closed_loop(by_keywords, s, ticks=200)
    assert np.array_equal(a, b)


def test_safetwist_schema_json_is_what_python_sees():
    # `safetwist schema --format json` (the CLI) and the bindings read the same registries.
    import json
    import os
    import subprocess

    cli = os.environ.get("SAFETWIST_CLI", str(ROOT / "build" / "bin" / "safetwist"))
    reference = json.loads(subprocess.run([cli, "schema", "--format", "json"], check=True,
                                          capture_output=True, text=True).stdout)
    assert list(reference) == ["controller", "robot", "trajectory", "safety"]
    pairs = list(zip(reference["controller"]["entries"], safetwist.tracking_laws(),
                     strict=True))
    pairs += list(zip(reference["safety"]["entries"], safetwist.safety_stages(), strict=True))
    pairs += list(zip(reference["robot"]["entries"], safetwist.model_types(), strict=True))
    pairs += list(zip(reference["trajectory"]["entries"], safetwist.trajectory_types(),
                      strict=True))
    laws = safetwist.tracking_laws()
    for e, law in pairs:
        assert e["name"] == law.name
        assert (e["summary"], e["documentation"]) == (law.summary, law.documentation)
        assert [p["name"] for p in e["presets"]] == [p.name for p in getattr(law, "presets", [])]
        for p, spec in zip(e["parameters"], law.parameters, strict=True):
            assert (p["key"], p["shape"], p["presence"], p["bound"], p["unit"], p["text"]) == (
                spec.key, spec.shape, spec.presence, spec.bound, spec.unit, spec.text)
            default = spec.default
            assert p["default"] == (default.tolist() if hasattr(default, "tolist") else default)
    markdown = subprocess.run([cli, "schema", "controller"], check=True, capture_output=True,
                              text=True).stdout
    for law in laws:
        assert f"### `type: {law.name}`\n" in markdown
        assert law.schema.markdown_table() in markdown


def test_safetwist_schema_refuses_an_unknown_section():
    import os
    import subprocess

    cli = os.environ.get("SAFETWIST_CLI", str(ROOT / "build" / "bin" / "safetwist"))
    done = subprocess.run([cli, "schema", "controllers"], capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    assert "unknown schema kind 'controllers' (known: controller" in done.stderr


@pytest.mark.parametrize("stage", safetwist.safety_stages(), ids=lambda stage: stage.name)
def test_every_stage_builds_and_steps_from_python(stage):
    # Built from its example values, then from each preset's block as the loader reads it,
    # on the paper's arm and constraints; stepped along the paper's q_d (a reference stage)
    # or with the torque that drives the arm at rest toward a constraint (a torque stage).
    s = safetwist.load_scenario(PAPER)
    arm, constraints = s.controller_model(), s.constraints
    built = [getattr(safetwist.stages, stage.name)(arm, constraints, s.control_period,
                                                   **stage.schema.example(3))]
    for preset in stage.presets:
        preset_scenario = safetwist.load_scenario(PAPER, [f"safety={preset.block}"])
        assert preset_scenario.safety_method == stage.name, preset.name
        built.append(safetwist.make_stage(stage.name, arm, constraints, s.control_period,
                                          preset_scenario.safety_parameters))
    for built_stage in built:
        if stage.kind == "none":
            assert built_stage is None
            continue
        assert built_stage.type_name == stage.name and built_stage.dof == 3
        if stage.kind == "reference":
            assert isinstance(built_stage, safetwist.ReferenceStage)
            worst = -np.inf
            for k in range(2000):  # 3 s to 11 s of the paper's q_d, which leaves S at 7 s
                qr, _, _, status = built_stage.shape(*s.desired(3.0 + 0.004 * k))
                assert status == "ok", k
                worst = max(worst, max(float(c.w @ qr + c.b) for c in constraints))
            assert worst <= 1e-9, worst  # q_r keeps the hard constraints
        else:
            assert isinstance(built_stage, safetwist.TorqueStage)
            tau, status = built_stage.filter(np.zeros(3), np.zeros(3), np.full(3, 100.0))
            assert status == "ok" and np.all(np.isfinite(tau))


@pytest.mark.parametrize("block,parameters", [
    ("{method: cbf_qp, k0: 1000}", {"k0": 1000}),
    ("{method: cbf_qp, metric: fast}", {"metric": "fast"}),
    ("{method: cbf_qp, velocity_limit: [1, 0, 1]}", {"velocity_limit": [1, 0, 1]}),
    ("{method: reference_governor, velocity_recovery: 2}", {"velocity_recovery": 2}),
    ("{method: reference_shaping, k0: 1}", {"k0": 1}),
])
def test_make_stage_refuses_what_the_loader_refuses_with_its_message(block, parameters):
    expected = loader_error(block, "safety")
    method = re.search(r"method: (\w+)", block).group(1)
    s = safetwist.load_scenario(PAPER)
    with pytest.raises(safetwist.ConfigError) as error:
        safetwist.make_stage(method, s.controller_model(), s.constraints, s.control_period,
                             parameters)
    assert re.sub(r" \(hint: .*\)$", "", str(error.value)) == expected


@pytest.mark.parametrize("entry", safetwist.model_types(), ids=lambda entry: entry.name)
def test_every_model_type_builds_from_its_example(entry, monkeypatch):
    # The example names its files relative to the repository's root.
    monkeypatch.chdir(ROOT)
    robot = getattr(safetwist.models, entry.name)(**entry.example)
    assert isinstance(robot, safetwist.DynamicsModel)
    n = robot.dof
    if entry.dof_source == "fixed":
        assert n == entry.fixed_dof
    elif entry.dof_source == "list_length":
        assert n == len(entry.example[entry.dof_key])
    q = np.linspace(-0.5, 0.5, n)
    mass = robot.mass_matrix(q)
    assert np.array_equal(mass, mass.T) and np.all(np.linalg.eigvalsh(mass) > 0.0)
    tau = robot.inverse_dynamics(q, np.ones(n), np.ones(n))
    assert tau.shape == (n,) and np.all(np.isfinite(tau))


def test_a_model_from_the_registry_is_the_class_it_registers():
    theta = next(e for e in safetwist.model_types() if e.name == "planar3r_lumped").example["theta"]
    robot = safetwist.make_model("planar3r_lumped", theta=theta, viscous_friction=[0.1, 0.2, 0.3])
    paper = safetwist.Planar3rLumped(list(theta), np.array([0.1, 0.2, 0.3]))
    q, v = np.array([0.3, -0.2, 0.5]), np.array([1.0, -2.0, 0.5])
    assert np.array_equal(robot.mass_matrix(q), paper.mass_matrix(q))
    assert np.array_equal(robot.bias(q, v), paper.bias(q, v))


@pytest.mark.parametrize("entry", safetwist.trajectory_types(), ids=lambda entry: entry.name)
def test_every_trajectory_type_builds_from_its_example(entry, monkeypatch):
    monkeypatch.chdir(ROOT)
    n = entry.example_dof
    trajectory = getattr(safetwist.trajectories, entry.name)(n, **entry.example)
    assert isinstance(trajectory, safetwist.Trajectory) and trajectory.dof == n
    for t in np.linspace(0.0, 20.0, 41):
        for x in trajectory.sample(t):
            assert x.shape == (n,) and np.all(np.isfinite(x)), t


def test_a_trajectory_from_the_registry_is_the_scenarios():
    s = safetwist.load_scenario(PAPER, ["trajectory={type: paper, amplitude: [0.5, 0.25, 0.1]}"])
    trajectory = safetwist.make_trajectory("paper", 3, amplitude=[0.5, 0.25, 0.1])
    for t in np.linspace(0.0, 70.0, 701):
        for ours, theirs in zip(trajectory.sample(t), s.desired(t)):
            assert np.array_equal(ours, theirs), t


@pytest.mark.parametrize("section,block,build", [
    ("trajectory", "{type: paper, amplitude: [1, 2]}",
     lambda: safetwist.make_trajectory("paper", 3, amplitude=[1, 2])),
    ("trajectory", "{type: paper, amplitude: [0.1, 0.1, 0.1], half_cycles: 3}",
     lambda: safetwist.make_trajectory("paper", 3, amplitude=[0.1] * 3, half_cycles=3)),
    ("robot", "{type: planar3r_lumped, theta: [1, 2, 3]}",
     lambda: safetwist.make_model("planar3r_lumped", theta=[1, 2, 3])),
    ("robot", "{type: planar3r_lumped, theta: [1, 0, 1, 0, 0, 0]}",
     lambda: safetwist.make_model("planar3r_lumped", theta=[1, 0, 1, 0, 0, 0])),
])
def test_make_model_and_trajectory_refuse_what_the_loader_refuses(section, block, build):
    expected = loader_error(block, section)
    with pytest.raises(safetwist.ConfigError) as error:
        build()
    assert re.sub(r" \(hint: .*\)$", "", str(error.value)) == expected
