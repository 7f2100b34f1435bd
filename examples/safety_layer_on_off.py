"""The paper's scenario built in Python (no YAML file), run with and without its safety layer.

    PYTHONPATH=build/python /usr/bin/python3 examples/safety_layer_on_off.py [--out DIR] [--duration S]

Builds the scenario as a dict (the keys of docs/scenario.md), runs it twice through the
C++ library, once with reference shaping (the paper's safety layer) and once without, and
plots the constrained quantity s(q) = q1 + q2 + q3 of both runs against the bound |s| <= 3,
with the figures of each run (safetwist.plot). Writes into DIR (default out/examples).
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import safetwist  # noqa: E402
import safetwist.plot  # noqa: E402


def paper_scenario(duration, safety_method):
    """Section 5 of the paper: a planar 3R arm tracking a sinusoid that leaves the set
    |q1 + q2 + q3| <= 3 (tightened by 0.1), under a sinusoidal disturbance."""
    return {
        "name": f"paper-{safety_method}",
        "duration": duration,
        "control_rate": 1000.0,
        "integrator": {"method": "rk4", "substeps": 1},
        "robot": {"type": "planar3r_lumped",
                  "theta": [1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047],
                  "viscous_friction": 2.6e-4},
        # the authors' crude controller model: constant inertia, the true bias
        "controller_model": {"type": "constant_inertia", "inertia": [0.8, 0.5, 0.35]},
        "initial_state": {"q": [0, 0, 0], "q_dot": [0, 0, 0]},
        "trajectory": {"type": "paper", "amplitude": [1.5, 0.6, 0.9], "start": 3.0,
                       "omega": np.pi / 8},
        "controller": {"type": "adaptive_super_twisting", "c": 50, "alpha": 2, "rho": 50,
                       "kappa": 0.01, "sigma0": 0.2, "gamma0": 0, "gamma_min": 0},
        "constraints": [{"w": [1, 1, 1], "b": -3, "tolerance": 0.1},
                        {"w": [-1, -1, -1], "b": -3, "tolerance": 0.1}],
        "safety": {"method": safety_method},
        "disturbance": {"sines": [{"amplitude": [0.3, 0.2, 0.1], "omega": [2, 4, 3]}]},
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/examples")
    parser.add_argument("--duration", type=float, default=40.0)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    runs = {}
    for method in ("reference_shaping", "none"):
        scenario = safetwist.scenario_from_dict(paper_scenario(args.duration, method))
        runs[method] = safetwist.run(scenario)
        safetwist.plot.plot_run(runs[method], os.path.join(args.out, method))
        m = runs[method]["summary"]
        print(f"{method:18s} max phi(q) = {m['max_constraint_value']:+.4f}  "
              f"violation time = {m['violation_time']:.2f} s  "
              f"rms error = {m['rms_tracking_error']:.4f} rad")

    fig, ax = plt.subplots(figsize=(9, 4))
    for method, color in (("none", "C3"), ("reference_shaping", "C0")):
        log = runs[method]["log"]
        ax.plot(log["t"], log["q1"] + log["q2"] + log["q3"], color=color, lw=1.2,
                label=f"s(q), safety: {method}")
    log = runs["none"]["log"]
    ax.plot(log["t"], log["qd1"] + log["qd2"] + log["qd3"], color="0.2", ls=":", lw=1.5,
            label="s(q_d), the desired motion")
    for bound in (3.0, -3.0):
        ax.axhline(bound, color="k", ls="--", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("s = q1 + q2 + q3 [rad]")
    ax.set_title("The paper's scenario with and without its safety layer (bound |s| <= 3)")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(args.out, "safety_layer_on_off.png")
    fig.savefig(path, dpi=120)
    print(f"figures in {args.out}/ ({path} and one folder per run)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
