"""safetwist: safe adaptive super-twisting tracking control, from Python.

The C++ library through thin bindings (the extension module ``safetwist._safetwist``):
models, the controller, the safety layer, scenarios and runs. Arrays are numpy float64,
vectors of shape (n,) and matrices (n, n); errors from C++ arrive as
``safetwist.ConfigError`` (a ValueError) with the C++ message.

The registries of the C++ library are here too: ``tracking_laws()`` lists every registered
tracking law with its documentation and parameter schema, ``make_controller(type, model,
**parameters)`` builds any of them, and ``safetwist.controllers`` holds one callable per law
whose docstring and signature are generated from the same text as docs/scenario.md; the
same for safety stages (``safety_stages()``, ``make_stage``, ``safetwist.stages``), robot
models (``model_types()``, ``make_model``, ``safetwist.models``) and trajectories
(``trajectory_types()``, ``make_trajectory``, ``safetwist.trajectories``).
"""
import inspect as _inspect
import json as _json
import sys as _sys
import textwrap as _textwrap
import types as _types

# What the compiled extension provides, exported under the same names.
_EXPORTED = (
    "AdaptiveSuperTwisting",
    "AdaptiveSuperTwistingGains",
    "ConfigError",
    "DynamicsModel",
    "EngineError",
    "LawPreset",
    "LinearConstraint",
    "ModelType",
    "MujocoModel",
    "Parameter",
    "ParameterSchema",
    "Planar3rLumped",
    "PlanarArm",
    "ReferenceShaper",
    "ReferenceStage",
    "SafetyStage",
    "Scenario",
    "StagePreset",
    "TorqueStage",
    "TrackingController",
    "TrackingLaw",
    "Trajectory",
    "TrajectoryType",
    "load_scenario",
    "load_scenario_from_string",
    "model_types",
    "safety_stages",
    "tracking_laws",
    "trajectory_types",
)

try:
    from . import _safetwist
except ImportError as _error:
    # Without the compiled extension (the source tree's python/, as the CLI uses it for its
    # figures) the pure-Python modules still work: safetwist.plot. Everything else says
    # how to get the extension.
    _safetwist = None
    _missing = str(_error)
else:
    # The version of the C++ library the extension was built from: project(VERSION) of
    # CMakeLists.txt, as `safetwist --version` prints it and the package metadata has it.
    __version__ = _safetwist.__version__
    # MujocoModel only in a build with MuJoCo (SAFETWIST_WITH_MUJOCO).
    globals().update(
        {_name: getattr(_safetwist, _name) for _name in _EXPORTED if hasattr(_safetwist, _name)}
    )


def _extension(name):
    """The compiled extension, for `name`; ImportError saying how to build it if missing."""
    if _safetwist is None:
        raise ImportError(f"safetwist.{name} needs the compiled extension safetwist._safetwist "
                          f"({_missing}): build it with `make python` and use "
                          "PYTHONPATH=build/python, or install it (README, Python)")
    return _safetwist


def __getattr__(name):
    # Only reached for names not defined: the exports when the extension is missing (and
    # submodules being imported, which must see AttributeError).
    if name in _EXPORTED or name == "__version__":
        _extension(name)
    raise AttributeError(name)


def scenario_from_dict(spec, name="python", overrides=()):
    """A Scenario from a dict with the keys of a scenario file (docs/scenario.md).

    The dict is handed to the same loader as a file (as JSON, which is YAML), so every key is
    validated the same way; relative file names resolve against the working directory.
    """
    return _extension("scenario_from_dict").load_scenario_from_string(
        _json.dumps(spec), name, list(overrides))


def run(scenario):
    """Runs a Scenario as ``safetwist run`` does, without writing files.

    Returns a dict: ``log`` (column name of log.csv -> (ticks,) float64 array, the same
    values), ``summary`` (summary.json as a dict), ``summary_json`` (its text), ``status``
    ('ok' or why the run stopped) and ``stop_reason``. Raises safetwist.EngineError (a
    RuntimeError) if MuJoCo reported an internal error during the run (the CLI's exit 1).
    """
    result = _extension("run").run(scenario)
    result["summary"] = _json.loads(result["summary_json"])
    return result


def _table(csv_text):
    """A CSV text as column name -> numpy float64 array, or a list of str for a column that
    is not numeric (status, method)."""
    import csv
    import io

    import numpy as np

    rows = list(csv.reader(io.StringIO(csv_text)))
    header, body = rows[0], rows[1:]
    table = {}
    for j, name in enumerate(header):
        values = [r[j] for r in body]
        try:
            table[name] = np.array([float(v) for v in values])
        except ValueError:
            table[name] = values
    return table


def compare(scenario, methods=(), overrides=(), logs=False):
    """Runs methods (CONTROLLER+SAFETY names; empty: the default list) on a scenario file
    path or a scenario dict, as ``safetwist compare`` does, without files.

    Returns a dict: ``table`` (comparison.csv as column -> array, one entry per method),
    ``comparison_csv`` (its text), ``methods`` (name -> ``summary`` dict, ``status``, and
    with logs=True ``log`` columns as in run()).
    """
    if isinstance(scenario, dict):
        result = _extension("compare").compare_from_string(
            _json.dumps(scenario), scenario.get("name", "python"), list(methods),
            list(overrides), logs)
    else:
        result = _extension("compare").compare(str(scenario), list(methods), list(overrides),
                                               logs)
    result["table"] = _table(result["comparison_csv"])
    for entry in result["methods"].values():
        entry["summary"] = _json.loads(entry["summary_json"])
    return result


def sweep(scenario, runs, seed=0, jobs=1):
    """N runs of a Scenario with its uncertainty block's draws, as ``safetwist sweep``.

    Returns a dict: ``runs`` (runs.csv as column -> array), ``runs_csv`` and
    ``summary_json`` (the CLI's texts), ``summary`` (the latter as a dict).
    """
    result = _extension("sweep").sweep(scenario, runs, seed, jobs)
    result["runs"] = _table(result["runs_csv"])
    result["summary"] = _json.loads(result["summary_json"])
    return result


def _merged(parameters, keywords):
    """One dict of parameters from a dict (or None) and keyword arguments; a key given both
    ways is a TypeError."""
    merged = dict(parameters or {})
    twice = sorted(merged.keys() & keywords.keys())
    if twice:
        raise TypeError(f"parameter(s) given both in the dict and as keywords: {', '.join(twice)}")
    merged.update(keywords)
    return merged


def make_controller(type, model, parameters=None, /, **keywords):
    """A registered tracking law of ``type`` (``controller.type``) on a copy of ``model`` (a
    DynamicsModel), with its parameters given as a dict and/or keyword arguments.

    The parameters are validated by the law's schema as the scenario loader validates a
    ``controller`` block: omitted ones take their defaults, one number stands for all joints
    where a parameter is per joint, None means absent (an optional parameter). A bad value
    raises safetwist.ConfigError naming the key (``controller.KEY``, as the loader does; the
    error's ``key`` and ``index`` attributes say which). The result is a TrackingController,
    stepped with ``step(q, q_dot, qr, qr_dot, qr_ddot, dt)``.

    The registered types:
    """
    return _extension("make_controller")._make_controller(type, model,
                                                          _merged(parameters, keywords))


def _parameter_line(p):
    """How a docstring lists one parameter: its key, shape, bound, unit and fallback."""
    if p.presence == "required":
        fallback = "required"
    elif p.presence == "optional":
        fallback = "optional (None or omitted: absent)"
    else:
        default = p.default
        fallback = "default " + (repr(default) if isinstance(default, str) else
                                 str(getattr(default, "tolist", lambda: default)()))
    return f"{p.key}: {p.describe()}; {fallback}"


def _docstring(entry, section, call):
    """An entry's docstring from its registered text: summary, documentation, parameters."""
    wrap = _textwrap.TextWrapper(width=88, break_long_words=False, break_on_hyphens=False)
    lines = wrap.wrap(f"{call}: {entry.summary}.") + [""]
    lines += wrap.wrap(entry.documentation) + [""]
    if entry.parameters:
        lines.append(f"Keyword arguments (``{section}.KEY`` in a scenario file):")
        for p in entry.parameters:
            lines.append("    " + _parameter_line(p))
            lines += ["        " + line for line in wrap.wrap(p.text)]
    else:
        lines.append("No parameters.")
    presets = getattr(entry, "presets", ())
    if presets:
        lines += ["", "Presets of ``safetwist compare``:"]
        for preset in presets:
            lines.append(f"    {preset.name}")
            lines += ["        " + line for line in wrap.wrap(preset.text)]
    return "\n".join(lines) + "\n"


def _signature(entry, leading):
    """(leading..., /, *, key=default, ...): the entry's parameters as keyword-only arguments
    after the factory's own positional ones, `leading` as (name, default) pairs."""
    positional = _inspect.Parameter.POSITIONAL_ONLY
    parameters = [_inspect.Parameter(name, positional, default=default)
                  for name, default in leading]
    for p in entry.parameters:
        default = {"required": _inspect.Parameter.empty, "optional": None}.get(p.presence,
                                                                               p.default)
        parameters.append(_inspect.Parameter(p.key, _inspect.Parameter.KEYWORD_ONLY,
                                             default=default))
    return _inspect.Signature(parameters)


_REQUIRED = _inspect.Parameter.empty


def _generated_module(name, doc, entries, factory, leading, section, selector):
    """A submodule safetwist.NAME with one callable per registered entry, named as the
    entry: NAME.ENTRY(*leading, **parameters) is factory(ENTRY, *leading, parameters). Its
    docstring and signature come from the entry's registered text and schema."""
    module = _types.ModuleType(f"{__name__}.{name}", doc)
    for entry in entries:
        def build(*arguments, _name=entry.name, **parameters):
            if len(arguments) > len(leading):
                raise TypeError(f"{name}.{_name}() takes at most {len(leading)} positional "
                                f"arguments ({len(arguments)} given)")
            values = list(arguments) + [default for _, default in leading[len(arguments):]]
            missing = [n for (n, _), v in zip(leading, values) if v is _REQUIRED]
            if missing:
                raise TypeError(f"{name}.{_name}() missing argument(s): {', '.join(missing)}")
            return factory(_name, *values, parameters)
        build.__name__ = build.__qualname__ = entry.name
        build.__module__ = module.__name__
        build.__doc__ = _docstring(entry, section, f"``{selector}: {entry.name}``")
        build.__signature__ = _signature(entry, leading)
        build.entry = entry
        setattr(module, entry.name, build)
    module.__all__ = [entry.name for entry in entries]
    _sys.modules[module.__name__] = module
    return module


def make_model(type, parameters=None, /, **keywords):
    """A robot model of a registered ``type`` (``robot.type``) with its parameters as a dict
    and/or keyword arguments, validated as the scenario loader validates a ``robot`` block
    (safetwist.ConfigError naming ``robot.KEY``); relative file names resolve against the
    working directory. Returns a DynamicsModel (inverse_dynamics, mass_matrix, bias,
    forward_dynamics).

    The registered types:
    """
    return _extension("make_model")._make_model(type, _merged(parameters, keywords))


def make_trajectory(type, dof, parameters=None, /, **keywords):
    """A desired motion of a registered ``type`` (``trajectory.type``) for ``dof`` joints,
    with its parameters as a dict and/or keyword arguments, validated as the scenario loader
    validates a ``trajectory`` block (safetwist.ConfigError naming ``trajectory.KEY``);
    relative file names resolve against the working directory. Returns a Trajectory
    (``sample(t)`` -> q_d, q_d', q_d'').

    The registered types:
    """
    return _extension("make_trajectory")._make_trajectory(type, int(dof),
                                                          _merged(parameters, keywords))


def make_stage(method, model, constraints=(), control_period=0.001, parameters=None, /,
               **keywords):
    """A registered safety stage of ``method`` (``safety.method``) for the joints of
    ``model`` (a DynamicsModel, copied by a stage that needs it), keeping ``constraints`` (a
    list of LinearConstraint), at ``control_period`` [s]; its parameters as a dict and/or
    keyword arguments, validated as the scenario loader validates a ``safety`` block
    (safetwist.ConfigError naming ``safety.KEY``).

    Returns a ReferenceStage (``shape(qd, qd_dot, qd_ddot)`` -> q_r, q_r', q_r'', status),
    a TorqueStage (``filter(q, q_dot, tau_nominal)`` -> tau, status) or None for ``none``.
    The workspace barriers of a scenario are not part of it (build the scenario for those).

    The registered methods:
    """
    return _extension("make_stage")._make_stage(method, model, list(constraints),
                                                float(control_period),
                                                _merged(parameters, keywords))


if _safetwist is not None:
    make_controller.__doc__ += "".join(
        f"\n        {law.name}: {law.summary}" for law in _safetwist.tracking_laws()) + "\n"
    controllers = _generated_module(
        "controllers",
        "One callable per registered tracking law: ``controllers.TYPE(model, **parameters)`` is "
        "``make_controller(TYPE, model, **parameters)``, documented from the law's registered "
        "text.",
        _safetwist.tracking_laws(), make_controller, [("model", _REQUIRED)], "controller",
        "controller.type")
    make_model.__doc__ += "".join(
        f"\n        {entry.name}: {entry.summary}" for entry in _safetwist.model_types()) + "\n"
    models = _generated_module(
        "models",
        "One callable per registered robot model type: ``models.TYPE(**parameters)`` is "
        "``make_model(TYPE, **parameters)``, documented from the type's registered text.",
        _safetwist.model_types(), make_model, [], "robot", "robot.type")
    make_trajectory.__doc__ += "".join(
        f"\n        {entry.name}: {entry.summary}"
        for entry in _safetwist.trajectory_types()) + "\n"
    trajectories = _generated_module(
        "trajectories",
        "One callable per registered trajectory type: ``trajectories.TYPE(dof, "
        "**parameters)`` is ``make_trajectory(TYPE, dof, **parameters)``, documented from the "
        "type's registered text.",
        _safetwist.trajectory_types(), make_trajectory, [("dof", _REQUIRED)], "trajectory",
        "trajectory.type")
    make_stage.__doc__ += "".join(
        f"\n        {stage.name} ({stage.kind}): {stage.summary}"
        for stage in _safetwist.safety_stages()) + "\n"
    stages = _generated_module(
        "stages",
        "One callable per registered safety stage: ``stages.METHOD(model, constraints, "
        "control_period, **parameters)`` is ``make_stage(METHOD, ...)``, documented from the "
        "stage's registered text.",
        _safetwist.safety_stages(), make_stage,
        [("model", _REQUIRED), ("constraints", ()), ("control_period", 0.001)], "safety",
        "safety.method")
