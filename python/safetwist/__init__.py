"""safetwist: safe adaptive super-twisting tracking control, from Python.

The C++ library through thin bindings (the extension module ``safetwist._safetwist``):
models, the controller, the safety layer, scenarios and runs. Arrays are numpy float64,
vectors of shape (n,) and matrices (n, n); errors from C++ arrive as
``safetwist.ConfigError`` (a ValueError) with the C++ message.
"""
import json as _json

try:
    from ._safetwist import (  # noqa: F401
        AdaptiveSuperTwisting,
        AdaptiveSuperTwistingGains,
        ConfigError,
        DynamicsModel,
        LinearConstraint,
        MujocoModel,
        Planar3rLumped,
        ReferenceShaper,
        Scenario,
        load_scenario,
        load_scenario_from_string,
    )
    from ._safetwist import run as _run
except ImportError as _extension_error:  # noqa: F841
    # Without the compiled extension (the source tree's python/, as the CLI uses it for its
    # figures) the pure-Python modules still work: safetwist.plot. Everything else says
    # how to get the extension.
    _missing = str(_extension_error)

    _EXTENSION_NAMES = {"AdaptiveSuperTwisting", "AdaptiveSuperTwistingGains", "ConfigError",
                        "DynamicsModel", "LinearConstraint", "MujocoModel", "Planar3rLumped",
                        "ReferenceShaper", "Scenario", "load_scenario",
                        "load_scenario_from_string", "_run"}

    def __getattr__(name):
        if name not in _EXTENSION_NAMES:  # e.g. a submodule being imported
            raise AttributeError(name)
        raise ImportError(f"safetwist.{name} needs the compiled extension safetwist._safetwist "
                          f"({_missing}): build it with `make python` and use "
                          "PYTHONPATH=build/python, or install it (README, Python)")

    def _run(scenario):  # noqa: F811  (run() below: the same message)
        __getattr__("_run")

    def load_scenario_from_string(text, name, overrides=()):  # noqa: F811
        __getattr__("load_scenario_from_string")


def scenario_from_dict(spec, name="python", overrides=()):
    """A Scenario from a dict with the keys of a scenario file (docs/scenario.md).

    The dict is handed to the same loader as a file (as JSON, which is YAML), so every key is
    validated the same way; relative file names resolve against the working directory.
    """
    return load_scenario_from_string(_json.dumps(spec), name, list(overrides))


def run(scenario):
    """Runs a Scenario as ``safetwist run`` does, without writing files.

    Returns a dict: ``log`` (column name of log.csv -> (ticks,) float64 array, the same
    values), ``summary`` (summary.json as a dict), ``summary_json`` (its text), ``status``
    ('ok' or why the run stopped) and ``stop_reason``.
    """
    result = _run(scenario)
    result["summary"] = _json.loads(result["summary_json"])
    return result
