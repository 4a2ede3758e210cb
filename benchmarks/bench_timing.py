"""Side-by-side benchmark: quatplan.time_optimal against toppra's own call, in one run.

    python benchmarks/bench_timing.py [--repeat 5] [--quick] [--out FILE]

No other library times an orientation path under limits on the *norms* of the angular velocity
and acceleration, so the peer is toppra's own joint-space call, the one its documentation shows:
a 3-DOF ``SplineInterpolator`` through the keys (here the cumulative rotation vectors of the
keys' relative rotations, a continuous 3-DOF path), ``JointVelocityConstraint`` and
``JointAccelerationConstraint`` (1 rad/s and 2 rad/s^2 per joint), the ``seidel`` solver and
``compute_trajectory``. It is timed on as many grid points as quatplan's motion ends with, and
on the seam also at 401 and 1000 grid points (the issue's yardstick: one call on the seam with
its key times no slower than toppra's at 1000).

Rows: the weld seam with its key times (7 keys), 50 random keys and 2,000 random keys (seeded),
every method that builds on them, omega_max = 1 rad/s, alpha_max = 2 rad/s^2 (norms). For each:
best-of-``repeat`` wall time of one call (the curve built outside), the grid points, the
duration and its accuracy, and quatplan's time over toppra's at the same grid size (< 1:
quatplan faster). ``--quick``: the seam alone (the test suite's smoke run). Timing is not a
test: nothing here asserts.
"""

from __future__ import annotations

import argparse
import functools
import logging
import platform
from pathlib import Path

import numpy as np
from bench_interpolation import best_time  # the same timer as the other benchmark

import quatplan as qp
from quatplan.app import examples

OMEGA_MAX, ALPHA_MAX = 1.0, 2.0
METHODS = list(qp.METHODS)
OUT = Path(__file__).parent / "results" / "timing.md"


def random_keys(n, seed):
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(n - 1, 3))
    steps *= (rng.uniform(0.2, 1.0, n - 1) / np.linalg.norm(steps, axis=1))[:, None]
    q = [np.array([1.0, 0, 0, 0])]
    for v in steps:
        q.append(qp.multiply(q[-1], qp.from_axis_angle(v, np.linalg.norm(v))))
    return np.array(q)


def toppra_call(keys, times, gridpoints):
    """toppra's own 3-DOF joint-space call through the keys (see the module docstring)."""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    rel = qp.log(qp.multiply(qp.conjugate(keys[:-1]), keys[1:]))[:, 1:] * 2.0
    way = np.concatenate([np.zeros((1, 3)), np.cumsum(rel, axis=0)])
    ss = np.arange(len(keys), dtype=float) if times is None else np.asarray(times, float)
    path = toppra.SplineInterpolator(ss, way)
    vlim = np.column_stack([-np.full(3, OMEGA_MAX), np.full(3, OMEGA_MAX)])
    alim = np.column_stack([-np.full(3, ALPHA_MAX), np.full(3, ALPHA_MAX)])
    inst = algo.TOPPRA(
        [constraint.JointVelocityConstraint(vlim), constraint.JointAccelerationConstraint(alim)],
        path,
        gridpoints=np.linspace(ss[0], ss[-1], gridpoints),
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    return inst.compute_trajectory(0, 0)


def families():
    seam = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
    return [
        ("weld seam with its key times, 7 keys", seam, examples.WELD_SEAM_TIMES),
        ("50 random keys", random_keys(50, 50), None),
        ("2,000 random keys", random_keys(2000, 2000), None),
    ]


def run(repeat, quick=False):
    logging.getLogger("toppra").setLevel(logging.ERROR)
    rows = []
    for name, keys, times in families()[:1] if quick else families():
        peers = {}
        for method in METHODS:
            try:
                curve = qp.Curve(keys, method, times=times)
            except ValueError as exc:
                rows.append((name, method, f"not built: {exc}".split(";")[0]))
                continue
            motion = qp.time_optimal(curve, OMEGA_MAX, ALPHA_MAX)
            t_ours = best_time(lambda c=curve: qp.time_optimal(c, OMEGA_MAX, ALPHA_MAX), repeat)
            m = len(motion.grid)
            if m not in peers:
                peers[m] = best_time(functools.partial(toppra_call, keys, times, m), repeat)
            rows.append((name, method, t_ours, m, motion.duration, motion.accuracy, peers[m]))
        if times is not None:
            for m in (401, 1000):
                peers[m] = best_time(functools.partial(toppra_call, keys, times, m), repeat)
            rows.append((name, "toppra yardstick", peers[401], peers[1000]))
    return rows


def table(rows):
    from importlib.metadata import version

    lines = [
        f"# python {platform.python_version()}, numpy {np.__version__}, toppra "
        f"{version('toppra')}, quatplan {qp.__version__}, {platform.machine()}",
        "| keys | method | quatplan (ms) | grid points | duration (s) | within | "
        "toppra, same grid (ms) | quatplan / toppra |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        if len(row) == 3:
            lines.append(f"| {row[0]} | {row[1]} | {row[2]} | | | | | |")
        elif len(row) == 4:
            lines.append(
                f"| {row[0]} | toppra's own call at 401 and 1000 grid points | | | | | "
                f"{1e3 * row[2]:.1f} and {1e3 * row[3]:.1f} | |"
            )
        else:
            name, method, ours, m, dur, acc, peer = row
            lines.append(
                f"| {name} | {method} | {1e3 * ours:.1f} | {m:,} | {dur:.4f} | "
                f"{100 * acc:.3f}% | {1e3 * peer:.1f} | {ours / peer:.2f} |"
            )
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    text = table(run(args.repeat, args.quick))
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
