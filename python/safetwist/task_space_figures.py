"""Figures of the task-space barriers of a run (distances between pieces of the robot and the
obstacles, and between pieces of the robot).

A run whose summary.json has a "task_space" section gets, besides the paper's figures:
  fig_task_space_3d.png        the path of each piece of the robot in 3-D (its core point,
                               or the midpoint of a capsule's core segment) with the
                               obstacles: a half-space as a translucent square around the
                               paths, spheres, capsules, boxes and cylinders as translucent
                               surfaces, a moving obstacle at a few instants (faded) and its
                               centre's path dotted. Needs task_space.csv beside log.csv.
  fig_task_space_distance.png  per barrier, the distance d(t) = margin - phi_<name>(t) from
                               log.csv, the margin dashed (plus the tolerance dotted), the
                               spans where the barrier is violated (phi > 0: d < margin)
                               shaded red.
`safetwist compare --logs` of such a scenario (each method's log.csv) gets
  compare_task_space_distance.png  per barrier, the distance of each method, margin dashed;
and, where a method's directory also holds task_space.csv, compare_task_space_3d.png.
The CLI's compare writes no task_space.csv per method, so the 3-D comparison with and
without a safety stage is drawn from two (or more) run directories:

    python3 -m safetwist.plot --task-space-compare RUN_DIR RUN_DIR [RUN_DIR...] OUT.png

e.g. the same scenario run with `--set safety.method=none` and with the governor: one 3-D
panel per run (the other runs' paths thin grey in each), and below, per barrier, the
distance of every run. Needs numpy and matplotlib (Debian: python3-numpy,
python3-matplotlib).

Conventions (summary.json's task_space.obstacles): `rotation` is row-major, local to world
(world = position + R local); a half-space is the solid local z <= 0 with local z the
outward normal; a capsule's and a cylinder's axis is local z, from -half_length to
+half_length; a box spans -half_sizes..+half_sizes. A moving obstacle keeps its rotation;
its centre per logged row is task_space.csv's <name>_x, _y, _z.
"""
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

# Instants at which a moving obstacle is drawn (fractions of the run).
MOVING_INSTANTS = (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)
OBSTACLE_ALPHA = 0.25
MOVING_ALPHA = 0.10
HALF_SPACE_ALPHA = 0.15


def load_table(path):
    """A CSV file with a header (task_space.csv, log.csv) as column name -> float64 array."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def has_task_space(summary):
    """True if summary.json describes task-space barriers."""
    return bool(summary.get("task_space", {}).get("barriers"))


# ---------------------------------------------------------------------------------------
# Data: what the figures draw (tested without pixels).

def rotation(obstacle):
    """The obstacle's rotation, local to world, as a 3x3 array (summary.json: row-major)."""
    return np.asarray(obstacle["rotation"], dtype=float).reshape(3, 3)


def to_world(obstacle, local, position=None):
    """Points given in the obstacle's frame (... x 3) in world coordinates; position
    replaces the obstacle's own (a moving obstacle's centre at some instant)."""
    centre = np.asarray(obstacle["position"] if position is None else position, dtype=float)
    return np.asarray(local, dtype=float) @ rotation(obstacle).T + centre


def box_corners(obstacle, position=None):
    """The 8 corners (8 x 3) of a box in world coordinates; corner k has local coordinates
    s * half_sizes with s_j = -1 if bit j of k is 0 else +1 (x: bit 0, y: bit 1, z: bit 2)."""
    half = np.asarray(obstacle["half_sizes"], dtype=float)
    signs = np.array([[1.0 if k & (1 << j) else -1.0 for j in range(3)] for k in range(8)])
    return to_world(obstacle, signs * half, position)


# The six faces of a box as corner indices of box_corners, each a cycle around the face.
BOX_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))


def piece_path(positions, piece):
    """The path (ticks x 3) of a piece: its core point p0, or the midpoint of a capsule's
    core segment (p0 + p1) / 2, from task_space.csv's columns."""
    name = piece["name"]
    p0 = np.column_stack([positions[f"{name}_{c}0"] for c in "xyz"])
    if not piece.get("capsule"):
        return p0
    p1 = np.column_stack([positions[f"{name}_{c}1"] for c in "xyz"])
    return 0.5 * (p0 + p1)


def obstacle_centres(positions, obstacle, ticks):
    """The centre of an obstacle per logged row (ticks x 3): task_space.csv's columns for a
    moving one, summary.json's position repeated for a fixed one."""
    name = obstacle["name"]
    if obstacle.get("moving") and positions is not None and f"{name}_x" in positions:
        return np.column_stack([positions[f"{name}_{c}"] for c in "xyz"])
    return np.tile(np.asarray(obstacle["position"], dtype=float), (ticks, 1))


def barrier_distance(log, barrier):
    """(distance, violated) of a barrier over the log's rows: distance = margin - phi_<name>
    (phi = -(distance - margin), log.csv), violated = phi > 0 (the count summary.json's
    violation_time is made of)."""
    phi = np.asarray(log[f"phi_{barrier['name']}"], dtype=float)
    return float(barrier["margin"]) - phi, phi > 0.0


def spans(mask):
    """The runs of True in mask as (first, last) index pairs, last inclusive."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return []
    edges = np.diff(np.concatenate(([0], mask.astype(int), [0])))
    starts = np.where(edges == 1)[0]
    ends = np.where(edges == -1)[0] - 1
    return list(zip(starts.tolist(), ends.tolist()))


def half_space_square(obstacle, points, pad=0.1):
    """The 4 corners (4 x 3, world) of a square in a half-space's boundary plane that covers
    the projection of points (n x 3) onto the plane, enlarged by pad on every side."""
    local = (np.asarray(points, dtype=float) - np.asarray(obstacle["position"], dtype=float)) \
        @ rotation(obstacle)
    lo, hi = local[:, :2].min(axis=0), local[:, :2].max(axis=0)
    centre = 0.5 * (lo + hi)
    half = 0.5 * float(np.max(hi - lo)) + pad
    square = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    corners = np.array([[centre[0] + sx * half, centre[1] + sy * half, 0.0] for sx, sy in square])
    return to_world(obstacle, corners)


def _revolved(profile_r, profile_z, count=24):
    """A surface of revolution about local z: profile (r, z) rows x count angles, as X, Y, Z
    grids in the local frame."""
    angle = np.linspace(0.0, 2.0 * np.pi, count)
    r, z = np.asarray(profile_r)[:, None], np.asarray(profile_z)[:, None]
    return r * np.cos(angle)[None, :], r * np.sin(angle)[None, :], z * np.ones_like(angle)[None, :]


def surface_local(obstacle, count=24):
    """An obstacle's surface (sphere, capsule, cylinder) as local X, Y, Z grids."""
    kind, r = obstacle["type"], float(obstacle["radius"])
    h = float(obstacle.get("half_length", 0.0))
    if kind == "sphere":
        theta = np.linspace(0.0, np.pi, count // 2 + 1)
        return _revolved(r * np.sin(theta), r * np.cos(theta), count)
    if kind == "capsule":
        cap = np.linspace(0.0, np.pi / 2, count // 4 + 1)
        profile_r = np.concatenate((r * np.sin(cap), r * np.cos(cap)))
        profile_z = np.concatenate((h + r * np.cos(cap), -h - r * np.sin(cap)))
        return _revolved(profile_r, profile_z, count)
    if kind == "cylinder":
        return _revolved([0.0, r, r, 0.0], [h, h, -h, -h], count)
    raise ValueError(f"no surface for an obstacle of type {kind}")


def obstacle_points(obstacle, position=None):
    """Points that bound a closed obstacle (for the axes' limits); none for a half-space."""
    if obstacle["type"] == "half_space":
        return np.empty((0, 3))
    if obstacle["type"] == "box":
        return box_corners(obstacle, position)
    x, y, z = surface_local(obstacle, 8)
    return to_world(obstacle, np.column_stack([x.ravel(), y.ravel(), z.ravel()]), position)


# ---------------------------------------------------------------------------------------
# Drawing.

def _colours(summary):
    cmap = plt.get_cmap("tab10")
    pieces = summary["task_space"].get("pieces", [])
    obstacles = summary["task_space"].get("obstacles", [])
    return ({p["name"]: cmap(k % 10) for k, p in enumerate(pieces)},
            {o["name"]: cmap((len(pieces) + k) % 10) for k, o in enumerate(obstacles)})


def _draw_obstacle(ax, obstacle, colour, alpha, position=None):
    if obstacle["type"] == "box":
        corners = box_corners(obstacle, position)
        faces = [[corners[i] for i in face] for face in BOX_FACES]
        ax.add_collection3d(Poly3DCollection(faces, facecolor=colour, edgecolor=colour,
                                             linewidths=0.3, alpha=alpha))
        return
    x, y, z = surface_local(obstacle)
    world = to_world(obstacle, np.stack([x, y, z], axis=-1), position)
    ax.plot_surface(world[..., 0], world[..., 1], world[..., 2], color=colour, alpha=alpha,
                    linewidth=0, shade=True)


def _limits(points):
    """Axis limits around points (n x 3), 5 % (at least 2 cm) wider on each side; the axes
    keep lengths equal (set_box_aspect with these ranges)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    pad = max(0.05 * float(np.max(hi - lo)), 0.02)
    return [(a - pad, b + pad) for a, b in zip(lo, hi)]


def _paths(summary, positions):
    return [piece_path(positions, p) for p in summary["task_space"].get("pieces", [])]


def _square(summary, positions, obstacle):
    """The square drawn for a half-space: around the projection of the paths onto its
    plane, 10 % wider on each side (the other obstacles may lie far away)."""
    paths = np.concatenate(_paths(summary, positions))
    return half_space_square(obstacle, paths, pad=0.1 * float(np.ptp(paths, axis=0).max()) + 0.05)


def _scene_points(summary, positions):
    """Every point that the 3-D axes must show: the paths, the half-spaces' squares and the
    closed obstacles (a moving one at the instants drawn)."""
    ticks = len(positions["t"])
    points = _paths(summary, positions)
    for o in summary["task_space"].get("obstacles", []):
        if o["type"] == "half_space":
            points.append(_square(summary, positions, o))
            continue
        centres = obstacle_centres(positions, o, ticks)
        for k in _instants(ticks, o):
            points.append(obstacle_points(o, centres[k]))
    return np.concatenate(points)


def _instants(ticks, obstacle):
    if not obstacle.get("moving"):
        return [0]
    return sorted({min(ticks - 1, int(round(f * (ticks - 1)))) for f in MOVING_INSTANTS})


def draw_scene(ax, summary, positions, limits, others=()):
    """Draws the paths and obstacles of one run into a 3-D axes; others: paths (n x 3) of
    other runs, drawn thin grey for reference. Returns the legend handles."""
    ts = summary["task_space"]
    piece_colour, obstacle_colour = _colours(summary)
    ticks = len(positions["t"])
    handles = []
    for path in others:
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color="0.6", lw=0.6, ls="--")
    if others:
        handles.append(plt.Line2D([], [], color="0.6", lw=0.6, ls="--", label="other runs"))
    for piece in ts.get("pieces", []):
        path = piece_path(positions, piece)
        colour = piece_colour[piece["name"]]
        where = "midpoint" if piece.get("capsule") else "centre"
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color=colour, lw=1.3)
        ax.scatter(*path[0], color=colour, s=12, marker="o")
        handles.append(plt.Line2D([], [], color=colour, lw=1.3,
                                  label=f"{piece['name']} ({where}, r = {piece['radius']:g} m)"))
    for o in ts.get("obstacles", []):
        colour = obstacle_colour[o["name"]]
        if o["type"] == "half_space":
            square = _square(summary, positions, o)
            ax.add_collection3d(Poly3DCollection([square], facecolor=colour, edgecolor=colour,
                                                 linewidths=0.5, alpha=HALF_SPACE_ALPHA))
            handles.append(Patch(color=colour, alpha=0.4, label=f"{o['name']} (half-space)"))
            continue
        centres = obstacle_centres(positions, o, ticks)
        instants = _instants(ticks, o)
        for k in instants:
            _draw_obstacle(ax, o, colour, MOVING_ALPHA if o.get("moving") else OBSTACLE_ALPHA,
                           centres[k])
        label = f"{o['name']} ({o['type']})"
        if o.get("moving"):
            ax.plot(centres[:, 0], centres[:, 1], centres[:, 2], color=colour, lw=0.8, ls=":")
            times = ", ".join(f"{positions['t'][k]:g}" for k in instants)
            label += f", moving: at t = {times} s"
        handles.append(Patch(color=colour, alpha=0.5, label=label))
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_zlim(*limits[2])
    ax.set_box_aspect([hi - lo for lo, hi in limits], zoom=0.85)  # room for the z label
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    return handles


def scene_figure(summary, positions, title, path):
    """fig_task_space_3d.png of one run."""
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    handles = draw_scene(ax, summary, positions, _limits(_scene_points(summary, positions)))
    ax.legend(handles=handles, fontsize=7, loc="upper left")
    ax.set_title(f"Paths of the robot's pieces and the obstacles — {title}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _barrier_label(barrier):
    kind = "self-collision" if barrier.get("self") else "obstacle"
    return f"{barrier['piece']} - {barrier['other']} ({kind})"


def _margin_lines(ax, barrier):
    margin, tol = float(barrier["margin"]), float(barrier.get("tolerance", 0.0))
    ax.axhline(margin, color="k", ls="--", lw=1.0, label=f"margin {margin:g} m")
    if tol > 0:
        ax.axhline(margin + tol, color="0.5", ls=":", lw=0.8, label="margin + tolerance")


def distance_figure(log, summary, title, path):
    """fig_task_space_distance.png of one run."""
    barriers = summary["task_space"]["barriers"]
    t = np.asarray(log["t"])
    fig, axes = plt.subplots(len(barriers), 1, sharex=True, squeeze=False,
                             figsize=(8, 2.0 * len(barriers) + 0.8))
    for ax, barrier in zip(axes[:, 0], barriers):
        distance, violated = barrier_distance(log, barrier)
        for k, (s, e) in enumerate(spans(violated)):
            # Each violating row stands for one control period, as in violation_time.
            ax.axvspan(t[s], t[min(e + 1, len(t) - 1)], color="tab:red", alpha=0.25, lw=0,
                       label="violated (d < margin)" if k == 0 else None)
        ax.plot(t, distance, "C0", lw=1.2, label="distance d")
        _margin_lines(ax, barrier)
        seconds = np.count_nonzero(violated) * (t[1] - t[0] if len(t) > 1 else 0.0)
        # max phi too: a violation far below the printed digits of min d still shows
        ax.set_title(f"{_barrier_label(barrier)}: min d = {distance.min():.4g} m, max phi = "
                     f"{float(barrier['margin']) - distance.min():.3g} m, violated "
                     f"{seconds:.4g} s", fontsize=8)
        ax.set_ylabel("d [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Distance of each task-space barrier — {title}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def draw(log, summary, positions, out_dir, title):
    """The task-space figures of a run into out_dir: the distances whenever summary has
    task-space barriers, the 3-D paths when positions (task_space.csv) are given too.
    Returns the file names written."""
    if not has_task_space(summary):
        return []
    written = []
    if "pieces" in summary["task_space"] and positions is not None:
        scene_figure(summary, positions, title, os.path.join(out_dir, "fig_task_space_3d.png"))
        written.append("fig_task_space_3d.png")
    distance_figure(log, summary, title, os.path.join(out_dir, "fig_task_space_distance.png"))
    written.append("fig_task_space_distance.png")
    return written


# ---------------------------------------------------------------------------------------
# Comparisons.

def compare_distance_figure(runs, path):
    """Per barrier, each run's distance; runs: (label, log, summary) with the barriers of
    the first run's summary."""
    barriers = runs[0][2]["task_space"]["barriers"]
    cmap = plt.get_cmap("tab10" if len(runs) <= 10 else "tab20")
    fig, axes = plt.subplots(len(barriers), 1, sharex=True, squeeze=False,
                             figsize=(12, 2.0 * len(barriers) + 0.8))
    for ax, barrier in zip(axes[:, 0], barriers):
        for k, (label, log, _) in enumerate(runs):
            if f"phi_{barrier['name']}" not in log:
                continue
            distance, violated = barrier_distance(log, barrier)
            seconds = np.count_nonzero(violated) * (log["t"][1] - log["t"][0])
            ax.plot(log["t"], distance, color=cmap(k % cmap.N), lw=0.9,
                    label=f"{label}: min {distance.min():.3g} m, violated {seconds:.3g} s")
        _margin_lines(ax, barrier)
        ax.set_title(_barrier_label(barrier), fontsize=8)
        ax.set_ylabel("d [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("Distance of each task-space barrier per method (< margin: violated)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def compare_scene_figure(runs, path):
    """One 3-D panel per run, same limits, the other runs' paths grey in each; below, per
    barrier, every run's distance. runs: (label, log, summary, positions)."""
    count = len(runs)
    barriers = runs[0][2]["task_space"]["barriers"]
    points = np.concatenate([_scene_points(s, p) for _, _, s, p in runs])
    limits = _limits(points)
    fig = plt.figure(figsize=(6 * count, 7 + 1.8 * len(barriers)))
    grid = fig.add_gridspec(1 + len(barriers), count,
                            height_ratios=[7] + [1.8] * len(barriers))
    cmap = plt.get_cmap("tab10")
    paths = [[piece_path(p, piece) for piece in s["task_space"]["pieces"]]
             for _, _, s, p in runs]
    for k, (label, log, summary, positions) in enumerate(runs):
        ax = fig.add_subplot(grid[0, k], projection="3d")
        others = [path for j in range(count) if j != k for path in paths[j]]
        handles = draw_scene(ax, summary, positions, limits, others)
        ax.legend(handles=handles, fontsize=6, loc="upper left")
        worst = max(float(np.max(log[f"phi_{b['name']}"]))
                    for b in summary["task_space"]["barriers"])
        verdict = "every barrier held" if worst <= 0 else "VIOLATED"
        ax.set_title(f"{label}\nmax phi = {worst:.3g} m ({verdict})", fontsize=9)
    first = None
    for row, barrier in enumerate(barriers, start=1):
        ax = fig.add_subplot(grid[row, :], sharex=first)
        first = first or ax
        for k, (label, log, _, _) in enumerate(runs):
            distance, _ = barrier_distance(log, barrier)
            ax.plot(log["t"], distance, color=cmap(k % 10), lw=0.9, label=label)
        _margin_lines(ax, barrier)
        ax.set_ylabel("d [m]", fontsize=8)
        ax.set_title(_barrier_label(barrier), fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper right")
    if first is not None:
        for ax in fig.axes[count:-1]:
            ax.tick_params(labelbottom=False)
        fig.axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{runs[0][2]['scenario']}: the pieces' paths of each run (top) and the "
                 "distance of each barrier (< margin: violated)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def load_run(directory):
    """(label, log, summary, positions) of a run directory with task-space barriers; the
    label is the run's safety stage. ValueError naming what is missing."""
    files = {name: os.path.join(directory, name)
             for name in ("log.csv", "summary.json", "task_space.csv")}
    for name, path in files.items():
        if not os.path.isfile(path):
            raise ValueError(f"{directory}: no {name} (a `safetwist run` of a scenario with "
                             "robot_geometry and obstacles writes it)")
    with open(files["summary.json"]) as f:
        summary = json.load(f)
    if not has_task_space(summary) or "pieces" not in summary["task_space"]:
        raise ValueError(f"{files['summary.json']}: no task_space barriers")
    return (f"safety: {summary.get('safety', '?')}", load_table(files["log.csv"]), summary,
            load_table(files["task_space.csv"]))


def compare_runs(directories, out_path):
    """The --task-space-compare figure of run directories into out_path."""
    runs = [load_run(d) for d in directories]
    names = [b["name"] for b in runs[0][2]["task_space"]["barriers"]]
    for directory, run in zip(directories[1:], runs[1:]):
        if [b["name"] for b in run[2]["task_space"]["barriers"]] != names:
            raise ValueError(f"{directory}: other task-space barriers than {directories[0]} "
                             "(compare runs of the same scenario)")
    labels = [r[0] for r in runs]
    if len(set(labels)) < len(labels):  # same safety stage: tell them by directory
        runs = [(os.path.basename(os.path.normpath(d)),) + r[1:] for d, r in zip(directories, runs)]
    parent = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(parent, exist_ok=True)
    compare_scene_figure(runs, out_path)
    return out_path
