r"""The fastest rest-to-rest traversal of a path within its limits: :func:`time_optimal`.

The steps, each in its own module:

1. :class:`~quatplan.timing.path.PathGeometry`: the path by its arc length, its stops (corners
   at knots, cusps), and a grid that follows its length and its turning;
2. :mod:`~quatplan.timing.constraints`: every limit as bounds on ``x`` and intervals of ``u``
   on that grid;
3. :mod:`~quatplan.timing.passes`: the backward and forward passes, in closed form;
4. :class:`~quatplan.timing.motion.Motion`: the timed path, checked at 9 points of every grid
   interval (both ends included) against every limit; an interval that exceeds one by more
   than :data:`LIMIT_TOL` (in time) is halved, and what a few rounds leave is taken out by
   stretching the time;
5. refinement: the duration on the grid is compared with the duration on every other point
   of it; while they differ by more than ``rtol``, the intervals where the two differ most are
   halved; that difference is the motion's :attr:`~quatplan.timing.motion.Motion.accuracy`.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_float_array, check_positive
from .constraints import AccelerationLimit, VelocityLimit
from .grid import Grid, coarsened
from .motion import Motion
from .passes import controllable, forward, stage_bounds
from .path import Channel, PathGeometry, PointGeometry, sided

#: The limits time_optimal accepts (rad/s and rad/s^2): far beyond any arm's, where the
#: squared speeds of the timing stay well inside double precision.
LIMIT_RANGE = (1e-12, 1e12)
#: A path that turns by less than this (rad) does not turn: its rates are rounding noise (the
#: logarithm of a near-identity quaternion is accurate to about 1e-8 rad), and there is
#: nothing to time.
STILL_ANGLE = 1e-6
#: The first grid of the refinement (intervals), and the finest it goes to (or 100 intervals a
#: segment, if more).
START_INTERVALS, MAX_INTERVALS = 250, 64000
#: Default relative tolerance of the duration: the refinement stops when doubling the grid
#: changes it by less than this (the timing issue asks for 0.05% of the converged optimum).
RTOL = 4e-4


def check_curve(curve):
    """Check the duck-typed curve interface; return ``(lo, hi, knots)``."""
    if not callable(curve):
        raise ValueError(f"Expected curve to be callable as curve(u, order, ...), got {curve!r}")
    for attr in ("domain", "knots"):
        if not hasattr(curve, attr):
            raise ValueError(f"Expected curve to have a '{attr}' attribute "
                             "(the interface of quatplan.Curve)")
    try:
        lo, hi = (float(v) for v in curve.domain)
    except (TypeError, ValueError):
        raise ValueError(f"Expected curve.domain to be two numbers (lo, hi), got {curve.domain!r}"
                         ) from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError(f"Expected curve.domain with finite lo < hi, got {(lo, hi)!r}")
    knots = as_float_array(curve.knots, "curve.knots")
    if knots.ndim != 1 or knots.size < 2:
        raise ValueError(f"Expected curve.knots of shape (n,) with n >= 2, got {knots.shape}")
    if np.any(np.diff(knots) <= 0):
        raise ValueError("Expected curve.knots to be strictly increasing")
    if knots[0] != lo or knots[-1] != hi:
        raise ValueError(f"Expected curve.knots to start at curve.domain[0] = {lo:g} and end at "
                         f"curve.domain[1] = {hi:g}, got {knots[0]:g} .. {knots[-1]:g}")
    return lo, hi, knots


def check_limit(value, name: str, per_axis: bool, unit: str = "rad/s or rad/s^2") -> np.ndarray:
    """A positive finite limit: a scalar, or (per axis) a scalar or 3 numbers -> shape (3,)."""
    arr = as_float_array(value, name)
    if per_axis:
        if arr.shape not in ((), (3,)):
            raise ValueError(f"Expected {name} to be a number or 3 numbers (per axis), "
                             f"got shape {arr.shape}")
        arr = np.broadcast_to(arr, (3,)).astype(float)
    elif arr.shape != ():
        raise ValueError(f"Expected {name} to be a number (a limit on the norm; pass "
                         f"per_axis=True for per-axis limits), got shape {arr.shape}")
    if np.any(arr <= 0):
        raise ValueError(f"Expected {name} > 0, got {value!r}")
    if np.any(arr < LIMIT_RANGE[0]) or np.any(arr > LIMIT_RANGE[1]):
        raise ValueError(f"Expected {name} between {LIMIT_RANGE[0]:g} and {LIMIT_RANGE[1]:g} "
                         f"({unit}), got {value!r}: quatplan times paths within these limits, "
                         "far beyond any arm's, where the squared speeds of the timing stay "
                         "well inside double precision")
    return arr


def _check_flag(value, name: str) -> None:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"Expected {name} to be True or False, got {value!r}")


def orientation_channel(curve, knots) -> Channel:
    """The curve's orientation as a channel: its world angular velocity and acceleration per
    unit of its parameter, checked for shape and finiteness. A :class:`quatplan.Curve` is asked
    on explicit segments (one call per evaluation); anything else through
    ``curve(s, order, frame="world", side=...)``."""
    def checked(out, s, order):
        out = np.asarray(out, dtype=float)
        if out.shape != s.shape + (3,):
            raise ValueError(f"Expected curve(s, {order}) to return shape {s.shape + (3,)}, "
                             f"got {out.shape}")
        if not np.isfinite(out).all():
            raise ValueError(f"curve(s, {order}) returned NaN or inf")
        return out

    from .._curve import Curve

    if isinstance(curve, Curve):
        width = np.diff(knots)

        def rates(s, seg, order):
            h = np.clip((s - knots[seg]) / width[seg], 0.0, 1.0)
            return checked(curve.on_segments(seg, h, order, "world"), s, order)

        def both(s, seg):
            h = np.clip((s - knots[seg]) / width[seg], 0.0, 1.0)
            w, a = curve.rates_on_segments(seg, h, "world")
            return checked(w, s, 1), checked(a, s, 2)

        return Channel("orientation", rates, 1.0, both)

    def call(s, order, side):
        try:
            out = curve(s, order, frame="world", side=side)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"curve(s, {order}) failed on the timing grid: {exc}") from None
        return checked(out, s, order)

    return Channel("orientation", sided(call, knots), 1.0)


def _stop_points(path: PathGeometry, s: np.ndarray) -> np.ndarray:
    """Indices of grid points where the motion rests: the ends, the corners, the cusps."""
    at = [0, len(s) - 1]
    at += np.searchsorted(s, path.knots[path.stop_knots]).tolist()
    at += np.searchsorted(s, path.cusps).tolist()
    return np.unique(np.asarray(at, dtype=int))


class _Stages:
    """The timing problem on one grid: bounds, and the passes' solution."""

    def __init__(self, grid: Grid, limits, caps: _Caps | None = None):
        path = grid.path
        flag = np.zeros(len(grid.s), bool)
        flag[_stop_points(path, grid.s)] = True
        # the motion could not cross an interval that has a stop at both ends
        grid = grid.split(flag[:-1] & flag[1:])
        self.grid_ = grid
        self.s, self.seg = grid.s, grid.seg
        self.stops = _stop_points(path, grid.s)
        self.speed_r, self.speed_l = grid.speed_r, grid.speed_l
        self.delta, self.lam = grid.delta, grid.lam
        self.grid, self.mids = grid.points, grid.mids
        xmax = np.full(len(self.s), np.inf)
        xmax_acc = xmax.copy()
        rows, acc_rows, vel_rows = [], [], []
        slow = np.ones(len(self.delta)) if caps is None else caps.at(self.s[:-1])
        for lim in limits:
            xmax = np.minimum(xmax, lim.xmax(self.grid[lim.channel]))
            if isinstance(lim, AccelerationLimit):
                xmax_acc = np.minimum(xmax_acc, lim.xmax(self.grid[lim.channel]))
            mid = self.mids[lim.channel]
            if caps is not None and caps.s.size:
                # an interval slowed by g: its velocity limit g times, its acceleration
                # limit g^2 times tighter at its collocation point (the same as rates that
                # many times larger)
                g = slow if isinstance(lim, VelocityLimit) else slow**2
                mid = PointGeometry(w=mid.w * g[:, None], a=mid.a * g[:, None])
            rows.append(lim.rows(mid, self.lam, self.delta))
            (acc_rows if isinstance(lim, AccelerationLimit) else vel_rows).append(rows[-1])
        # and its ends no faster than the velocity limit slowed by g allows
        xmax = xmax / np.maximum(np.append(slow, 1.0), np.insert(slow, 0, 1.0))**2
        xmax[self.stops] = 0.0
        self.rows, self.acc_rows, self.vel_rows, self.xmax = rows, acc_rows, vel_rows, xmax
        K = controllable(self.delta.tolist(), xmax.tolist(), rows)
        self.x = np.asarray(forward(self.delta.tolist(), K, rows))
        # grid points where the motion meets an acceleration limit's speed (the largest x at
        # which some path acceleration keeps it within: a sharp turn there), not at rest
        self.touch = (self.x >= xmax_acc * (1.0 - 1e-9)) & (xmax_acc > 0)

    def sharp_turns(self, limits) -> np.ndarray:
        """How far the direction of travel turns across every interval (from its start to its
        collocation point and on to its end, rad), where the curvature term of an acceleration
        limit is at least a tenth of the limit at one of those points; else 0."""
        from .path import _angle

        turn = np.zeros(len(self.delta))
        x0, x1 = self.x[:-1], self.x[1:]
        xm = (1.0 - self.lam) * x0 + self.lam * x1
        for lim in limits:
            if not isinstance(lim, AccelerationLimit):
                continue
            g, mid = self.grid[lim.channel], self.mids[lim.channel]
            big = ((_ratios(lim, g.a_right[:-1] * x0[:, None]) > 0.1)
                   | (_ratios(lim, mid.a * xm[:, None]) > 0.1)
                   | (_ratios(lim, g.a_left[1:] * x1[:, None]) > 0.1))
            t = _angle(g.w_right[:-1], mid.w) + _angle(mid.w, g.w_left[1:])
            turn = np.maximum(turn, np.where(big, t, 0.0))
        return turn

    def interval_times(self) -> np.ndarray:
        """The time of every interval at its constant path acceleration (s)."""
        v = np.sqrt(self.x)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.delta > 0, 2.0 * self.delta / (v[:-1] + v[1:]), 0.0)

    def duration(self) -> float:
        return float(self.interval_times().sum())

    def _ends(self, limits):
        """The path acceleration at both ends of every interval: on the limit that binds in
        the interval (an interval whose end speed is the highest, or lowest, its collocation
        point allows rides that limit, so it is taken at both ends), else the interval's
        constant one; within the limits at each end. Returns ``(a0, a1, bounds)``, bounds
        ``(lo0, hi0, lo1, hi1)``: the path accelerations the limits allow at the two ends."""
        x0, x1 = self.x[:-1], self.x[1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.where(self.delta > 0, (x1 - x0) / (2.0 * np.where(self.delta > 0,
                                                                        self.delta, 1)), 0.0)
        # riding an acceleration limit: the end speed is the highest (or lowest) the
        # acceleration limits allow at the collocation point (a velocity limit that binds is
        # a cruise, at the interval's own constant acceleration)
        y_lo, y_hi = stage_bounds(self.acc_rows, x0)
        tol = 1e-9 * np.maximum(x1, x0) + 1e-300
        up = x1 >= y_hi - tol
        down = (x1 <= y_lo + tol) & ~up
        # riding a velocity limit: on its bound at both ends (a stop is no velocity limit:
        # an interval that reaches one below the acceleration limits brakes inside it)
        _, v_hi = stage_bounds(self.vel_rows, x0)
        xm0, xm1 = self.xmax[:-1], self.xmax[1:]
        riding = ((x1 >= np.minimum(v_hi, xm1) - tol) & (x0 >= xm0 - tol)
                  & (xm0 > 0) & (xm1 > 0))
        # an interval into (or out of) a stop that rides no limit: the motion brakes inside
        # it, an error of the order of its duration (a switch between two limits elsewhere,
        # from riding an acceleration limit to cruising, say, is of the second order in the
        # interval's length, and the refinement's estimate covers it)
        self.transition = (~up & ~down & ~riding & (np.abs(x1 - x0) > tol) & (self.delta > 0)
                           & ((xm0 <= 0) | (xm1 <= 0)))
        lo0, hi0 = np.full(len(x0), -np.inf), np.full(len(x0), np.inf)
        lo1, hi1 = lo0.copy(), hi0.copy()
        for lim in limits:
            g = self.grid[lim.channel]
            a, b = lim.u_bounds(g.w_right[:-1], g.a_right[:-1], x0)
            lo0, hi0 = np.maximum(lo0, a), np.minimum(hi0, b)
            a, b = lim.u_bounds(g.w_left[1:], g.a_left[1:], x1)
            lo1, hi1 = np.maximum(lo1, a), np.minimum(hi1, b)
        a0 = np.where(up & np.isfinite(hi0), hi0, np.where(down & np.isfinite(lo0), lo0, u))
        a1 = np.where(up & np.isfinite(hi1), hi1, np.where(down & np.isfinite(lo1), lo1, u))
        a0 = np.minimum(np.maximum(a0, np.minimum(lo0, hi0)), hi0)
        a1 = np.minimum(np.maximum(a1, np.minimum(lo1, hi1)), hi1)
        moving = self.delta > 0
        # at a point where the motion meets an acceleration limit's speed (a sharp turn
        # there) the path acceleration is pinned to one value: the motion keeps it there
        t0, t1 = self.touch[:-1], self.touch[1:]
        return (np.where(moving, a0, 0.0), np.where(moving, a1, 0.0),
                (np.where(t0, np.minimum(lo0, hi0), -np.inf), np.where(t0, hi0, np.inf),
                 np.where(t1, np.minimum(lo1, hi1), -np.inf), np.where(t1, hi1, np.inf)))

    def motion(self, curve, path, limits) -> Motion:
        sigma = np.concatenate([[0.0], np.cumsum(self.delta)])
        speeds = (self.speed_r[:-1], self.grid_.speed_m, self.speed_l[1:], self.lam)
        return Motion(curve, path, self.s, self.seg, sigma, self.x, self._ends(limits),
                      speeds, self.s[self.stops[1:-1]])

    def excess(self, motion: Motion, limits) -> np.ndarray:
        """The time factor each interval of ``motion`` needs to be within every limit (1:
        within): at its two ends (one-sided) and at 7 points inside, with the geometry
        interpolated (quadratically in arc length) from its ends and its collocation point;
        beside a point where the path's speed vanishes, at 7 points even in the curve's own
        parameter with the geometry there (:func:`_exact_geometry`)."""
        n = len(self.delta)
        r = np.concatenate([[0.0, 1.0], np.arange(1, 8) / 8.0])[None, :] * np.ones((n, 1))
        i = np.repeat(np.arange(n), r.shape[1]).reshape(n, -1)
        exact = _exact_geometry(self, motion, r)
        if exact is not None:
            r[exact[0]] = exact[1]
            r[exact[0], 0], r[exact[0], 1] = 0.0, 1.0
        x, acc = motion._at_fraction(i, r)
        vel = np.sqrt(x)
        # intervals too short to halve where the geometry changes fast (a sharp turn, a
        # minimum of the path's speed, a point where the motion meets an acceleration
        # limit's speed): the motion itself is checked at 33 times, in up to OWN_CHECKS of
        # them (where a path turns below the rounding of its parameter throughout, as c2's
        # swing through a 3e-7 s interval at 84 s, 49,000 such intervals; the rest keep the
        # interpolated check)
        own = np.flatnonzero(~self.grid_.room() & (self.delta > 0) & (
            motion._exact | self.touch[:-1] | self.touch[1:]
            | (self.sharp_turns(limits) > SHARP_TURN)))
        if own.size > OWN_CHECKS:
            own = np.sort(own[np.argsort(self.delta[own])[-OWN_CHECKS:]])
        if own.size:
            ii = np.repeat(own, 33)
            tau = np.tile(np.linspace(0.0, 1.0, 33), own.size) * motion._dt[ii] * motion.scale
            names = [c.name for c in self.grid_.path.channels]
            evaluated = dict(zip(names, motion._both_rates(ii, tau, range(len(names))),
                                 strict=True))
        # Lagrange weights of the nodes r = 0, lam_m, 1 at r
        m = self.lam[:, None]
        l0 = (r - m) * (r - 1.0) / m
        l1 = r * (r - 1.0) / (m * (m - 1.0))
        l2 = r * (r - m) / (1.0 - m)
        factor = np.ones(n)
        # an interval shorter than TINY_ARC of the path (beside a cusp of a path that
        # detours by 1e6 rad, where halving it follows the rounding of the geometry) is not
        # judged, unless it is too short to halve in its parameter (a turn there is slowed
        # instead, not halved)
        resolved = self.delta > 0
        for lim in limits:
            g, mid = self.grid[lim.channel], self.mids[lim.channel]

            def at(v0, vm, v1):
                return (l0[..., None] * v0[:, None, :] + l1[..., None] * vm[:, None, :]
                        + l2[..., None] * v1[:, None, :])

            w = at(g.w_right[:-1], mid.w, g.w_left[1:])
            a = at(g.a_right[:-1], mid.a, g.a_left[1:])
            if exact is not None:
                # beside a point where the path's speed vanishes (a rest end, a cusp) its
                # curvature does not interpolate: there the geometry at the points themselves,
                # and at the two ends the grid's own (the stages' geometry: a turn at a grid
                # point, where the motion meets its acceleration limit's speed, is checked)
                rows, (we, ae) = exact[0], exact[2][lim.channel]
                w[rows], a[rows] = we, ae
                w[rows, 0], a[rows, 0] = g.w_right[rows], g.a_right[rows]
                w[rows, 1], a[rows, 1] = g.w_left[rows + 1], g.a_left[rows + 1]
            if isinstance(lim, VelocityLimit):
                values = w * vel[..., None]
            else:
                values = w * acc[..., None] + a * x[..., None]
            f = _ratios(lim, values.reshape(-1, 3)).reshape(n, -1).max(axis=1)
            if own.size:
                # an interval too short to halve: the motion itself at 33 times, where a
                # turn sharper than the interpolation follows may lie between those points
                got = evaluated[lim.channel][0 if isinstance(lim, VelocityLimit) else 1]
                f[own] = np.maximum(f[own], _ratios(lim, got).reshape(own.size, -1).max(axis=1))
            if isinstance(lim, AccelerationLimit):
                f = np.sqrt(f)
            factor = np.maximum(factor, np.where(resolved, f, 1.0))
        return factor


def _exact_geometry(stages, motion, r):
    """The geometry at points of the intervals where the motion solves s(sigma) on the path's
    speed (:attr:`Motion._exact`): at the fractions ``r[rows]`` of their own parameter, whose
    fractions of the arc length follow by Gauss-Legendre quadrature of the speed. ``None``, or
    ``(rows, r_arc, {channel: (w, a)})``, ``r_arc`` of shape (len(rows), k) and ``w``, ``a`` of
    shape (len(rows), k, 3)."""
    from .motion import _GAUSS_W, _GAUSS_X

    # (and in intervals too short to halve: a turn there is not interpolated either)
    rows = np.flatnonzero(motion._exact | ~stages.grid_.room())
    if not rows.size:
        return None
    k, g = r.shape[1], len(_GAUSS_X)
    a, b = stages.s[rows], stages.s[rows + 1]
    # not at the ends themselves: where the speed vanishes the direction there is rounding
    # noise (the limits at a rest end are the stages' own); 1/16 of the interval inside
    z = np.where(r[rows] == 0.0, 1.0 / 16.0, np.where(r[rows] == 1.0, 15.0 / 16.0, r[rows]))
    s = a[:, None] + z * (b - a)[:, None]                       # (n, k)
    ends = np.concatenate([s, b[:, None]], axis=1)              # the interval's end: its total
    half = 0.5 * (ends - a[:, None])                            # (n, k + 1)
    nodes = (a[:, None] + half)[..., None] + half[..., None] * _GAUSS_X   # (n, k + 1, g)
    path, seg = stages.grid_.path, stages.seg[rows]
    sp = path.speed(nodes.ravel(), np.repeat(seg, (k + 1) * g)).reshape(nodes.shape)
    arc = half * (sp @ _GAUSS_W)
    total = np.where(arc[:, -1] > 0, arc[:, -1], 1.0)
    r_arc = np.clip(arc[:, :-1] / total[:, None], 0.0, 1.0)
    flat_s, flat_seg, flat_z = s.ravel(), np.repeat(seg, k), z.ravel()
    out = {c.name: (np.empty((flat_s.size, 3)), np.empty((flat_s.size, 3)))
           for c in path.channels}
    for side, mask in (("right", flat_z < 1.0), ("left", flat_z >= 1.0)):
        if mask.any():
            geo = path.unit_rates(flat_s[mask], flat_seg[mask], side)
            for c, (w, acc) in zip(path.channels, geo, strict=True):
                out[c.name][0][mask], out[c.name][1][mask] = w, acc
    return rows, r_arc, {name: (w.reshape(len(rows), k, 3), acc.reshape(len(rows), k, 3))
                         for name, (w, acc) in out.items()}


def _ratios(lim, values) -> np.ndarray:
    """|values| / limit per row (per axis: the largest component's)."""
    if lim.per_axis:
        return (np.abs(values) / np.asarray(lim.limit)).max(axis=1)
    return np.linalg.norm(values, axis=1) / float(lim.limit)


#: Intervals shorter than this fraction of the path's arc length are not halved (beside a cusp
#: of a path that detours by 1e6 rad, halving them follows the rounding of the geometry): the
#: time the motion spends in them is of the order of the square root of their length.
TINY_ARC = 1e-13

#: The motion is within every limit to this time factor (an acceleration within twice this,
#: relative): intervals beyond it are halved (up to LOCAL_ROUNDS times), and what is left is
#: taken out by stretching the time.
LIMIT_TOL = 2.5e-4
LOCAL_ROUNDS = 24
#: Where the path's curvature is at least a tenth of an acceleration limit (at the motion's
#: speed), no interval turns by more than this (rad).
SHARP_TURN = 0.05
#: At most this many intervals too short to halve are checked on the motion itself.
OWN_CHECKS = 256
#: Across an interval that neither starts nor ends at rest, x changes by at most this factor.
X_RATIO = 2.5


class _Caps:
    """Time factors by which intervals too short to cut (:meth:`Grid.room`) are slowed, by the
    parameter value of their start (grid points keep their values when the grid is refined,
    and such an interval is never cut): where one exceeds a limit, the motion is slowed inside
    it by the factor it needs, instead of the whole motion being stretched by it."""

    def __init__(self):
        self.s, self.g = np.empty(0), np.empty(0)

    def at(self, s) -> np.ndarray:
        out = np.ones(len(s))
        if self.s.size:
            i = np.minimum(np.searchsorted(self.s, s), self.s.size - 1)
            hit = self.s[i] == s
            out[hit] = self.g[i[hit]]
        return out

    def tighten(self, s, g) -> None:
        """Slow the intervals starting at ``s`` by ``g`` more (factors multiply)."""
        old = self.at(s)
        self.s, inverse = np.unique(np.concatenate([self.s, s]), return_inverse=True)
        factor = np.ones(self.s.size)
        np.maximum.at(factor, inverse, np.concatenate([self.g, old * g]))
        self.g = factor


def _within(curve, grid: Grid, limits, rtol, caps: _Caps):
    """The stages on a grid whose intervals have been halved where the motion exceeds a limit
    by more than LIMIT_TOL (or, where an interval is too short to halve, slowed at its ends:
    ``caps`` is tightened in place); returns (stages, motion, time stretch): 1 if within
    LIMIT_TOL, else (after LOCAL_ROUNDS rounds) the factor that takes out what is left."""
    history = []
    for _ in range(LOCAL_ROUNDS):
        st = _Stages(grid, limits, caps)
        motion = st.motion(curve, grid.path, limits)
        factor = st.excess(motion, limits)
        worst = float(factor.max(initial=1.0))
        history.append((len(st.s), worst))
        room = st.grid_.room()
        if _stalled(history) or room.mean() < 0.5:
            # (a grid most of whose intervals are too short to halve is as fine as the
            # curve's parameter allows)
            break
        stuck = np.flatnonzero((factor > 1.0 + LIMIT_TOL) & ~room)
        if stuck.size:
            # a little more than the factor, so that the next round is within
            caps.tighten(st.s[stuck], factor[stuck] * (1.0 + 0.5 * LIMIT_TOL))
        # an interval where the motion switches (from a limit to cruising, say) holds an error
        # of up to its own duration: halved until the switches together hold at most a
        # quarter of rtol
        allowed = 0.25 * rtol * motion._t[-1] / max(1, int(st.transition.sum()))
        switching = st.transition & (motion._dt > allowed) & room
        # an interval over which the speed changes by a large factor (beside a rest, where
        # x grows from 0 as the arc length) holds a time law that its 9 nodes do not follow
        # to 1e-6: halved until x changes by at most X_RATIO across every interval that does
        # not start or end at rest
        lo_x, hi_x = np.minimum(st.x[:-1], st.x[1:]), np.maximum(st.x[:-1], st.x[1:])
        uneven = ((lo_x > 0) & (hi_x > X_RATIO * lo_x) & (st.delta > TINY_ARC * grid.path.length)
                  & room)
        # an interval across which the path turns sharply where its curvature is a good part
        # of an acceleration limit: the geometry inside it, interpolated from its ends and
        # its middle, is not what the check needs (SQUAD on 200 random keys: an interval that
        # turned by 1.9 rad, its curvature peaking at 29 /rad between 17 and 11 at its nodes,
        # hid an acceleration 64% over the limit): halved until it turns by SHARP_TURN at most
        turn = st.sharp_turns(limits) * room
        sharp = turn > SHARP_TURN
        if (worst <= 1.0 + LIMIT_TOL and not switching.any() and not uneven.any()
                and not sharp.any()):
            return st, motion, 1.0
        # cut each interval into as many parts as its error needs, at most 16 at a time:
        # an excess falls as the square of the interval's length where the motion rides a
        # limit, a switch's error as its length
        with np.errstate(divide="ignore", invalid="ignore"):
            need = np.maximum(np.where(factor > 1.0 + 0.5 * LIMIT_TOL,
                                       np.sqrt((factor - 1.0) / (0.5 * LIMIT_TOL)), 1.0),
                              np.where(switching, motion._dt / allowed, 1.0))
        need = np.where(uneven, np.maximum(need, 2.0), need)
        need = np.where(sharp, np.maximum(need, turn / SHARP_TURN), need)
        grid = st.grid_.split(np.clip(np.ceil(need), 1, 16).astype(int))
        if grid is st.grid_ and not stuck.size:    # nothing left to cut, nor to slow
            break
    return st, motion, (worst if worst > 1.0 + LIMIT_TOL else 1.0)


def _stalled(history, rounds: int = 4) -> bool:
    """Whether the last ``rounds`` rounds of :func:`_within` neither grew the grid by 1% nor
    brought the excess down by a tenth of itself: where a path turns below the rounding of
    its parameter (c2's swing through a 3e-7 s interval at 84 s: 50,000 intervals, 49,000
    too short to halve, 4 s a round) more rounds would not help; what is left is taken out
    by stretching the time."""
    if len(history) <= rounds:
        return False
    (n0, w0), (n1, w1) = history[-rounds - 1], history[-1]
    return n1 < 1.01 * n0 and (w1 - 1.0) > 0.9 * (w0 - 1.0)


def time_optimal(curve, omega_max, alpha_max, *, per_axis=False, grid=None,
                 rtol: float = RTOL) -> Motion:
    r"""The fastest rest-to-rest traversal of a curve's path within angular velocity and
    acceleration limits.

    Parameters
    ----------
    curve : quatplan.Curve or compatible
        The path to time: a :class:`quatplan.Curve`, or anything with
        ``curve(u, order=0, frame="world", side="right")`` (quaternions (N, 4) for order 0,
        world angular velocity / acceleration per unit of ``u`` (N, 3) for orders 1 / 2,
        one-sided at knots by ``side``), ``curve.domain`` ``(lo, hi)`` and ``curve.knots`` (n,).
    omega_max : float or array-like
        Angular velocity limit (rad/s): on the Euclidean norm of the world-frame angular
        velocity; with ``per_axis=True`` on each world component (a number, or 3 numbers).
    alpha_max : float or array-like
        Angular acceleration limit (rad/s^2), in the same way.
    per_axis : bool, default False
        Box limits on the three world components instead of limits on the norm.
    grid : int, optional
        The resolution to start from: the first grid's number of intervals (default
        :data:`START_INTERVALS`). A finer start can only make the result more accurate.
    rtol : float, default :data:`RTOL`
        The grid is refined (halving the intervals where the duration on it and on every
        other point of it differ most) until those two durations differ by less than this,
        relative (up to :data:`MAX_INTERVALS` intervals, or 100 a segment).

    Returns
    -------
    Motion
        ``motion.duration`` (s), ``motion(t, order)``, ``motion.path_parameter(t)``,
        ``motion.stops`` (where it rests inside the path), ``motion.accuracy`` (the last
        change of the duration, relative).

    Raises
    ------
    ValueError
        A bad argument (named in the message), or a curve that does not turn at all.

    Notes
    -----
    What is timed is the curve's geometric path, along its rotation angle :math:`\theta`:
    with :math:`x = \dot\theta^2` and :math:`u = \ddot\theta`, :math:`|\omega| \le W` is
    :math:`x \le W^2` and :math:`|\alpha|^2 = u^2 + \kappa^2 x^2` (:math:`\kappa` the path's
    geodesic curvature), so the limits are intervals of ``u`` for each ``x``, and the
    reachability passes have closed forms (:mod:`quatplan.timing`). So:

    - The same path gets the same duration whatever its parametrisation: ``Curve(keys,
      "squad", times=...)`` and ``Curve(keys, "squad")`` (tested within 0.05%).
    - The motion rests exactly where the path's direction of travel jumps: at a knot whose two
      one-sided directions differ by more than :data:`~quatplan.timing.path.KINK_ANGLE` (each
      knot judged on its own rates, through a held pose), and at a cusp inside a segment. A
      jump of the curve's speed alone (SQUAD at uneven key times) is not a stop.
    - A held pose (a stretch that does not turn) takes no time.
    - The motion is within every limit wherever it is sampled, to 0.1% (tested; 0.05% in
      practice): it was checked at 9 points of every grid interval, intervals beyond
      :data:`LIMIT_TOL` were halved, an interval too short to halve in its parameter's
      floating point (a turn within 1e-13 of the path's arc: ``squad_timed`` with a 1 ms
      interval beside a 998 s one) was slowed inside itself by the factor it needed, and any
      excess left was taken out by stretching the time (the factor is :attr:`Motion.scale`).

    Examples
    --------
    A rotation by 90 degrees about z, 1 rad/s and 2 rad/s^2: a trapezoidal speed profile of
    pi/2 / 1 + 1 / 2 = 2.0708 s.

    >>> import numpy as np, quatplan as qp
    >>> keys = np.array([[1.0, 0, 0, 0], qp.from_axis_angle((0, 0, 1), np.pi / 2)])
    >>> motion = qp.time_optimal(qp.Curve(keys, "slerp"), 1.0, 2.0)
    >>> round(motion.duration, 4)
    2.0708
    >>> float(np.linalg.norm(motion(motion.duration / 2, 1))).__round__(6)  # cruising at W
    1.0
    """
    lo, hi, knots = check_curve(curve)
    _check_flag(per_axis, "per_axis")
    W = check_limit(omega_max, "omega_max", per_axis)
    A = check_limit(alpha_max, "alpha_max", per_axis)
    start = START_INTERVALS if grid is None else check_positive(grid, "grid", integer=True,
                                                                  minimum=2)
    rtol = check_positive(rtol, "rtol")
    limits = [VelocityLimit("orientation", W if per_axis else float(W), per_axis),
              AccelerationLimit("orientation", A if per_axis else float(A), per_axis)]
    return solve_path(curve, [orientation_channel(curve, knots)], knots, limits, start, rtol)


def solve_path(curve, channels, knots, limits, start: int, rtol: float) -> Motion:
    """:func:`time_optimal` for any channels and limits, after validation: the stages on a grid
    refined where a limit is exceeded (:func:`_within`), then halved throughout until the
    duration settles to ``rtol``."""
    path = PathGeometry(channels, knots)
    if path.length < STILL_ANGLE:
        raise ValueError(f"curve does not turn (its path is {path.length:.3g} long in all, "
                         f"less than {STILL_ANGLE:g}): there is nothing to time")
    grid = Grid(path, *path.grid(int(start)))
    caps = _Caps()
    while True:
        st, motion, stretch = _within(curve, grid, limits, rtol, caps)
        duration = motion.duration * stretch
        # the same problem with every other grid point left out (no new evaluation): the
        # change of the duration bounds its error from above (the error is of the second
        # order in the grid step where the path is smooth, of the first at a switch)
        protect = np.zeros(len(st.s), bool)
        protect[st.stops] = True
        protect[np.isin(st.s, path.knots)] = True
        protect[1:-1] |= protect[:-2] & protect[2:]     # a point between two stops stays
        cgrid, starts, merged = coarsened(st.grid_, protect)
        coarse = _Stages(cgrid, limits, caps)
        # plus what the intervals into a stop may still hold (up to their own duration)
        change = (abs(duration - coarse.duration()) / duration
                  + float(motion._dt[st.transition].sum()) / motion._t[-1])
        if (change <= rtol or len(st.s) > max(MAX_INTERVALS, 100 * (len(knots) - 1))
                or st.grid_.room().mean() < 0.5):
            break
        grid = st.grid_.split(_where_to_halve(st, coarse, starts, merged, rtol))
        if grid is st.grid_:                           # too short to cut anywhere it would
            break
    if stretch > 1.0:
        motion = motion.scaled(stretch)
    # (the stretch is above the grid's optimum by its own factor: an estimate says so)
    motion.accuracy = float(change) + (stretch - 1.0)
    return motion


def _where_to_halve(fine, coarse, starts, merged, rtol):
    """Which intervals of the fine stages to halve: those of the coarse intervals whose time
    differs most between the two grids (the local part of the error estimate), until what is
    left unhalved is at most a quarter of ``rtol`` of the duration. (Halving everywhere would
    spend the evaluations where the path is already resolved: on 50 random keys SQUAD's
    error sat in a few sharp turns.) Returns the pieces per fine interval (1 or 2)."""
    n = len(fine.delta)
    pieces = np.ones(n, int)
    if len(coarse.delta) != len(starts):           # the coarse grid was split: no pairing
        return np.full(n, 2)
    dt_f, dt_c = fine.interval_times(), coarse.interval_times()
    pair = dt_f[starts] + np.where(merged, dt_f[np.minimum(starts + 1, n - 1)], 0.0)
    local = np.abs(dt_c - pair)
    order = np.argsort(local)                      # the smallest first: left as they are
    left = np.cumsum(local[order]) <= 0.25 * rtol * dt_f.sum()
    chosen = order[~left]
    pieces[starts[chosen]] = 2
    pieces[(starts[chosen] + 1)[merged[chosen]]] = 2
    return pieces


def uniform_scaling_duration(curve, omega_max, alpha_max, *, per_axis=False, samples=None):
    r"""The shortest duration of a uniform time scaling ``t = k (s - s0)`` of a curve's own
    parametrisation within the limits (a baseline for :func:`time_optimal`).

    With :math:`\dot s = 1/k`, :math:`\omega = w_s / k` and :math:`\alpha = a_s / k^2`, so
    :math:`k = \max(\max|w_s| / W, \sqrt{\max|a_s| / A})` over dense samples, and the duration
    is ``k (hi - lo)``. This scales the curve's own parameter ``s``: for keys with times, the
    planned motion played uniformly faster or slower, which :func:`time_optimal` does not time
    (it times the path). Such a motion is at rest at its ends only if the curve is; a jump of
    the angular velocity at a knot (SLERP, SQUAD at uneven times) is an impulse of acceleration
    that this scaling does not count (only the one-sided rates are sampled).

    Parameters
    ----------
    curve, omega_max, alpha_max, per_axis
        As in :func:`time_optimal`.
    samples : int, optional
        Number of sample points, spread over the segments (default ``max(4001, 200 (n - 1))``),
        plus both sides of every knot.

    Returns
    -------
    float
        Seconds.
    """
    lo, hi, knots = check_curve(curve)
    _check_flag(per_axis, "per_axis")
    W = check_limit(omega_max, "omega_max", per_axis)
    A = check_limit(alpha_max, "alpha_max", per_axis)
    if samples is not None and (isinstance(samples, bool) or not isinstance(
            samples, (int, np.integer)) or samples < 2):
        raise ValueError(f"Expected samples to be an integer >= 2, got {samples!r}")
    n_int = max(4000, 200 * (len(knots) - 1)) if samples is None else samples - 1
    lengths = np.diff(knots)
    counts = np.maximum(2, np.ceil(n_int * lengths / (hi - lo) - 1e-9)).astype(int)
    s = np.concatenate([np.linspace(knots[j], knots[j + 1], counts[j] + 1)[:-1]
                        for j in range(len(knots) - 1)] + [knots[-1:]])
    channel = orientation_channel(curve, knots)
    k = 0.0
    nseg = len(knots) - 1
    for side in ("right", "left"):
        seg = np.clip(np.searchsorted(knots, s, side=side) - 1, 0, nseg - 1)
        w, a = channel.rates(s, seg, 1), channel.rates(s, seg, 2)
        if per_axis:
            k = max(k, np.max(np.abs(w) / W), np.sqrt(np.max(np.abs(a) / A)))
        else:
            k = max(k, np.linalg.norm(w, axis=-1).max() / W,
                    np.sqrt(np.linalg.norm(a, axis=-1).max() / A))
    return float(k * (hi - lo))
