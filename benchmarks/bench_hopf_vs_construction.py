"""Cost per point of the Hopf map (eq. 10) against the construction curve (eqs. 12-13).

    python benchmarks/bench_hopf_vs_construction.py [--n 1000000] [--repeat 5] [--out FILE]

Both are evaluated on the same N interpolated quaternions (the paper's SQUAD curve), through
quatplan's public functions, vectorised. Prints a Markdown table (best-of-repeat wall time, ns
per point, ratio) and optionally writes it to FILE. The paper claims the Hopf map is simpler
and cheaper than eq. (13); notebook 02 shows this table beside the operation counts.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

import quatplan as qp
from quatplan.app.paper import paper_key_poses


def best(fn, repeat):
    t = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t = min(t, time.perf_counter() - t0)
    return t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    keys = paper_key_poses()
    q = qp.interpolate(keys, np.linspace(0, 2, args.n), "squad")
    s0 = np.array([1.0, 0.0, 0.0])
    rows = [
        ("Hopf map, eq. (10): hopf(q)", best(lambda: qp.hopf(q), args.repeat)),
        (
            "construction curve, eqs. (12)-(13): construction_curve(P0, q, s0)",
            best(lambda: qp.construction_curve(keys[0], q, s0), args.repeat),
        ),
    ]
    t_hopf = rows[0][1]
    lines = [
        f"N = {args.n} points, best of {args.repeat}; python {platform.python_version()}, "
        f"numpy {np.__version__}, {platform.machine()}",
        "",
        "| computation | time (s) | ns/point | time vs Hopf |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {name} | {t:.4f} | {1e9 * t / args.n:.1f} | {t / t_hopf:.2f} |" for name, t in rows
    ]
    text = "\n".join(lines)
    print(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
