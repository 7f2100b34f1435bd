"""Figures of any safetwist output directory, or of a run made from Python.

    python3 -m safetwist.plot DIR [OUTDIR]
    python3 -m safetwist.plot --task-space-compare RUN_DIR RUN_DIR [RUN_DIR...] OUT.png

DIR is what `safetwist run`, `compare`, `sweep` or `merge` wrote. The kind is told by its
files: log.csv + summary.json (a run: the paper's Figs. 1-4 and the torque), comparison.csv
(a comparison: overlays, or box plots with --runs), runs.csv (a sweep: histograms). The
figures go to OUTDIR, by default DIR/figures. The CLI draws its figures with this module.

--task-space-compare draws runs of one scenario with task-space barriers (e.g. with
`--set safety.method=none` and with a safety stage) into one figure OUT.png: each run's
pieces' paths in 3-D with the obstacles, side by side, and every run's distance per barrier
(safetwist.task_space_figures).

From Python, ``plot_run(safetwist.run(scenario), OUTDIR)`` draws a run that never touched
the disk. Needs numpy and matplotlib only (Debian: python3-numpy, python3-matplotlib), not
the compiled extension.
"""
import os
import sys

from . import compare_figures, run_figures, sweep_figures, task_space_figures


def kind_of(directory):
    """'run', 'compare' or 'sweep' from the files in directory; ValueError if none fits."""
    has = lambda name: os.path.isfile(os.path.join(directory, name))  # noqa: E731
    if has("comparison.csv"):
        return "compare"
    if has("runs.csv"):
        return "sweep"
    if has("log.csv") and has("summary.json"):
        return "run"
    raise ValueError(f"{directory}: expected a safetwist output directory (log.csv and "
                     "summary.json, comparison.csv, or runs.csv), found none of them")


def plot(directory, out_dir=None):
    """Draws the figures of an output directory into out_dir (default directory/figures);
    returns out_dir. Raises ValueError for a directory that is none of the kinds."""
    kind = kind_of(directory)
    out_dir = out_dir or os.path.join(directory, "figures")
    os.makedirs(out_dir, exist_ok=True)
    if kind == "run":
        status = run_figures.main(["plot", os.path.join(directory, "log.csv"),
                                   os.path.join(directory, "summary.json"), out_dir])
    elif kind == "compare":
        status = compare_figures.main(["plot", directory, out_dir])
    else:
        status = sweep_figures.main(["plot", directory, out_dir])
    if status:
        raise RuntimeError(f"{directory}: the {kind} figures failed (status {status})")
    return out_dir


def plot_run(result, out_dir):
    """Draws the figures of a run returned by safetwist.run() into out_dir."""
    os.makedirs(out_dir, exist_ok=True)
    run_figures.draw(result["log"], result["summary"], out_dir)
    return out_dir


def main(argv):
    if len(argv) >= 2 and argv[1] == "--task-space-compare":
        if len(argv) < 5:
            print(__doc__, file=sys.stderr)
            return 2
        try:
            task_space_figures.compare_runs(argv[2:-1], argv[-1])
        except ValueError as error:
            print(f"safetwist.plot: error: {error}", file=sys.stderr)
            return 2
        return 0
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    try:
        plot(argv[1], argv[2] if len(argv) == 3 else None)
    except ValueError as error:
        print(f"safetwist.plot: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
