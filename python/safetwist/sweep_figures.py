"""Figures of a `safetwist sweep` (or merge) output directory (safetwist.plot draws them).

    python3 -m safetwist.plot SWEEP_DIR [OUTDIR]

reads SWEEP_DIR/runs.csv and writes into OUTDIR:
  sweep_max_constraint.png  histogram of max_constraint_value over the runs, the hard bound
                            (0) marked; the share of runs that held it in the title
  sweep_rms_error.png       distribution of rms_tracking_error: histogram and empirical CDF
Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_runs(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    columns = {}
    for j, name in enumerate(header):
        if name == "status":
            columns[name] = [r[j] for r in rows]
        else:
            columns[name] = np.array([float(r[j]) for r in rows])
    return columns


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    sweep_dir, out_dir = argv[1:]
    runs = load_runs(os.path.join(sweep_dir, "runs.csv"))
    n = len(runs["run"])
    if n == 0:
        print("no runs in " + sweep_dir, file=sys.stderr)
        return 1
    os.makedirs(out_dir, exist_ok=True)

    phi = runs["max_constraint_value"]
    held = np.mean(phi <= 0.0)
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.hist(phi, bins=min(50, max(5, n // 4)), color="C0", alpha=0.8)
    ax.axvline(0.0, color="k", lw=1.5, label="hard bound (0)")
    ax.set_xlabel("max_constraint_value = max over t, i of phi_i(q)")
    ax.set_ylabel("runs")
    ax.legend(fontsize=8)
    ax.set_title(f"{n} runs: hard constraints held in {100 * held:.1f} %", fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "sweep_max_constraint.png"), dpi=120)
    plt.close(fig)

    err = runs["rms_tracking_error"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].hist(err, bins=min(50, max(5, n // 4)), color="C2", alpha=0.8)
    axes[0].set_xlabel("rms_tracking_error [rad]")
    axes[0].set_ylabel("runs")
    ordered = np.sort(err)
    axes[1].step(ordered, np.arange(1, n + 1) / n, where="post", color="C2")
    axes[1].set_xlabel("rms_tracking_error [rad]")
    axes[1].set_ylabel("share of runs <= x")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{n} runs: rms tracking error, p50 {np.percentile(err, 50):.3g}, "
                 f"p95 {np.percentile(err, 95):.3g} rad", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "sweep_rms_error.png"), dpi=120)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
