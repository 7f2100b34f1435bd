"""Draw the paper's four figures (method.md section 7) from a safetwist run (safetwist.plot
draws them from a run directory; main() takes the files).

    python3 -m safetwist.plot RUN_DIR [OUTDIR]

writes into OUTDIR:
  fig1_reference.png       q_r vs q_d per joint; shaded where q_d leaves the tightened set S
  fig2_constraint.png      s(q_d) and s(q) for each constrained direction, bounds dashed
  fig3_gamma.png           the adaptive gains gamma_i(t) (another law's gain: docs/scenario.md)
  fig4_tracking_error.png  e(t) = q - q_r per joint
  fig5_torque.png          tau(t) per joint (not in the paper; shows chattering)
and for a scenario with task-space barriers (summary.json "task_space"; safetwist.task_space_figures):
  fig_task_space_3d.png        the pieces' paths in 3-D with the obstacles (task_space.csv)
  fig_task_space_distance.png  each barrier's distance over time, margin dashed, violations red
(The printed paper swaps the captions of its Fig. 3 and Fig. 4; these files follow the
content.) Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import task_space_figures  # noqa: E402


# log.csv of older safetwist versions named q' and q_r' "dq" and "dqr": read as q_dot and qr_dot.
_OLD_PREFIXES = (("dqr", "qr_dot"), ("dq", "q_dot"))


def _current_name(name):
    for old, new in _OLD_PREFIXES:
        if name.startswith(old) and name[len(old):].isdigit():
            return new + name[len(old):]
    return name


def load_log(path):
    """log.csv as column name -> array; a log of an older safetwist (dq1, dqr1) reads with
    today's names (q_dot1, qr_dot1)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {_current_name(name): data[:, i] for i, name in enumerate(header)}


def block(log, prefix, n):
    return np.column_stack([log[f"{prefix}{i}"] for i in range(1, n + 1)])


def constraint_groups(constraints):
    """Group constraints by direction up to sign: each group is one plotted s = w^T q with an
    upper bound (from +w) and/or a lower bound (from -w)."""
    groups = []
    for c in constraints:
        w = np.asarray(c["w"], dtype=float)
        b = float(c["b"])
        tol = float(c.get("tolerance", 0.0))
        for g in groups:
            if np.allclose(w, g["w"]):
                g["upper"].append((-b, tol))
                break
            if np.allclose(w, -g["w"]):
                g["lower"].append((b, tol))
                break
        else:
            groups.append({"w": w, "upper": [(-b, tol)], "lower": []})
    return groups


def label_of(w):
    terms = []
    for i, wi in enumerate(w, start=1):
        if abs(wi) < 1e-12:
            continue
        coeff = "" if abs(abs(wi) - 1) < 1e-12 else f"{abs(wi):g} "
        sign = "-" if wi < 0 else "+"
        terms.append(f"{sign} {coeff}q{i}")
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else text


def shade(ax, t, mask, label=None):
    """Shade the intervals where mask is true."""
    if not mask.any():
        return
    edges = np.diff(mask.astype(int))
    starts = list(np.where(edges == 1)[0] + 1)
    ends = list(np.where(edges == -1)[0] + 1)
    if mask[0]:
        starts.insert(0, 0)
    if mask[-1]:
        ends.append(len(mask) - 1)
    for k, (s, e) in enumerate(zip(starts, ends)):
        ax.axvspan(t[s], t[e], color="0.85", zorder=0, label=label if k == 0 else None)


def per_joint_figure(t, values, name, unit, color, width, title, path):
    """One subplot per joint of values (ticks x n) against t."""
    n = values.shape[1]
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.0 * n + 0.6), squeeze=False)
    for i in range(n):
        ax = axes[i, 0]
        ax.plot(t, values[:, i], color, lw=width)
        ax.set_ylabel(f"{name}{i + 1} [{unit}]")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv):
    """main([prog, LOG.csv, SUMMARY.json, OUTDIR]): the figures of one run's files (and of
    task_space.csv beside LOG.csv, if there)."""
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    log_path, summary_path, out_dir = argv[1:]
    with open(summary_path) as f:
        summary = json.load(f)
    positions_path = os.path.join(os.path.dirname(log_path), "task_space.csv")
    positions = None
    if task_space_figures.has_task_space(summary) and os.path.isfile(positions_path):
        positions = task_space_figures.load_table(positions_path)
    return draw(load_log(log_path), summary, out_dir, positions)


def draw(log, summary, out_dir, task_space_positions=None):
    """The figures of a run: log maps log.csv's column names to arrays, summary is
    summary.json as a dict (what safetwist.run returns as 'log' and 'summary'). With
    task-space barriers in summary, also their distances, and given task_space_positions
    (task_space.csv as column name -> array) the pieces' paths in 3-D."""
    n = int(summary["dof"])
    t = log["t"]
    q, qd, qr = block(log, "q", n), block(log, "qd", n), block(log, "qr", n)
    e, gamma, tau = block(log, "e", n), block(log, "gamma", n), block(log, "tau", n)
    constraints = summary.get("constraints", [])
    os.makedirs(out_dir, exist_ok=True)
    controller = summary.get("controller", "adaptive_super_twisting")
    if controller == "adaptive_super_twisting":
        gamma_min = summary.get("gains", {}).get("gamma_min")
        law = "law as printed" if gamma_min is None else f"gamma >= {gamma_min:g}"
    else:
        law = controller
    title = f"{summary['scenario']} (safety: {summary['safety']}, {law})"

    # Where q_d leaves the tightened set S: s_i(q_d) = w_i^T q_d + b_i + delta_i > 0.
    outside = np.zeros(len(t), dtype=bool)
    for c in constraints:
        w = np.asarray(c["w"], dtype=float)
        outside |= qd @ w + float(c["b"]) + float(c.get("tolerance", 0.0)) > 0

    # Fig. 1: q_r vs q_d.
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.2 * n + 0.6), squeeze=False)
    for i in range(n):
        ax = axes[i, 0]
        shade(ax, t, outside, "q_d outside S")
        ax.plot(t, qd[:, i], "k--", lw=1.0, label=f"q_d{i + 1}")
        ax.plot(t, qr[:, i], "C0", lw=1.2, label=f"q_r{i + 1}")
        ax.set_ylabel(f"joint {i + 1} [rad]")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Fig. 1: shaped reference q_r vs desired q_d — {title}")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig1_reference.png"), dpi=120)
    plt.close(fig)

    # Fig. 2: s(q_d) and s(q), bounds dashed; then each workspace half-plane's phi column.
    groups = constraint_groups(constraints)
    workspace = summary.get("workspace", [])
    rows = max(1, len(groups) + len(workspace))
    fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(8, 2.6 * rows + 0.6), squeeze=False)
    for j, plane in enumerate(workspace):
        ax = axes[len(groups) + j, 0]
        phi = log[f"phi{len(constraints) + j + 1}"]
        ax.plot(t, phi, "C3", lw=1.2, label="n^T p(q) - d (tip against the half-plane)")
        ax.axhline(0.0, color="k", ls=":", lw=1.2)
        tol = float(plane.get("tolerance", 0.0)) / max(np.hypot(*plane["normal"]), 1e-300)
        if tol > 0:
            ax.axhline(-tol, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel("workspace [m]")
        ax.legend(loc="lower right", fontsize=8)
        ax.grid(alpha=0.3)
    if not groups and not workspace:
        axes[0, 0].text(0.5, 0.5, "no constraints", ha="center", transform=axes[0, 0].transAxes)
    for g, group in enumerate(groups):
        ax = axes[g, 0]
        w = group["w"]
        name = label_of(w)
        ax.plot(t, qd @ w, "k--", lw=1.0, label=f"s(q_d) = {name}")
        ax.plot(t, q @ w, "C3", lw=1.2, label="s(q)")
        for bound, tol in group["upper"]:
            ax.axhline(bound, color="k", ls=":", lw=1.2)
            if tol > 0:
                ax.axhline(bound - tol, color="0.5", ls=":", lw=0.8)
        for bound, tol in group["lower"]:
            ax.axhline(bound, color="k", ls=":", lw=1.2)
            if tol > 0:
                ax.axhline(bound + tol, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel("s [rad]")
        ax.legend(loc="upper right", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Fig. 2: constraint function, hard bounds dotted — {title}\n"
                 f"max phi(q) = {summary['max_constraint_value']:.4g} (<= 0: held)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig2_constraint.png"), dpi=120)
    plt.close(fig)

    # Fig. 3: adaptive gains.
    fig, ax = plt.subplots(figsize=(8, 3.2))
    for i in range(n):
        ax.plot(t, gamma[:, i], lw=1.2, label=f"gamma{i + 1}")
    ax.set_xlabel("t [s]")
    # For other laws these columns hold their switching / integral gain (docs/scenario.md).
    ax.set_ylabel("gamma" if controller in ("adaptive_super_twisting", "super_twisting")
                  else "gain of the law")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Fig. 3: adaptive gains — {title}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig3_gamma.png"), dpi=120)
    plt.close(fig)

    # Fig. 4: tracking error; Fig. 5: torque.
    per_joint_figure(t, e, "e", "rad", "C2", 1.0,
                     f"Fig. 4: tracking error e = q - q_r — {title}\n"
                     f"rms (t >= {summary['settle_time']:g} s) = "
                     f"{summary['rms_tracking_error']:.3g} rad",
                     os.path.join(out_dir, "fig4_tracking_error.png"))
    per_joint_figure(t, tau, "tau", "N m", "C4", 0.8, f"Torque — {title}",
                     os.path.join(out_dir, "fig5_torque.png"))
    task_space_figures.draw(log, summary, task_space_positions, out_dir, title)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
