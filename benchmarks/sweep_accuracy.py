"""Sweep: how close ``motion.accuracy`` is to the error it bounds.

    python benchmarks/sweep_accuracy.py

Every method on five families (the weld seam with and without its key times, the paper's three
poses, 8 random keys with and without uneven times), from first grids of 50, 100 and the default
intervals, limits 1 rad/s and 2 rad/s^2. The error of each duration is measured against the same
path timed to rtol = 1e-6 on a 4000-interval first grid (agreeing with the independent
reference of tests/_timing_reference.py to about 3e-7 on the seam). A row is "short" when the
error exceeds the stated accuracy (by more than 2e-6); the last line gives the ratio accuracy /
error (errors above 2e-6). A measurement, not a test: nothing here asserts (the oracle tests
check the bound against the independent reference).
"""

import logging

import numpy as np

import quatplan as qp
from quatplan.app import examples


def families():
    seam = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
    paper = np.array([[1, 0, 0, 0], [0.7071, 0.7071, 0, 0], [0.5, 0.5, 0.5, 0.5]], float)
    paper /= np.linalg.norm(paper, axis=1)[:, None]
    rk = np.random.default_rng(3).normal(size=(8, 4))
    rk /= np.linalg.norm(rk, axis=1)[:, None]
    return [
        ("seam, times", seam, examples.WELD_SEAM_TIMES),
        ("seam", seam, None),
        ("paper", paper, None),
        ("8 random", rk, None),
        ("8 random, times", rk, [0, 0.3, 1, 1.1, 3, 3.2, 5, 9]),
    ]


def main():
    logging.disable(logging.WARNING)
    ratios, short, runs = [], 0, 0
    for name, keys, times in families():
        for method in qp.METHODS:
            try:
                curve = qp.Curve(keys, method, times=times)
            except ValueError:
                continue
            ref = qp.time_optimal(curve, 1.0, 2.0, rtol=1e-6, grid=4000).duration
            for grid in (50, 100, None):
                motion = qp.time_optimal(curve, 1.0, 2.0, grid=grid)
                err = motion.duration / ref - 1
                runs += 1
                bad = err > motion.accuracy + 2e-6 or err < -2e-6
                short += bad
                if err > 2e-6:
                    ratios.append(motion.accuracy / err)
                print(
                    f"{name:16s} {method:12s} grid={grid} n={len(motion.grid)} "
                    f"error={err:+.2e} accuracy={motion.accuracy:.2e}{'  SHORT' if bad else ''}"
                )
    r = np.array(ratios)
    print(
        f"{runs} runs: {short} short; accuracy / error {r.min():.2f} to {r.max():.2f} "
        f"(median {np.median(r):.2f})"
    )


if __name__ == "__main__":
    main()
