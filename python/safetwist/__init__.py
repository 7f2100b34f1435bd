"""safetwist: safe adaptive super-twisting tracking control, from Python.

The C++ library through thin bindings (the extension module ``safetwist._safetwist``):
models, the controller, the safety layer, scenarios and runs. Arrays are numpy float64,
vectors of shape (n,) and matrices (n, n); errors from C++ arrive as
``safetwist.ConfigError`` (a ValueError) with the C++ message.
"""
import json as _json

# What the compiled extension provides, exported under the same names.
_EXPORTED = (
    "AdaptiveSuperTwisting",
    "AdaptiveSuperTwistingGains",
    "ConfigError",
    "DynamicsModel",
    "EngineError",
    "LinearConstraint",
    "MujocoModel",
    "Planar3rLumped",
    "PlanarArm",
    "ReferenceShaper",
    "Scenario",
    "TrackingController",
    "load_scenario",
    "load_scenario_from_string",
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
    if name in _EXPORTED:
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
