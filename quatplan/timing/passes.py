r"""The two passes of the timing: how fast the path can be travelled, stage by stage.

On the grid :math:`\sigma_0 < \dots < \sigma_m` the squared path speeds :math:`x_j` are sought,
with a constant path acceleration on each interval, within the limits at the grid points and at
each interval's collocation point (:mod:`quatplan.timing.constraints`: every limit is a set of
pairs :math:`(x_j, x_{j+1})`, convex), from rest to rest. This is the reachability analysis of
TOPP-RA (Pham and Pham, 2018) on this problem's structure:

1. *backward* (:func:`controllable`): :math:`K_j`, the largest :math:`x_j` from which the end
   can still be reached at rest: the largest ``x`` for which some ``y`` in
   :math:`[0, K_{j+1}]` makes :math:`(x, y)` feasible. For fixed ``x`` the feasible ``y`` are
   an interval :math:`[y_{lo}(x), y_{hi}(x)]` (:math:`y_{lo}` convex, :math:`y_{hi}` concave),
   so the feasible ``x`` are an interval from 0. Each limit's own end of it has a closed form
   (the larger root of a quadratic, or a linear bound); the least of them is checked against
   all the limits together, and only where two limits bind at once is it found by bisection.
2. *forward* (:func:`forward`): from :math:`x_0 = 0`, the largest :math:`x_{j+1}`, at most
   :math:`K_{j+1}`, that the limits allow from :math:`x_j`: the least of their upper roots.

The result is the fastest motion on the grid; the stops (corners, cusps, the ends) are grid
points where :math:`K = 0`. The passes are recurrences, each stage depending on the one
before, so they run as loops over Python floats (about a microsecond a stage and limit).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .constraints import LinearRows, NormRows

_INF = math.inf


class Columns(NamedTuple):
    """The rows' arrays as lists of Python floats, for the loops: per norm limit ``(pp, qq,
    pq, aa, dd, qa)``, per linear row ``(lo0, lo1, hi0, hi1)``, and ``low``, the ``(lo0,
    lo1)`` of the linear rows that bound ``y`` from below somewhere."""

    norms: list
    lines: list
    low: list


def _columns(rows) -> Columns:
    """The rows' arrays as :class:`Columns`."""
    norms, lines, low = [], [], []
    for r in rows:
        if isinstance(r, NormRows):
            norms.append(
                (r.pp.tolist(), r.qq.tolist(), r.pq.tolist(), r.aa, r.dd.tolist(), r.qa.tolist())
            )
        elif isinstance(r, LinearRows):
            for k in range(r.lo0.shape[0]):
                lines.append(
                    (r.lo0[k].tolist(), r.lo1[k].tolist(), r.hi0[k].tolist(), r.hi1[k].tolist())
                )
                if (r.lo0[k] > -_INF).any():
                    low.append(lines[-1][:2])
        else:  # pragma: no cover - the limits build only these
            raise TypeError(f"unknown rows {type(r).__name__}")
    return Columns(norms, lines, low)


def _interval(j, x, norms, lines):
    """The feasible ``y`` of stage ``j`` from ``x``: (lo, hi); lo > hi where there is none."""
    lo, hi = -_INF, _INF
    for pp, qq, _, aa, dd, qa in norms:
        q = qq[j]
        if q <= 0.0:
            if pp[j] * x * x > aa * (1 + 1e-12):
                return 1.0, 0.0
            continue
        rad = q * aa - dd[j] * x * x
        if rad < 0.0:
            if rad < -1e-12 * q * aa:
                return 1.0, 0.0
            rad = 0.0
        r = math.sqrt(rad)
        c = -qa[j] * x
        a = x + (c - r) / q
        b = x + (c + r) / q
        if a > lo:
            lo = a
        if b < hi:
            hi = b
    for lo0, lo1, hi0, hi1 in lines:
        a = lo0[j] + lo1[j] * x
        b = hi0[j] + hi1[j] * x
        if a > lo:
            lo = a
        if b < hi:
            hi = b
    return lo, hi


def _feasible(j, x, kn, norms, lines):
    lo, hi = _interval(j, x, norms, lines)
    if hi > kn:
        hi = kn
    if lo < 0.0:
        lo = 0.0
    return lo <= hi * (1 + 1e-12) + 1e-300


def _static_bounds(rows, xmax_stage):
    """The part of each stage's bound on ``x_j`` that does not depend on the next stage: a
    norm limit's own extent in ``x`` (where :math:`P \\times Q \\ne 0`), or its bound when
    ``Q = 0``."""
    import numpy as np

    out = np.asarray(xmax_stage, float).copy()
    for r in rows:
        if isinstance(r, NormRows):
            dd = r.dd
            with np.errstate(divide="ignore", invalid="ignore"):
                ext = np.where(dd > 0, np.sqrt(r.qq * r.aa / np.where(dd > 0, dd, 1)), np.inf)
                flat = np.where(
                    (r.qq <= 0) & (r.pp > 0), np.sqrt(r.aa / np.where(r.pp > 0, r.pp, 1)), np.inf
                )
            out[: len(ext)] = np.minimum(out[: len(ext)], np.minimum(ext, flat))
    return out


def controllable(delta, xmax, rows, cols=None):
    """The backward pass: the controllable upper bounds ``K`` (a list, one per grid point).

    Parameters
    ----------
    delta : sequence of float, length m - 1
        Arc length of each grid interval.
    xmax : sequence of float, length m
        The bound on ``x`` at each grid point (velocity limits, 0 at stops and at the ends).
    rows : list of NormRows or LinearRows
        The limits at the collocation points, one entry per stage.
    cols : optional
        ``_columns(rows)``, if already made (the forward pass takes the same).

    Each stage's bound is first taken as the least of the limits' own bounds (closed forms);
    where two limits bind at once that is too high, which a vectorised check of all stages
    finds, and the pass is then redone from the highest such stage with every stage checked.
    """
    import numpy as np

    cols = _columns(rows) if cols is None else cols
    static = _static_bounds(rows, xmax[:-1]).tolist() + [xmax[-1]]
    K = _controllable(delta, static, cols, checked=None)
    moving = np.asarray(delta) > 0
    check = np.zeros(len(delta), bool)
    for _ in range(len(delta) + 1):
        y_lo, y_hi = stage_bounds(rows, np.asarray(K[:-1]))
        kn = np.asarray(K[1:])
        bad = (np.maximum(y_lo, 0.0) > np.minimum(y_hi, kn) * (1 + 1e-9) + 1e-300) & moving
        if not bad.any():
            break
        # redo the pass from the highest bad stage, checking the stages found bad so far
        # (a fix there moves the stages below, which the next check looks at again)
        check |= bad
        K = _controllable(
            delta, static, cols, checked=check.tolist(), start=int(np.flatnonzero(bad).max()), K=K
        )
    return K


def _controllable(delta, static, cols, checked=None, start=None, K=None):
    """The backward pass's loop (see :func:`controllable`) on the stages' static bounds
    (:func:`_static_bounds`, and the last point's) and rows (:func:`_columns`); ``checked``:
    a list of flags, the stages whose bound is tested against all the limits together
    (bisection where it fails); from ``start`` down, with the ``K`` above it as given."""
    norms, lines, low = cols
    # the norm limits' data per stage (and cols.low: the linear ones that bound y from below)
    nrm = [(pp, qq, pq, aa, dd) for pp, qq, pq, aa, dd, _ in norms]
    m = len(static)
    K = [0.0] * m if K is None else list(K)
    start = m - 2 if start is None else start
    if len(nrm) == 1 and not low:  # a curve's limits on the norms
        return _controllable_one(delta, static, cols, checked, start, K)
    for j in range(start, -1, -1):
        kn = K[j + 1]
        best = static[j]
        if delta[j] <= 0.0:  # a stretch that does not move: no time, no change
            K[j] = kn if kn < best else best
            continue
        for pp, qq, pq, aa, dd in nrm:
            x = _lower_root_bound(j, kn, pp, qq, pq, aa, dd)
            if x < best:
                best = x
        for lo0, lo1 in low:
            sl = lo1[j]
            if sl > 0.0 and lo0[j] > -_INF:  # lo0 + lo1 x <= kn bounds x from above
                x = (kn - lo0[j]) / sl
                if x < best:
                    best = x
        if best <= 0.0:
            K[j] = 0.0
            continue
        if best == _INF or (
            checked is not None and checked[j] and not _feasible(j, best, kn, *cols[:2])
        ):
            best = _bisect(j, best, kn, *cols[:2])
        K[j] = best
    return K


def _controllable_one(delta, static, cols, checked, start, K):
    """:func:`_controllable` for one norm limit and no linear bound of ``y`` from below: the
    same arithmetic (:func:`_lower_root_bound`, inline), the stages' values zipped."""
    pp, qq, pq, aa, dd, _ = cols[0][0]
    sqrt = math.sqrt
    kn = K[start + 1]
    s = slice(start, None, -1)
    for j, d, best, p, a2, q, ddj in zip(
        range(start, -1, -1), delta[s], static[s], pq[s], pp[s], qq[s], dd[s], strict=True
    ):
        if d <= 0.0:  # a stretch that does not move: no time, no change
            kn = kn if kn < best else best
            K[j] = kn
            continue
        if p < 0.0 and a2 > 0.0:
            x0 = kn * q / -p
            disc = a2 * aa - ddj * kn * kn
            x = (-p * kn + sqrt(disc)) / a2 if disc > 0.0 else x0
            if x < x0:
                x = x0
            if x < best:
                best = x
        if best <= 0.0:
            best = 0.0
        elif best == _INF or (
            checked is not None and checked[j] and not _feasible(j, best, kn, *cols[:2])
        ):
            best = _bisect(j, best, kn, *cols[:2])
        K[j] = best
        kn = best
    return K


def _bisect(j, best, kn, norms, lines):
    """The largest feasible ``x_j`` below ``best`` (or, if ``inf``, below where one first
    binds), by bisection against all the limits together."""
    hi = best if best < _INF else 1.0
    if best == _INF:  # no bound at all: grow until one binds
        while _feasible(j, hi, kn, norms, lines) and hi < 1e300:
            hi *= 4.0
    lo = 0.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if _feasible(j, mid, kn, norms, lines):
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-13 * hi:
            break
    return lo


def _lower_root_bound(j, kn, pp, qq, pq, aa, dd):
    """A norm limit's bound on ``x_j`` from ``K_{j+1} = kn``: its lower root at most ``kn``
    (``-p x - kn q <= R(x)``, binding only where ``-p x > kn q``; with it
    ``p^2 kn^2 - pp (kn^2 q - aa)``, without its cancellation), else ``inf``."""
    p = pq[j]
    a2 = pp[j]
    if p < 0.0 and a2 > 0.0:
        x0 = kn * qq[j] / -p
        disc = a2 * aa - dd[j] * kn * kn
        x = (-p * kn + math.sqrt(disc)) / a2 if disc > 0.0 else x0
        return x if x > x0 else x0
    return _INF


def forward(delta, K, rows, cols=None):
    """The forward pass: squared path speeds ``x`` (a list), from rest, at most ``K``: the
    least of the limits' upper roots at each stage (``cols``: ``_columns(rows)``, if made)."""
    norms, lines, _ = _columns(rows) if cols is None else cols
    up = [(hi0, hi1) for _, _, hi0, hi1 in lines]
    if len(norms) == 1 and len(up) == 1:
        return _forward_one(delta, K, norms[0], up[0])
    sqrt = math.sqrt
    m = len(K)
    X = [0.0] * m
    x = 0.0
    for j in range(m - 1):
        y = K[j + 1]
        if delta[j] > 0.0:
            for _, qq, _, aa, dd, qa in norms:
                q = qq[j]
                if q <= 0.0:
                    continue
                rad = q * aa - dd[j] * x * x
                b = x + (-qa[j] * x + sqrt(rad if rad > 0.0 else 0.0)) / q
                if b < y:
                    y = b
            for hi0, hi1 in up:
                b = hi0[j] + hi1[j] * x
                if b < y:
                    y = b
        elif x < y:
            y = x
        x = y if y > 0.0 else 0.0
        X[j + 1] = x
    return X


def _forward_one(delta, K, norm, line):
    """:func:`forward` for one norm limit and one linear one (a curve's angular velocity and
    acceleration on their norms): the same arithmetic, the stages' values zipped."""
    _, qq, _, aa, dd, qa = norm
    hi0, hi1 = line
    sqrt = math.sqrt
    X = [0.0] * len(K)
    x = 0.0
    rows = zip(delta, K[1:], qq, dd, qa, hi0, hi1, strict=True)
    for j, (d, y, q, ddj, qaj, h0, h1) in enumerate(rows, start=1):
        if d > 0.0:
            if q > 0.0:
                rad = q * aa - ddj * x * x
                b = x + (-qaj * x + sqrt(rad if rad > 0.0 else 0.0)) / q
                if b < y:
                    y = b
            b = h0 + h1 * x
            if b < y:
                y = b
        elif x < y:
            y = x
        x = y if y > 0.0 else 0.0
        X[j] = x
    return X


def stage_bounds(rows, x):
    """The feasible ``y`` of every stage from the ``x`` at its start (array): ``(lo, hi)``
    arrays, as :func:`forward` computes them one by one."""
    import numpy as np

    x = np.asarray(x, float)
    lo = np.full(x.shape, -np.inf)
    hi = np.full(x.shape, np.inf)
    for r in rows:
        if isinstance(r, NormRows):
            q = r.qq
            ok = q > 0
            qs = np.where(ok, q, 1.0)
            rad = np.sqrt(np.maximum(q * r.aa - r.dd * x * x, 0.0))
            lo = np.maximum(lo, np.where(ok, x + (-r.qa * x - rad) / qs, -np.inf))
            hi = np.minimum(hi, np.where(ok, x + (-r.qa * x + rad) / qs, np.inf))
        else:
            lo = np.maximum(lo, (r.lo0 + r.lo1 * x).max(axis=0))
            hi = np.minimum(hi, (r.hi0 + r.hi1 * x).min(axis=0))
    return lo, hi
