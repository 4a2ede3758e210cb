"""Sweep: quatplan.time_optimal on random keys whose intervals span 1e-7 to 1e3 s.

    python benchmarks/sweep_uneven_times.py [--seeds 40] [--per-axis] [--tool]

For each seed, 2 to 6 random keys (as ``tests/test_timing.py`` draws them) at times whose
intervals are 10^U(-7, 3) s, every method that builds on them, limits 1 rad/s and 2 rad/s^2
(norms; with ``--per-axis``, (1, 0.7, 1.3) rad/s and (2, 2.5, 1.5) rad/s^2 per world axis).
With ``--tool`` each keys get random positions too (steps of 20 to 200 mm, as
``tests/test_toolpath.py`` draws them), timed as a :class:`quatplan.ToolPath` also within
100 mm/s and 500 mm/s^2 (per axis: (100, 80, 120) and (500, 400, 600)); the ratios are then
the largest of the angular and the linear ones.
Each motion is sampled evenly in time at 100,001 points and at 33 points in every grid
interval; a row gives its duration, ``accuracy``, ``scale`` (the stretch), the largest velocity
and acceleration over their limits, and the call's time. The last lines count the rows over
the limits by more than 0.1% and the stretched ones. A measurement, not a test: nothing here
asserts (the tests draw from the same family).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from test_timing import METHODS, _spread_times, dense, random_keys  # noqa: E402
from test_toolpath import seam_positions  # noqa: E402

import quatplan as qp  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("--per-axis", action="store_true")
    ap.add_argument("--tool", action="store_true")
    args = ap.parse_args(argv)
    if args.per_axis:
        W, A = np.array([1.0, 0.7, 1.3]), np.array([2.0, 2.5, 1.5])
        V, Acc = np.array([100.0, 80.0, 120.0]), np.array([500.0, 400.0, 600.0])
    else:
        W, A, V, Acc = 1.0, 2.0, 100.0, 500.0
    channels = [("orientation", W, A)] + ([("position", V, Acc)] if args.tool else [])
    over = stretched = rows = 0
    for seed in range(args.seeds):
        rng = np.random.default_rng(seed)
        n = int(rng.integers(2, 7))
        keys, times = random_keys(rng, n), _spread_times(rng, n)
        positions = seam_positions(n, rng)
        for method in METHODS:
            try:
                curve = qp.Curve(keys, method, times=times)
                if args.tool:
                    curve = qp.ToolPath(positions, keys, method, times)
            except ValueError:  # scipy's spline refuses some keys
                continue
            extra = {"v_max": V, "a_max": Acc} if args.tool else {}
            start = time.perf_counter()
            motion = qp.time_optimal(curve, W, A, per_axis=args.per_axis, **extra)
            took = time.perf_counter() - start
            rw = ra = 0.0
            t = dense(motion)[0]
            for name, vel, acc in channels:
                f = motion.orientation if name == "orientation" else motion.position
                for w, a in ((f(t, 1), f(t, 2)), motion.sampled(32, name)[1:]):
                    if args.per_axis:
                        rw = max(rw, (np.abs(w) / vel).max())
                        ra = max(ra, (np.abs(a) / acc).max())
                    else:
                        rw = max(rw, np.linalg.norm(w, axis=1).max() / vel)
                        ra = max(ra, np.linalg.norm(a, axis=1).max() / acc)
            rows += 1
            over += max(rw, ra) > 1.001
            stretched += motion.scale > 1.0
            print(
                f"{seed} {method:12s} n={n} T={motion.duration:.6g} "
                f"acc={motion.accuracy:.2e} scale={motion.scale:.6f} rw={rw:.6f} "
                f"ra={ra:.6f} t={took:.2f}s",
                flush=True,
            )
    print(f"{rows} motions: {over} over a limit by more than 0.1%, {stretched} stretched")


if __name__ == "__main__":
    main()
