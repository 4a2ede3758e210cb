"""An independent time-optimal timing, for the tests of quatplan.timing: another formulation.

Limits on the norms of the angular velocity (W) and acceleration (A) only. The path is sampled
densely and evenly in its own parameter on each segment; the rotation angle theta is the
cumulative trapezoid of |w_s| over those samples, and the grid is evenly spaced in theta
(linear interpolation of the samples). At every grid point the geodesic curvature
kappa = |w_s x a_s| / |w_s|^3 gives the limits x <= min(W^2, A / kappa) on x = theta_dot^2 and
|u| <= sqrt(A^2 - kappa^2 x^2) on u = theta_ddot, imposed at the *left* end of each interval with
u constant on it (explicit collocation, first order; quatplan.timing collocates at the middle
and refines adaptively). Corners: a knot where the one-sided directions of w_s differ by more
than 1e-6 rad (looked at a little inside where a side's speed vanishes, and across a hold).
The duration is extrapolated from two grids (Richardson, first order) and the two grids'
estimates are returned, so that a test can see how far from converged the reference is.

Nothing here is shared with quatplan.timing but the curve's evaluation.
"""

from __future__ import annotations

import math

import numpy as np


def _profile(curve, W, A, n):
    knots = np.asarray(curve.knots, float)
    nseg = len(knots) - 1
    per = max(200, int(4 * n / nseg))
    pieces = []
    for j in range(nseg):
        s = np.linspace(knots[j], knots[j + 1], per + 1)
        side = np.where(s >= knots[j + 1], "left", "right")
        w = np.empty((len(s), 3))
        for sd in ("right", "left"):
            m = side == sd
            if m.any():
                w[m] = curve(s[m], 1, frame="world", side=sd)
        pieces.append((s, np.linalg.norm(w, axis=1)))
    s, th, seg, seg_th, total = _even_grid(pieces, knots, n)
    end = s >= knots[seg + 1]
    w = np.empty((len(s), 3))
    a = np.empty((len(s), 3))
    for sd, m in (("right", ~end), ("left", end)):
        if m.any():
            w[m] = curve(s[m], 1, frame="world", side=sd)
            a[m] = curve(s[m], 2, frame="world", side=sd)
    sp = np.linalg.norm(w, axis=1)
    ok = sp > 1e-12 * max(sp.max(), 1e-300)
    kappa = np.where(ok, np.linalg.norm(np.cross(w, a), axis=1) / np.where(ok, sp, 1) ** 3, 0.0)
    xmax = np.minimum(W * W, np.where(kappa > 0, A / np.where(kappa > 0, kappa, 1), np.inf))
    # corners: the one-sided directions of w_s differ at a knot, or either side of a hold
    # (segments that do not turn), where a vanishing side is looked at a little inside
    still = [t <= 1e-12 * total for t in seg_th]
    k = 1
    while k < nseg:
        e = k
        while e < nseg and still[e]:
            e += 1
        if e >= nseg or still[k - 1]:
            k = e + 1
            continue
        wl = _direction(curve, knots, k, "left")
        wr = _direction(curve, knots, e, "right")
        c = float(np.clip(wl @ wr, -1, 1))
        if math.acos(c) > 1e-6:
            for j in range(k, e + 1):
                xmax[np.searchsorted(s, knots[j])] = 0.0
        k = e + 1
    xmax[0] = xmax[-1] = 0.0
    d = np.diff(th).tolist()
    k2 = (kappa**2).tolist()
    M = xmax.tolist()
    m = len(M)
    K = [0.0] * m
    for j in range(m - 2, -1, -1):
        kn = K[j + 1]
        if d[j] <= 0:
            K[j] = min(M[j], kn)
            continue
        r = 2.0 * d[j]
        qa = 1.0 + r * r * k2[j]
        disc = kn * kn - qa * (kn * kn - r * r * A * A)
        x = (kn + math.sqrt(max(disc, 0.0))) / qa
        K[j] = min(M[j], x)
    X = [0.0] * m
    for j in range(m - 1):
        x = X[j]
        y = x + 2.0 * d[j] * math.sqrt(max(A * A - k2[j] * x * x, 0.0))
        X[j + 1] = min(y, K[j + 1])
    v = np.sqrt(np.array(X))
    dth = np.diff(th)
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = np.where(dth > 0, 2 * dth / (v[:-1] + v[1:]), 0.0)
    return float(dt.sum())


def _even_grid(pieces, knots, n):
    """A grid of about ``n`` intervals even in the arc length whose speed is sampled on each
    segment (``pieces``: (s, speed) per segment, trapezoid rule): ``(s, arc, seg, arc of each
    segment, total)``; a segment that does not move gets its first knot only."""
    nseg = len(knots) - 1
    cums, seg_len, start = [], [], 0.0
    for s, sp in pieces:
        cum = start + np.concatenate([[0.0], np.cumsum(0.5 * (sp[1:] + sp[:-1]) * np.diff(s))])
        cums.append(cum)
        seg_len.append(cum[-1] - start)
        start = cum[-1]
    total = start
    gs, garc, gseg = [], [], []
    for j, ((s, _), cum) in enumerate(zip(pieces, cums, strict=True)):
        count = max(2, int(math.ceil(n * seg_len[j] / total))) if seg_len[j] > 1e-12 * total else 1
        targets = np.linspace(cum[0], cum[-1], count + 1)[:-1]
        gs.append(np.interp(targets, cum, s))
        garc.append(targets)
        gseg.append(np.full(count, j))
    gs.append(knots[-1:])
    garc.append(np.array([total]))
    gseg.append(np.array([nseg - 1]))
    return (np.concatenate(gs), np.concatenate(garc), np.concatenate(gseg), seg_len, total)


def _direction(curve, knots, k, side):
    """The unit direction of w_s at knot k from one side; where it vanishes there, 1e-6 of
    the segment inside."""
    w = curve(np.array([knots[k]]), 1, frame="world", side=side)[0]
    width = knots[k + 1] - knots[k] if side == "right" else knots[k] - knots[k - 1]
    inside = knots[k] + (1e-6 if side == "right" else -1e-6) * width
    w_in = curve(np.array([inside]), 1, frame="world", side=side)[0]
    if np.linalg.norm(w) <= 1e-6 * np.linalg.norm(w_in):
        w = w_in
    return w / np.linalg.norm(w)


def reference_duration(curve, W, A, n=20000, rtol=1e-5, max_n=640_000):
    """The time-optimal duration (s) under norm limits W, A: ``(extrapolated, spread)``.

    The grid is doubled from ``n`` and each pair of grids extrapolated (the error is first
    order in the step) until two successive extrapolations differ by less than ``rtol``, or
    the grid reaches ``max_n``; ``spread`` is their difference, the reference's own
    uncertainty. (A fixed pair, 20,000 and 40,000 points, was 7e-4 short of converged on a
    squad_timed path under W = 0.1, A = 0.01: its acceleration phases are long, and the
    first-order error of its grids large.)"""
    t1 = _profile(curve, W, A, n)
    previous = None
    while True:
        n *= 2
        t2 = _profile(curve, W, A, n)
        ext = 2.0 * t2 - t1
        if previous is not None and (abs(ext - previous) < rtol * ext or n >= max_n):
            return ext, abs(ext - previous)
        previous, t1 = ext, t2


# ------------------------------------------------------------------ a tool path ---------------


def _tool_profile(path, W, A, V, Acc, L, n):
    knots = np.asarray(path.knots, float)
    nseg = len(knots) - 1
    per = max(200, int(4 * n / nseg))
    pieces = []
    for j in range(nseg):
        s = np.linspace(knots[j], knots[j + 1], per + 1)[:-1]
        s = np.concatenate([s, [knots[j + 1]]])
        wj, pj = _tool_rates_on(path, s, j, 1)
        pieces.append((s, np.sqrt(np.sum(wj**2, axis=1) + np.sum(pj**2, axis=1) / L**2)))
    s, z, seg, _, _ = _even_grid(pieces, knots, n)
    # geometry per unit of zeta: w_z = w_s / z_s, a_z = (a_s - w_z z_ss) / z_s^2, z_ss = V.V_s
    # / z_s over the stacked vector V = (w_s, p_s / L); where z_s vanishes (a rest end), a
    # little inside the segment
    width = np.diff(knots)[seg]
    w1, p1 = _tool_rates_on(path, s, seg, 1)
    zs = np.sqrt(np.sum(w1**2, axis=1) + np.sum(p1**2, axis=1) / L**2)
    small = zs <= 1e-9 * max(zs.max(), 1e-300)
    if small.any():
        inward = np.where(s[small] >= knots[seg[small] + 1], -1e-6, 1e-6) * width[small]
        s = s.copy()
        s[small] += inward
        w1, p1 = _tool_rates_on(path, s, seg, 1)
        zs = np.sqrt(np.sum(w1**2, axis=1) + np.sum(p1**2, axis=1) / L**2)
    w2, p2 = _tool_rates_on(path, s, seg, 2)
    zss = (np.sum(w1 * w2, axis=1) + np.sum(p1 * p2, axis=1) / L**2) / zs
    geo = []
    for v1, v2, vel, acc in ((w1, w2, W, A), (p1, p2, V, Acc)):
        vz = v1 / zs[:, None]
        az = (v2 - vz * zss[:, None]) / zs[:, None] ** 2
        geo.append((vz, az, vel, acc))
    m = len(s)
    M = np.full(m, np.inf)
    for vz, _, vel, _ in geo:
        e = np.sum(vz**2, axis=1)
        M = np.minimum(M, np.where(e > 0, vel * vel / np.where(e > 0, e, 1), np.inf))
    # corners: the stacked direction jumps at a knot
    for k in range(1, nseg):
        a1, b1 = _tool_rates_on(path, np.array([knots[k]]), np.array([k - 1]), 1)
        a2, b2 = _tool_rates_on(path, np.array([knots[k]]), np.array([k]), 1)
        u1 = np.concatenate([a1[0], b1[0] / L])
        u2 = np.concatenate([a2[0], b2[0] / L])
        n1, n2 = np.linalg.norm(u1), np.linalg.norm(u2)
        if n1 == 0 or n2 == 0 or math.acos(float(np.clip(u1 @ u2 / (n1 * n2), -1, 1))) > 1e-6:
            M[np.searchsorted(s, knots[k])] = 0.0
    M[0] = M[-1] = 0.0
    coeffs = [
        (
            np.sum(vz**2, axis=1).tolist(),
            np.sum(vz * az, axis=1).tolist(),
            np.sum(az**2, axis=1).tolist(),
            acc * acc,
        )
        for vz, az, _, acc in geo
    ]

    def bounds(j, x):
        lo, hi = -math.inf, math.inf
        for e, b, aa, AA in coeffs:
            ej, bj = e[j], b[j]
            if ej <= 0:
                if aa[j] * x * x > AA:
                    return math.inf, -math.inf
                continue
            r = ej * AA - (ej * aa[j] - bj * bj) * x * x
            if r < 0:
                return math.inf, -math.inf
            r = math.sqrt(r)
            lo, hi = max(lo, (-bj * x - r) / ej), min(hi, (-bj * x + r) / ej)
        return lo, hi

    d = np.diff(z).tolist()
    Ml = M.tolist()
    K = [0.0] * m
    for j in range(m - 2, -1, -1):
        if d[j] <= 0:
            K[j] = min(Ml[j], K[j + 1])
            continue

        def ok(x, j=j):
            lo, hi = bounds(j, x)
            return lo <= hi and x + 2 * d[j] * lo <= K[j + 1] * (1 + 1e-12)

        top = min(Ml[j], 1e30)
        if ok(top):
            K[j] = top
            continue
        a, b = 0.0, top
        for _ in range(48):
            mid = 0.5 * (a + b)
            a, b = (mid, b) if ok(mid) else (a, mid)
        K[j] = a
    X = [0.0] * m
    for j in range(m - 1):
        lo, hi = bounds(j, X[j])
        step = X[j] + 2.0 * d[j] * hi if hi > lo else X[j]
        X[j + 1] = max(0.0, min(step, K[j + 1]))
    v = np.sqrt(np.array(X))
    dz = np.diff(z)
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = np.where(dz > 0, 2 * dz / (v[:-1] + v[1:]), 0.0)
    return float(dt.sum())


def _tool_rates_on(path, s, seg, order):
    """Angular and linear rates on explicit segments (the segment of each point given)."""
    s = np.asarray(s, float)
    seg = np.broadcast_to(np.asarray(seg, int), s.shape)
    knots = np.asarray(path.knots, float)
    left = s >= knots[seg + 1]
    w, p = np.empty((len(s), 3)), np.empty((len(s), 3))
    for sd, m in (("right", ~left), ("left", left)):
        if m.any():
            w[m] = path.orientation(s[m], order, frame="world", side=sd)
            p[m] = path.position(s[m], order, side=sd)
    return w, p


def reference_tool_duration(path, W, A, V, Acc, n=4000, rtol=2e-5, max_n=128_000):
    """The time-optimal duration (s) of a tool path under norm limits W, A (angular), V, Acc
    (linear): ``(extrapolated, on m, on 2m)``, with ``m`` doubled from ``n`` until the
    extrapolation and the finer grid differ by less than ``rtol`` (or ``2m`` reaches
    ``max_n``). The grid is even in a combined length with a length per radian of 0.37 V / W
    (quatplan.timing takes V / W): another parametrisation."""
    L = 0.37 * V / W
    t1 = _tool_profile(path, W, A, V, Acc, L, n)
    while True:
        n *= 2
        t2 = _tool_profile(path, W, A, V, Acc, L, n)
        ext = 2.0 * t2 - t1
        if abs(t2 - ext) < rtol * ext or n >= max_n:
            return ext, t1, t2
        t1 = t2
