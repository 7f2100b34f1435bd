"""Overlay figures of a `safetwist compare` output directory (safetwist.plot draws them).

    python3 -m safetwist.plot COMPARE_DIR [OUTDIR]

reads COMPARE_DIR/comparison.csv and COMPARE_DIR/methods/<method>/{trace.csv,summary.json}
and writes into OUTDIR:
  compare_constraint.png  max_i phi_i(q(t)) of each method against the hard bound 0 and the
                          tightened bound -delta (top: whole run; bottom: near the bound)
  compare_torque.png      tau_i(t) of each method, per joint, in a window around the first
                          time q_d leaves the tightened set (where the methods differ most)
  compare_error.png       ||q - q_r||(t) of each method (log scale)
For a scenario with task-space barriers (safetwist.task_space_figures), with `compare --logs`
(each method's log.csv) it also writes
  compare_task_space_distance.png  per barrier, each method's distance, the margin dashed
and compare_task_space_3d.png where every method's directory holds task_space.csv (the CLI
writes none there: draw the 3-D comparison from run directories with
`python3 -m safetwist.plot --task-space-compare RUN_DIR RUN_DIR... OUT.png`).
With `compare --runs N` (each method has runs.csv instead of trace.csv) it writes instead:
  compare_sweep.png       per method, the distribution over the runs of max_constraint_value
                          (bound 0 marked) and of rms_safe_tracking_error (box plots)
Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .run_figures import load_log as load_trace  # noqa: E402  (same CSV layout)
from .sweep_figures import load_runs  # noqa: E402  (runs.csv has a status column)
from . import task_space_figures  # noqa: E402


def load_methods(compare_dir):
    with open(os.path.join(compare_dir, "comparison.csv")) as f:
        names = [row["method"] for row in csv.DictReader(f)]
    methods = []
    for name in names:
        d = os.path.join(compare_dir, "methods", name)
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        methods.append((name, load_trace(os.path.join(d, "trace.csv")), summary))
    return methods


def styles(count):
    cmap = plt.get_cmap("tab10" if count <= 10 else "tab20")
    dashes = ["-", "--", "-.", ":"]
    return [(cmap(k % cmap.N), dashes[(k // 10) % len(dashes)]) for k in range(count)]


def tolerance(summary):
    tols = [float(c.get("tolerance", 0.0)) for c in summary.get("constraints", [])]
    return max(tols) if tols else 0.0


def constraint_figure(methods, path):
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    first = methods[0][1]
    delta = tolerance(methods[0][2])
    for ax in axes:
        ax.plot(first["t"], first["phi_desired_max"], color="0.6", lw=1.0, label="desired q_d")
        ax.axhline(0.0, color="k", lw=1.2, label="hard bound (0)")
        if delta > 0:
            ax.axhline(-delta, color="k", lw=0.8, ls="--", label=f"tightened (-{delta:g})")
        for (name, trace, _), (color, dash) in zip(methods, styles(len(methods))):
            ax.plot(trace["t"], trace["phi_max"], color=color, ls=dash, lw=0.9, label=name)
        ax.grid(alpha=0.3)
        ax.set_ylabel("max_i phi_i(q)")
    worst = max(float(np.max(trace["phi_max"])) for _, trace, _ in methods)
    axes[1].set_ylim(-max(3 * delta, 0.05), max(0.02, min(worst, 3 * max(delta, 0.05))) * 1.2)
    axes[1].set_title("near the bound", fontsize=9)
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize=7, ncol=2, loc="upper right")
    fig.suptitle("Constraint value of each method (<= 0: the hard constraints hold)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def torque_window(trace, delta):
    t = trace["t"]
    leaving = np.where(trace["phi_desired_max"] > -delta)[0]
    start = t[leaving[0]] - 1.0 if len(leaving) else min(1.0, t[-1])
    return max(start, t[0]), min(max(start, t[0]) + 4.0, t[-1])


def torque_figure(methods, path):
    first = methods[0][1]
    n = sum(1 for key in first if key.startswith("tau"))
    lo, hi = torque_window(first, tolerance(methods[0][2]))
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.2 * n + 0.8), sharex=True, squeeze=False)
    for (name, trace, _), (color, dash) in zip(methods, styles(len(methods))):
        window = (trace["t"] >= lo) & (trace["t"] <= hi)
        for i in range(n):
            axes[i, 0].plot(trace["t"][window], trace[f"tau{i + 1}"][window], color=color, ls=dash,
                            lw=0.8, label=name if i == 0 else None)
    for i in range(n):
        axes[i, 0].set_ylabel(f"tau{i + 1} [N m]")
        axes[i, 0].grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7, ncol=2, loc="upper right")
    fig.suptitle(f"Torque of each method, t in [{lo:g}, {hi:g}] s (every tick)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def error_figure(methods, path):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for (name, trace, _), (color, dash) in zip(methods, styles(len(methods))):
        ax.semilogy(trace["t"], np.maximum(trace["error_norm"], 1e-9), color=color, ls=dash,
                    lw=0.8, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("||q - q_r|| [rad]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=2, loc="lower right")
    ax.set_title("Tracking error of each method against its own reference q_r", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def sweep_figure(compare_dir, names, path):
    data = [load_runs(os.path.join(compare_dir, "methods", name, "runs.csv")) for name in names]
    fig, axes = plt.subplots(1, 2, figsize=(12, 0.45 * len(names) + 2), sharey=True)
    positions = np.arange(len(names))
    for ax, key, label in ((axes[0], "max_constraint_value", "max_i phi_i(q) (<= 0: held)"),
                           (axes[1], "rms_safe_tracking_error", "rms error to q_d* [rad]")):
        ax.boxplot([d[key] for d in data], positions=positions, vert=False, widths=0.6)
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
    axes[0].axvline(0.0, color="k", lw=1.2)
    axes[1].set_xscale("log")
    axes[0].set_yticks(positions)
    axes[0].set_yticklabels(names, fontsize=7)
    fig.suptitle(f"{len(data[0]['run'])} runs per method", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    compare_dir, out_dir = argv[1:]
    with open(os.path.join(compare_dir, "comparison.csv")) as f:
        names = [row["method"] for row in csv.DictReader(f)]
    if names and os.path.exists(os.path.join(compare_dir, "methods", names[0], "runs.csv")):
        os.makedirs(out_dir, exist_ok=True)
        sweep_figure(compare_dir, names, os.path.join(out_dir, "compare_sweep.png"))
        return 0
    methods = load_methods(compare_dir)
    if not methods:
        print("no methods in " + compare_dir, file=sys.stderr)
        return 1
    os.makedirs(out_dir, exist_ok=True)
    constraint_figure(methods, os.path.join(out_dir, "compare_constraint.png"))
    torque_figure(methods, os.path.join(out_dir, "compare_torque.png"))
    error_figure(methods, os.path.join(out_dir, "compare_error.png"))
    task_space_comparison(compare_dir, methods, out_dir)
    return 0


def task_space_comparison(compare_dir, methods, out_dir):
    """The task-space figures of a comparison whose methods have full logs (--logs); none
    without task-space barriers or without the logs. Returns the file names written."""
    if not all(task_space_figures.has_task_space(summary) for _, _, summary in methods):
        return []
    runs = []
    for name, _, summary in methods:
        d = os.path.join(compare_dir, "methods", name)
        if not os.path.isfile(os.path.join(d, "log.csv")):
            return []
        positions = os.path.join(d, "task_space.csv")
        runs.append((name, load_trace(os.path.join(d, "log.csv")), summary,
                     task_space_figures.load_table(positions) if os.path.isfile(positions)
                     else None))
    written = ["compare_task_space_distance.png"]
    task_space_figures.compare_distance_figure([r[:3] for r in runs],
                                               os.path.join(out_dir, written[0]))
    if all(r[3] is not None and "pieces" in r[2]["task_space"] for r in runs):
        written.append("compare_task_space_3d.png")
        task_space_figures.compare_scene_figure(runs, os.path.join(out_dir, written[1]))
    return written


if __name__ == "__main__":
    sys.exit(main(sys.argv))
