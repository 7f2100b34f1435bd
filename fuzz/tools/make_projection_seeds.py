#!/usr/bin/env python3
"""Writes the hand-made seeds of the projection fuzzer (fuzz/corpus/projection/seed-*).

The byte format is the decoder of fuzz/projection_fuzzer.cpp: n-1, r, flags, then per row
a kind byte (0 zero, 1 duplicate, 2 scaled duplicate, 3 opposite, 4 sum, 5 axis, 6 nearly
parallel, 7 general), for rows after the first two row-index bytes, and the row's values;
then the target q_t and a second target, then (flags & 1) rho, and (flags & 2) the
reference-stage inputs. Run from anywhere; rewrites the seed-* files only.
"""
import math
import os
import struct

NICE = [0.0, 1.0, -1.0, 2.0, -2.0, 0.5, -0.5, 1e-3, -1e-3, 1e3, -1e3, 10.0, -10.0, 3.0, -3.0, 0.1]
EXTREME = [1e-300, -1e-300, 5e-324, -5e-324, 1e300, -1e300, 1.7976931348623157e308,
           -1.7976931348623157e308, 1e150, -1e150, 1e-150, 'nan', 'inf', '-inf', 1e16, 1e-16]


def val(x):
    if isinstance(x, str) or (isinstance(x, float) and math.isnan(x)):
        return bytes([112 + EXTREME.index(str(x) if not isinstance(x, str) else x)])
    x = float(x)
    if math.isinf(x):
        return bytes([112 + EXTREME.index('inf' if x > 0 else '-inf')])
    k = x * 8
    if k == int(k) and -48 <= k <= 47:
        k = int(k)
        return bytes([k if k >= 0 else k + 96])
    if x in NICE:
        return bytes([96 + NICE.index(x)])
    if x in EXTREME:
        return bytes([112 + EXTREME.index(x)])
    return bytes([224]) + struct.pack('>d', x)


def problem(n, rows, target, other, flags, extra=()):
    """rows: list of (kind, j, k, payload bytes)."""
    out = bytes([n - 1, len(rows), flags])
    for i, (kind, j, k, payload) in enumerate(rows):
        out += bytes([kind])
        if i > 0:
            out += bytes([j, k])
        out += payload
    for x in list(target) + list(other):
        out += val(x)
    for x in extra:
        out += x if isinstance(x, bytes) else val(x)
    return out


def general(w, c):
    return (7, 0, 0, b''.join(val(x) for x in w) + val(c))


def axis(n, col, x, c):
    return (5, 0, 0, bytes([col]) + val(x) + val(c))


STAGES, GOVERNOR, TOLERANCES, DERIVATIVES = 2, 16, 4, 8
seeds = {
    # The paper's set -3 <= q1+q2+q3 <= 3 (tightened by 0.1), q_d outside, all stages.
    'seed-paper': problem(3, [general([1, 1, 1], -2.875), general([-1, -1, -1], -2.875)],
                          [1.5, 1.5, 0.5], [0, 0, 0], STAGES | GOVERNOR | DERIVATIVES,
                          [0.25, 0, -0.25, 0.5, 0.5, 0.5, 0, 0, 0]),
    # A unit box in 2D, target beyond a corner.
    'seed-box': problem(2, [axis(2, 0, 1, -1), axis(2, 0, -1, -1), axis(2, 1, 1, -1),
                            axis(2, 1, -1, -1)], [3, 2], [0.5, -5], STAGES | GOVERNOR),
    # q1 <= 1, q2 <= 1, q1 + q2 <= 2 (redundant through the corner), target (3, 3).
    'seed-redundant-corner': problem(2, [axis(2, 0, 1, -1), axis(2, 1, 1, -1),
                                         (4, 0, 1, bytes([1]))], [3, 3], [1, 1], STAGES),
    # A duplicate, a scaled duplicate and a zero-width slab.
    'seed-duplicates-slab': problem(3, [general([1, 2, -1], -1), (1, 0, 0, bytes([1])),
                                        (2, 0, 0, val(2.0) + bytes([1])),
                                        (3, 0, 0, bytes([1]))], [4, -1, 2], [0, 0, 0],
                                    STAGES | TOLERANCES, [0, 0, 0, 0, 0.125, 0.25, 0.5]),
    # Zero rows: one satisfied everywhere, one with c > 0 (setConstraints: infeasible).
    'seed-zero-rows': problem(2, [general([1, 0], -1), (0, 0, 0, val(-1)), (0, 0, 0, val(2))],
                              [5, 5], [0, 0], 0),
    # Nearly parallel rows (a thin wedge).
    'seed-nearly-parallel': problem(3, [general([1, 1, 0], -1), (6, 0, 0, bytes([0, 10, 0, 1])),
                                        (6, 1, 0, bytes([1, 30, 1, 1]))], [10, 10, 10],
                                    [-10, 3, 0], STAGES),
    # Huge and tiny magnitudes.
    'seed-magnitudes': problem(2, [general([1e300, 1e-300], -1e300), general([1e-150, -1e150], 1e16),
                                   general([5e-324, 1], 0)], [1e300, -1e300], [1e-300, 0],
                               STAGES | 1, [1e-300]),
    # Non-finite entries: rejected by the constructors, kNonFiniteInput elsewhere.
    'seed-non-finite': problem(2, [general([1, 'nan'], 0), general(['inf', 1], -1)],
                               ['nan', 1], ['inf', 0], STAGES),
    'seed-nan-target': problem(3, [general([1, 1, 1], -1)], ['nan', 0, 0], [0, 0, 0],
                               STAGES | GOVERNOR, [0, 0, 0]),
    # An empty set (q1 <= -1 and q1 >= 1).
    'seed-infeasible': problem(1, [axis(1, 0, 1, 1), axis(1, 0, -1, 1)], [0], [2], STAGES),
    # Eight joints, sixteen mixed rows, governor with velocity and acceleration limits.
    'seed-large': problem(8, [general([(i * 7 + j * 3) % 5 - 2 for j in range(8)], -1 - i % 3)
                              for i in range(12)] +
                          [(1, 3, 0, bytes([1])), (3, 5, 0, bytes([0]) + val(2)),
                           (4, 1, 2, bytes([1])), (6, 7, 0, bytes([2, 5, 0, 1]))],
                          [3, -2, 1, 0, 5, -4, 2, 1], [0] * 8,
                          STAGES | GOVERNOR | 32 | 64 | 128,
                          [0.5] * 8 + [1] * 8 + [10] * 8),
    'seed-no-rows': problem(4, [], [1, 2, 3, 4], [0, 0, 0, 0], STAGES | GOVERNOR),
}

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'corpus', 'projection')
os.makedirs(here, exist_ok=True)
for name, data in seeds.items():
    with open(os.path.join(here, name), 'wb') as f:
        f.write(data)
print(f'{len(seeds)} seeds written to {os.path.normpath(here)}')
