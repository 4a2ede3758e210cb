"""Side-by-side benchmark: quatplan against scipy, numpy-quaternion, pytransform3d, InterpolatePy.

    python benchmarks/bench_interpolation.py [--sizes 1e5 1e6 1e7] [--repeat 3]
                                             [--scalar-max 1e6] [--out FILE]

Rows, each at N samples through the same keys (one process, same samples for every library):

- SLERP between 2 keys; the piecewise SLERP and SQUAD curves through 50 keys (``interpolate``,
  the curve built inside the timed call, as a user calls it).
- Angular velocity through 50 keys: quatplan's ``Curve(k50, "spline")(u, 1, frame="body")``
  against scipy's ``RotationSpline(t, R)(u, 1)`` (the same curve: see below), and
  ``Curve(k50, "squad")(u, 1)`` against numpy-quaternion, which has no angular velocity of a
  curve: it offers ``quaternion.angular_velocity(R, t)``, a cubic-spline fit of sampled
  quaternions differentiated as ``2 R' R^-1`` (world frame); it is timed after its ``squad``, the
  whole way from keys to rates (its ``squad`` alone is the row before).
- C2 curves through 50 keys, values and rates: quatplan's ``"c2"`` against scipy's
  ``RotationSpline`` and InterpolatePy's ``SquadC2`` and ``LogQuaternionInterpolation``. These
  are **different curves** through the same keys: the row compares the cost per sample, and the
  label says how far apart they are (largest rotation angle between them, or largest difference
  of angular velocity). quatplan's ``"spline"`` and ``"log_bspline"`` are the same curves as
  scipy's ``RotationSpline`` and InterpolatePy's ``LogQuaternionInterpolation``: their rows are
  like-for-like.
- Building each method's curve through 50, 2,000 and 20,000 keys (``--build-keys``), keys given
  as (n, 4) numpy arrays to every library and any conversion a library needs counted (scipy's
  ``Rotation.from_quat``, InterpolatePy's list of ``Quaternion`` objects), beside the peers
  that build the same kind of curve: scipy's ``Slerp`` for ``"slerp"``, its ``RotationSpline``
  (100 and its default 10 iterations) for ``"spline"``, InterpolatePy's ``SquadC2`` and
  ``LogQuaternionInterpolation`` (C2 curves through the keys) for ``"c2"`` and
  ``"log_bspline"``. ``"squad"`` and ``"squad_timed"`` have no peer: numpy-quaternion's
  ``squad`` builds nothing, it computes its controls inside every call (timed in the SQUAD
  rows). InterpolatePy's ``LogQuaternionInterpolation`` grows quadratically with the keys
  (2 s at 2,000 keys), so it is timed up to ``--build-quadratic-max`` keys (default 2,000).
  The build time per key across the sizes shows the growth (linear: flat per key).
- ``quatplan.time_optimal`` on the 50-key ``"c2"`` curve (omega_max 1 rad/s, alpha_max 2
  rad/s^2): time per call (no peer computes it).

In the rows after the first three the curves are built once, outside the timed calls: the time
is evaluation only. scipy's ``RotationSpline`` runs its solver for at most ``MAX_ITER = 10``
fixed-point iterations; quatplan's ``"spline"`` runs the same construction with 100, so the scipy
reference is a subclass with ``MAX_ITER = 100`` (the same curve; evaluation does not depend on
it). How far scipy's default spline is from it on these keys is printed in the notes.

For every library: best-of-``repeat`` wall time, ns per sample, peak memory traced by tracemalloc
during one call (numpy and the peers' C extensions allocate through numpy's tracked allocator;
pybind11's C++ objects do not, but InterpolatePy's are freed sample by sample), that peak over
the size of the call's output array, and time relative to quatplan (> 1: slower than quatplan).
Each peer's result is compared with quatplan's (sign-tolerant for quaternions); a peer expected
to compute the same curve that does not is labelled with how far it is, not silently compared.
InterpolatePy evaluates one scalar time per call, so it runs in a Python loop over the samples
(``quatplan/peers.py``), with about half of its time spent reading ``w, x, y, z`` off each
returned object; the row also shows its C++ calls alone, results discarded (a lower bound of
any adapter). It is timed up to ``--scalar-max`` samples (default 1e6; at 1e7 one call takes
10-25 s, and each entry makes 1 + ``repeat`` calls). Timing is not a test: nothing here
asserts; the targets are summarised at the end.
"""

from __future__ import annotations

import argparse
import collections
import gc
import platform
import time
import tracemalloc
from pathlib import Path

import numpy as np
import scipy
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

import quatplan as qp
from quatplan.app import peers

try:
    import quaternion as npq  # registers np.slerp_vectorized and np.squad_vectorized
except ImportError:  # pragma: no cover - benchmark peers are optional
    npq = None
try:
    import pytransform3d
    from pytransform3d.batch_rotations import quaternion_slerp_batch
except ImportError:  # pragma: no cover
    pytransform3d = quaternion_slerp_batch = None

#: A peer that should compute quatplan's curve must agree within this (rad for quaternions,
#: relative to the largest |omega| for rates).
SAME_TOL = 1e-6
#: The time_optimal limits of the issue.
OMEGA_MAX, ALPHA_MAX = 1.0, 2.0
#: The targets of the issue: peak traced memory over the output on every rate row from
#: ``MEMORY_FROM`` samples on.
MEMORY_TARGET = 1.3
MEMORY_FROM = 1e6
#: Key counts of the construction rows, and at least this many seconds of repeats per entry
#: (a 50-key build takes well under a millisecond: best of many calls, not of 3).
BUILD_KEYS = (50, 2000, 20000)
BUILD_SECONDS = 0.3


def make_keys(n, seed=7):
    """n random key poses with consecutive rotations of at most ~60 degrees."""
    rng = np.random.default_rng(seed)
    steps = qp.from_axis_angle(rng.normal(size=(n, 3)), rng.uniform(0.2, 1.0, n))
    keys = [np.array([1.0, 0, 0, 0])]
    for s in steps[1:]:
        keys.append(qp.multiply(keys[-1], s))
    return qp.hemisphere_consistent(qp.normalize(np.array(keys)))


def scipy_rot(q):
    return Rotation.from_quat(np.roll(q, -1, axis=-1))


def rotation_gap(a, b):
    """Largest rotation angle (rad) between two (N, 4) quaternion arrays, sign-blind:
    :func:`quatplan.rotation_angle`, which resolves small angles (``2 arccos |a . b|`` cannot
    below ~4e-8 rad)."""
    return float(qp.rotation_angle(a, b).max())


class Row:
    """One benchmark row: quatplan and its peers, computing values, rates, or one call."""

    def __init__(self, name, kind, n=None, keys=None, method=None):
        self.name, self.kind, self.n = name, kind, n  # kind: "values", "rates" or "call"
        self.keys, self.method = keys, method  # of a construction row
        self.libs = []

    def add(self, label, fn, same=True):
        """``same``: the peer is meant to compute quatplan's curve (checked); False: another
        curve through the same keys (its distance is reported); None: ``fn`` returns nothing
        (a cost shown for reference, not compared)."""
        self.libs.append((label, fn, same))
        return self


def build_curves(k50):
    """Every curve through the 50 keys, built once (their build is timed in its own row)."""
    t50 = np.arange(50.0)
    c = {
        "spline": qp.Curve(k50, "spline"),
        "squad": qp.Curve(k50, "squad"),
        "c2": qp.Curve(k50, "c2"),
        "log_bspline": qp.Curve(k50, "log_bspline"),
        "scipy": peers.scipy_rotation_spline(k50, t50, max_iter=100),
        "scipy10": RotationSpline(t50, scipy_rot(k50)),
    }
    if peers.HAS_INTERPOLATEPY:
        c["ip_squad_c2"] = peers.interpolatepy_squad_c2(k50, t50)
        c["ip_log"] = peers.interpolatepy_log_quaternion(k50, t50)
    return c


def cases(n_samples, curves, scalar_max, notes):
    """The rows at ``n_samples`` samples."""
    k2 = make_keys(2)
    t = np.linspace(0.0, 1.0, n_samples)
    k50 = make_keys(50)
    u = np.linspace(0.0, 49.0, n_samples)
    out = []

    row = Row("slerp, 2 keys", "values").add("quatplan", lambda: qp.slerp(k2[0], k2[1], t))
    sl2 = Slerp([0.0, 1.0], scipy_rot(k2))
    row.add("scipy Slerp", lambda: np.roll(sl2(t).as_quat(), 1, axis=-1))
    if npq is not None:
        a, b = npq.from_float_array(k2)
        row.add("numpy-quaternion slerp", lambda: npq.as_float_array(np.slerp_vectorized(a, b, t)))
    if quaternion_slerp_batch is not None:
        row.add(
            "pytransform3d batch slerp",
            lambda: quaternion_slerp_batch(k2[0], k2[1], t, shortest_path=True),
        )
    out.append(row)

    row = Row("interpolate slerp, 50 keys", "values")
    row.add("quatplan", lambda: qp.interpolate(k50, u, "slerp"))
    sl50 = Slerp(np.arange(50.0), scipy_rot(k50))
    row.add("scipy Slerp", lambda: np.roll(sl50(u).as_quat(), 1, axis=-1))
    if npq is not None:
        R = npq.from_float_array(k50)

        def npq_piecewise():
            i = np.minimum(np.floor(u).astype(np.intp), 48)
            return npq.as_float_array(np.slerp_vectorized(R[i], R[i + 1], u - i))

        row.add("numpy-quaternion slerp", npq_piecewise)
    if quaternion_slerp_batch is not None:
        bounds = np.searchsorted(u, np.arange(1.0, 49.0), side="left")
        edges = np.concatenate(([0], bounds, [u.size]))

        def pt3d_piecewise():  # a loop over the 49 segments, not over samples
            res = np.empty((u.size, 4))
            for i in range(49):
                sl = slice(edges[i], edges[i + 1])
                res[sl] = quaternion_slerp_batch(k50[i], k50[i + 1], u[sl] - i, shortest_path=True)
            return res

        row.add("pytransform3d batch slerp", pt3d_piecewise)
    out.append(row)

    row = Row("interpolate squad, 50 keys", "values")
    row.add("quatplan", lambda: qp.interpolate(k50, u, "squad"))
    if npq is not None:
        R = npq.from_float_array(k50)
        tk = np.arange(50.0)
        row.add("numpy-quaternion squad", lambda: npq.as_float_array(npq.squad(R, tk, u)))
    out.append(row)

    # ---- angular velocity (issue 9, item 5.1) ------------------------------------------------
    cs, csq, cc2, clog = curves["spline"], curves["squad"], curves["c2"], curves["log_bspline"]
    sp = curves["scipy"]
    out.append(
        Row("angular velocity (body), spline, 50 keys", "rates")
        .add("quatplan", lambda: cs(u, 1, frame="body"))
        .add("scipy RotationSpline (MAX_ITER=100)", lambda: sp(u, 1))
    )

    row = Row("angular velocity (world), squad, 50 keys", "rates")
    row.add("quatplan", lambda: csq(u, 1))
    if npq is not None:
        R = npq.from_float_array(k50)
        tk = np.arange(50.0)
        row.add(
            "numpy-quaternion squad + angular_velocity",
            lambda: npq.angular_velocity(npq.squad(R, tk, u), u),
        )
    out.append(row)

    # ---- C2 curves (issue 9, item 5.2) -------------------------------------------------------
    scalar = peers.HAS_INTERPOLATEPY and n_samples <= scalar_max
    if peers.HAS_INTERPOLATEPY and not scalar:
        notes.add(
            f"InterpolatePy is not timed at N > {scalar_max:.0e} (--scalar-max): it "
            "evaluates one time per Python call (~1-2 us with the adapter), 10-25 s per "
            "call at 1e7."
        )
    row = Row("values, spline (scipy's curve), 50 keys", "values")
    row.add("quatplan", lambda: cs(u))
    row.add("scipy RotationSpline (MAX_ITER=100)", lambda: peers.scipy_quaternions(sp(u)))
    out.append(row)

    if scalar:
        ipl = curves["ip_log"]
        out.append(
            Row("values, log_bspline, 50 keys", "values")
            .add("quatplan", lambda: clog(u))
            .add("InterpolatePy LogQuaternionInterpolation", lambda: ipl.quaternions(u))
        )

    row = Row("values, c2, 50 keys", "values")
    row.add("quatplan", lambda: cc2(u))
    row.add(
        "scipy RotationSpline (MAX_ITER=100)", lambda: peers.scipy_quaternions(sp(u)), same=False
    )
    if scalar:
        ips = curves["ip_squad_c2"]
        row.add("InterpolatePy SquadC2", lambda: ips.quaternions(u), same=False)
        row.add("InterpolatePy LogQuaternionInterpolation", lambda: ipl.quaternions(u), same=False)
        tl = u.tolist()

        def ip_calls_only():
            collections.deque(map(ips._evaluate, tl), maxlen=0)

        row.add(
            "InterpolatePy SquadC2, its C++ evaluate calls alone (results discarded)",
            ip_calls_only,
            same=None,
        )
    out.append(row)

    out.append(
        Row("angular velocity (body), c2, 50 keys", "rates")
        .add("quatplan", lambda: cc2(u, 1, frame="body"))
        .add("scipy RotationSpline (MAX_ITER=100)", lambda: sp(u, 1), same=False)
    )
    row = Row("angular velocity (world), c2, 50 keys", "rates")
    row.add("quatplan", lambda: cc2(u, 1))
    if scalar:
        row.add(
            "InterpolatePy SquadC2 evaluate_velocity", lambda: ips.angular_velocity(u), same=False
        )
        notes.add(
            "InterpolatePy LogQuaternionInterpolation has no compiled angular velocity "
            "(its C++ evaluate_velocity is the derivative of the rotation vector); its "
            "get_physical_kinematics is pure Python, ~0.2 ms per sample: not timed."
        )
    out.append(row)
    return out


def build_rows(sizes, quadratic_max, notes):
    """Building each method's curve through ``sizes`` keys, beside the peers that build the
    same kind of curve (keys as numpy arrays everywhere, conversions counted)."""
    rows = []
    for n in sizes:
        k = make_keys(n)
        t = np.arange(float(n))

        def row(method, k=k, n=n):
            r = Row(f"build {method}, {n:,} keys", "call", n=f"{n:,} keys", keys=n, method=method)
            return r.add(f"quatplan {method}", lambda: qp.Curve(k, method))

        rows.append(
            row("slerp").add(
                "scipy Slerp (from_quat counted)", lambda k=k, t=t: Slerp(t, scipy_rot(k))
            )
        )
        rows.append(row("squad"))
        rows.append(row("squad_timed"))
        rows.append(
            row("spline")
            .add(
                "scipy RotationSpline (MAX_ITER=100)",
                lambda k=k, t=t: peers.scipy_rotation_spline(k, t, max_iter=100),
            )
            .add(
                "scipy RotationSpline (default MAX_ITER=10)",
                lambda k=k, t=t: RotationSpline(t, scipy_rot(k)),
            )
        )
        for method in ("c2", "log_bspline"):
            r = row(method)
            if peers.HAS_INTERPOLATEPY:
                r.add("InterpolatePy SquadC2", lambda k=k, t=t: peers.interpolatepy_squad_c2(k, t))
                if n <= quadratic_max:
                    r.add(
                        "InterpolatePy LogQuaternionInterpolation",
                        lambda k=k, t=t: peers.interpolatepy_log_quaternion(k, t),
                    )
            rows.append(r)
        if peers.HAS_INTERPOLATEPY and n > quadratic_max:
            notes.add(
                f"InterpolatePy LogQuaternionInterpolation is not built at more than "
                f"{quadratic_max:,} keys (--build-quadratic-max): its build grows "
                "quadratically (see its time per key at 50 and 2,000 keys)."
            )
    notes.add(
        "squad and squad_timed have no construction peer: numpy-quaternion's squad "
        "computes its controls inside every call (the SQUAD rows time it whole)."
    )
    return rows


def once_rows(curves, notes):
    """``time_optimal`` (a row that does not depend on N)."""
    rows = []
    time_optimal = getattr(qp, "time_optimal", None)
    if time_optimal is None:
        notes.add(
            "time_optimal row skipped: quatplan.time_optimal is absent in this checkout "
            "(rerun after merging the branch that adds it)."
        )
    else:
        c2 = curves["c2"]
        rows.append(
            Row(
                f"time_optimal, c2 curve, 50 keys, omega_max={OMEGA_MAX:g}, "
                f"alpha_max={ALPHA_MAX:g}",
                "call",
                n="1 call",
            ).add("quatplan", lambda: time_optimal(c2, OMEGA_MAX, ALPHA_MAX))
        )
    return rows


def best_time(fn, repeat, seconds=0.0):
    """Best of ``repeat`` calls, and of more while the calls so far took under ``seconds``."""
    best, spent, calls = np.inf, 0.0, 0
    while calls < repeat or spent < seconds:
        gc.collect()
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        best, spent, calls = min(best, dt), spent + dt, calls + 1
    return best


def traced_call(fn):
    """``fn()`` under tracemalloc: (its result, peak bytes allocated during the call)."""
    gc.collect()
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    result = fn()
    peak = tracemalloc.get_traced_memory()[1] - base
    tracemalloc.stop()
    return result, peak


def compare(kind, result, ref):
    """Distance of a peer's result from quatplan's, and its description."""
    if kind == "values":
        gap = rotation_gap(result, ref)
        return gap, f"{np.degrees(gap):.2g} deg"
    diff = float(np.max(np.linalg.norm(np.asarray(result) - ref, axis=1)))
    scale = float(np.max(np.linalg.norm(ref, axis=1)))
    return diff / scale, f"{diff:.2g} rad/u, {diff / scale:.2g} of peak |omega|"


class Notes:
    def __init__(self):
        self.lines = []

    def add(self, line):
        if line not in self.lines:
            self.lines.append(line)


def run_row(row, n, repeat, emit, records, trace=True):
    t_ref = ref = None
    seconds = BUILD_SECONDS if row.keys is not None else 0.0
    for label, fn, same in row.libs:
        if trace:
            result, peak = traced_call(fn)
            t = best_time(fn, repeat, seconds)
        else:  # the untraced first call is one of the repeats
            gc.collect()
            t0 = time.perf_counter()
            result, peak = fn(), None
            t = min(time.perf_counter() - t0, best_time(fn, repeat - 1))
        if t_ref is None:  # quatplan first
            ref = result
        elif row.kind != "call" and same is not None:
            dist, text = compare(row.kind, result, ref)
            if not same:
                label = f"{label} (another curve: {text} apart)"
            elif dist > SAME_TOL:
                label = f"{label} (differs by {text})"
        if t_ref is None:
            t_ref = t
        if row.kind == "call":
            n_text, per, out_bytes = row.n, "-", None
        else:
            n_text, per = f"{n:.0e}", f"{1e9 * t / n:.1f}"
            out_bytes = None if result is None else np.asarray(result).nbytes
        ratio = "-" if out_bytes is None else f"{peak / out_bytes:.2f}"
        mib = "-" if peak is None else f"{peak / 2**20:.1f}"
        emit(
            f"| {row.name} | {n_text} | {label} | {t:.4f} | {per} | {mib} | "
            f"{ratio} | {t / t_ref:.2f} |"
        )
        if same is None:
            continue  # a reference cost, not a peer's result
        records.append(
            dict(
                row=row.name,
                n=n,
                lib=label,
                t=t,
                kind=row.kind,
                quatplan=label.startswith("quatplan"),
                ratio=t / t_ref,
                mem=None if out_bytes is None else peak / out_bytes,
                keys=row.keys,
                method=row.method,
            )
        )


def summary(records, emit):
    """The issue's targets, read off the table: each stated, with whether it is met."""
    emit("")
    emit("Targets (issue 20):")
    slower = [r for r in records if not r["quatplan"] and r["ratio"] < 1.0]
    if slower:
        emit(
            "- quatplan at or ahead of the fastest peer on every row: no. Faster than "
            "quatplan: "
            + "; ".join(
                f"{r['lib']} on '{r['row']}' at {r['n']:.0e} ({1 / r['ratio']:.2f}x "
                "quatplan's speed)"
                if r["kind"] != "call"
                else f"{r['lib']} on '{r['row']}' ({r['ratio']:.2f} of quatplan's time)"
                for r in slower
            )
            + "."
        )
    else:
        emit("- quatplan at or ahead of the fastest peer on every row: yes.")
    builds = [r for r in records if r["keys"] is not None]
    if builds:
        parts = []
        for method in dict.fromkeys(r["method"] for r in builds):
            mine = {r["keys"]: r["t"] for r in builds if r["method"] == method and r["quatplan"]}
            text = ", ".join(f"{1e3 * t:.3g} ms" for t in mine.values())
            peers_here = [r for r in builds if r["method"] == method and not r["quatplan"]]
            behind = sorted(
                {f"{r['keys']:,}" for r in peers_here if r["ratio"] < 1.0},
                key=lambda x: int(x.replace(",", "")),
            )
            verdict = (
                "no peer"
                if not peers_here
                else "ahead of every peer at every size"
                if not behind
                else f"behind a peer at {', '.join(behind)} keys"
            )
            sizes = sorted(mine)
            growth = ""
            if len(sizes) > 1:
                per = [mine[s] / s for s in sizes]
                growth = (
                    f"; per key {per[-1] / per[0]:.2f}x from {sizes[0]:,} to "
                    f"{sizes[-1]:,} keys, {per[-1] / per[-2]:.2f}x from {sizes[-2]:,}"
                )
            parts.append(f"{method} {text} ({verdict}{growth})")
        emit(
            f"- construction at {', '.join(f'{s:,}' for s in sorted({r['keys'] for r in builds}))}"
            " keys, at or ahead of the fastest peer, cost linear in the keys (per-key ratio "
            "near 1 or below): " + "; ".join(parts) + "."
        )
    mine = [r for r in records if r["quatplan"] and r["kind"] != "call"]
    flat = []
    for name in dict.fromkeys(r["row"] for r in mine):
        per = {r["n"]: 1e9 * r["t"] / r["n"] for r in mine if r["row"] == name}
        if len(per) > 1:
            lo, hi = min(per.values()), max(per.values())
            flat.append(f"{name}: {lo:.0f}-{hi:.0f} ns ({hi / lo:.2f}x)")
    if flat:
        emit("- per-sample cost across sizes (quatplan; min-max, ratio): " + "; ".join(flat) + ".")
    rates = [r for r in mine if r["kind"] == "rates" and r["n"] >= MEMORY_FROM]
    if rates:
        sizes = sorted({r["n"] for r in rates})
        over = [
            f"{r['row']} at {r['n']:.0e} {r['mem']:.2f}" for r in rates if r["mem"] > MEMORY_TARGET
        ]
        worst = max(r["mem"] for r in rates)
        emit(
            f"- peak traced memory at most {MEMORY_TARGET} x output on every rate row at "
            f"N = {', '.join(f'{s:.0e}' for s in sizes)}: "
            + (f"yes (at most {worst:.2f})." if not over else "no: " + "; ".join(over) + ".")
        )


def versions():
    return (
        f"# python {platform.python_version()}, numpy {np.__version__}, scipy "
        f"{scipy.__version__}, numpy-quaternion {getattr(npq, '__version__', 'absent')}, "
        f"pytransform3d {getattr(pytransform3d, '__version__', 'absent')}, InterpolatePy "
        f"{peers.INTERPOLATEPY_VERSION or 'absent'}, quatplan {qp.__version__}, "
        f"{platform.machine()}"
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", type=float, default=[1e5, 1e6, 1e7])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument(
        "--scalar-max",
        type=float,
        default=1e6,
        help="largest N at which peers that evaluate one sample per call are timed",
    )
    ap.add_argument(
        "--no-trace-calls",
        action="store_true",
        help="skip tracemalloc on the per-call rows (time_optimal runs ~10x slower under it)",
    )
    ap.add_argument(
        "--build-keys",
        nargs="+",
        type=int,
        default=list(BUILD_KEYS),
        help="key counts of the construction rows",
    )
    ap.add_argument(
        "--build-quadratic-max",
        type=int,
        default=2000,
        help="most keys at which InterpolatePy's LogQuaternionInterpolation "
        "(quadratic build) is built",
    )
    ap.add_argument("--out", type=Path, help="also write the table to this file")
    args = ap.parse_args(argv)
    lines = []

    def emit(line):
        print(line, flush=True)
        lines.append(line)

    emit(versions())
    emit("| row | N | library | time (s) | ns/sample | peak MiB | peak/output | time vs quatplan |")
    emit("|---|---|---|---|---|---|---|---|")
    notes, records = Notes(), []
    k50 = make_keys(50)
    curves = build_curves(k50)
    u_check = np.linspace(0.0, 49.0, 20001)
    gap10 = rotation_gap(
        peers.scipy_quaternions(curves["scipy10"](u_check)),
        peers.scipy_quaternions(curves["scipy"](u_check)),
    )
    notes.add(
        f"scipy's default RotationSpline (MAX_ITER=10) and the MAX_ITER=100 one are "
        f"{np.degrees(gap10):.2g} deg apart on these 50 keys (20001 samples)."
    )
    # What is alive before the timed calls (modules, the curves, a test session's objects when
    # main runs in-process) is frozen out of the collector, so that the gc.collect() before each
    # timing scans only what the calls made: quick, and the same whatever imported us.
    gc.collect()
    gc.freeze()
    try:
        for n in (int(s) for s in args.sizes):
            for row in cases(n, curves, args.scalar_max, notes):
                run_row(row, n, args.repeat, emit, records)
        for row in build_rows(args.build_keys, args.build_quadratic_max, notes):
            run_row(row, None, args.repeat, emit, records, trace=not args.no_trace_calls)
        for row in once_rows(curves, notes):
            run_row(row, None, args.repeat, emit, records, trace=not args.no_trace_calls)
    finally:
        gc.unfreeze()
    if notes.lines:
        emit("")
        emit("Notes:")
        for line in notes.lines:
            emit(f"- {line}")
    summary(records, emit)
    if args.out is not None:
        args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
