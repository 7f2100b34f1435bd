#!/usr/bin/env python3
"""Writes scenarios/data/panda_table_trajectory.csv, the desired trajectory of
scenarios/panda-table.yaml: the Panda moves between joint-space waypoints, each move a
minimum-jerk (quintic smoothstep) segment that starts and ends at rest,

    q_d(t) = q_a + s(x) (q_b - q_a),  s(x) = 10 x^3 - 15 x^4 + 6 x^5,  x = (t - t_a) / (t_b - t_a),

so q_d, q_d' and q_d'' are continuous. The moves are chosen to break every barrier of the
scenario when nothing keeps them: 1-4 s the hand goes down through the table (its sphere 0.16
m below the table top at the lowest point), 6-9 s it sweeps sideways through the ball, 9-12
s the elbow folds (q4 -> -2.95) with the wrist bent back, which puts the hand into the upper
arm and the shoulder, then it returns home. Positions, velocities and accelerations are
exact, every 10 ms (the scenario's quintic Hermite interpolation is then exact to O(h^6)).

    /usr/bin/python3 scenarios/data/make_panda_table_trajectory.py
"""
import os

HOME = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]  # rad, inside every Panda joint limit
# (time in s, waypoint in rad): held between consecutive equal waypoints
WAYPOINTS = [
    (0.0, HOME),
    (1.0, HOME),
    (4.0, [0.0, 0.7, 0.0, -1.5, 0.0, 2.2, 0.8]),   # hand down through the table
    (6.0, [0.0, -0.1, 0.0, -2.0, 0.0, 2.0, 0.8]),  # back up
    (9.0, [0.9, 0.1, 0.0, -2.0, 0.0, 2.1, 0.8]),   # sideways through the ball
    (12.0, [0.0, -0.3, 0.0, -2.95, 0.0, 1.0, 0.8]),  # elbow folded: hand into the upper arm
    (15.0, HOME),
    (16.0, HOME),
]
STEP = 0.01  # s


def sample(t):
    """(q, v, a) at t, per joint."""
    for (ta, qa), (tb, qb) in zip(WAYPOINTS, WAYPOINTS[1:]):
        if t <= tb or tb == WAYPOINTS[-1][0]:
            break
    T = tb - ta
    x = min(max((t - ta) / T, 0.0), 1.0)
    s = 10 * x ** 3 - 15 * x ** 4 + 6 * x ** 5
    ds = (30 * x ** 2 - 60 * x ** 3 + 30 * x ** 4) / T
    dds = (60 * x - 180 * x ** 2 + 120 * x ** 3) / T ** 2
    q = [a + s * (b - a) for a, b in zip(qa, qb)]
    v = [ds * (b - a) for a, b in zip(qa, qb)]
    acc = [dds * (b - a) for a, b in zip(qa, qb)]
    return q, v, acc


def main():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "panda_table_trajectory.csv")
    n = len(HOME)
    duration = WAYPOINTS[-1][0]
    with open(path, "w") as f:
        f.write("# written by make_panda_table_trajectory.py; see its docstring\n")
        f.write(",".join(["t"] + [f"q{i}" for i in range(1, n + 1)] + [f"v{i}" for i in range(1, n + 1)]
                         + [f"a{i}" for i in range(1, n + 1)]) + "\n")
        for k in range(int(round(duration / STEP)) + 1):
            t = k * STEP
            q, v, a = sample(t)
            f.write(",".join(repr(x) for x in [t] + q + v + a) + "\n")


if __name__ == "__main__":
    main()
