r"""The timing problem on one grid: its stages, their solution, and the check of its motion.

:class:`Stages` holds every limit as bounds of the stages of a :class:`~quatplan.timing.grid.Grid`
(:mod:`~quatplan.timing.constraints`), solves them by the two passes
(:mod:`~quatplan.timing.passes`), gives the :class:`~quatplan.timing.motion.Motion` of the
solution (with the path acceleration at both ends of every interval) and measures how far that
motion is from the limits at 11 points of every interval (:meth:`Stages.excess`), on the motion
itself where the geometry does not interpolate. :class:`Caps` slows the intervals too short to
halve. The refinement that uses them is :mod:`~quatplan.timing.solve`'s.
"""

from __future__ import annotations

import functools

import numpy as np

from .constraints import AccelerationLimit, VelocityLimit
from .grid import Grid
from .laws import _GAUSS_W, _GAUSS_X
from .motion import Motion
from .passes import _columns, controllable, forward, stage_bounds
from .path import PathGeometry, PointGeometry, _angle

#: Where the path's curvature is at least a tenth of an acceleration limit (at the motion's
#: speed), no interval turns by more than this (rad).
SHARP_TURN = 0.05
#: At most this many intervals too short to halve are checked on the motion itself.
OWN_CHECKS = 256


def _stop_points(path: PathGeometry, s: np.ndarray) -> np.ndarray:
    """Indices of grid points where the motion rests: the ends, the corners, the cusps."""
    at = [0, len(s) - 1]
    at += np.searchsorted(s, path.knots[path.stop_knots]).tolist()
    at += np.searchsorted(s, path.cusps).tolist()
    return np.unique(np.asarray(at, dtype=int))


class Stages:
    """The timing problem on one grid: bounds, and the passes' solution."""

    def __init__(self, grid: Grid, limits, caps: Caps | None = None):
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
        rows: list = []
        acc_rows: list = []
        vel_rows: list = []
        slow = np.ones(len(self.delta)) if caps is None else caps.at(self.s[:-1])
        for lim in limits:
            bound = lim.xmax(self.grid[lim.channel])
            xmax = np.minimum(xmax, bound)
            if isinstance(lim, AccelerationLimit):
                xmax_acc = np.minimum(xmax_acc, bound)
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
        xmax = xmax / np.maximum(np.append(slow, 1.0), np.insert(slow, 0, 1.0)) ** 2
        xmax[self.stops] = 0.0
        self.rows, self.acc_rows, self.vel_rows, self.xmax = rows, acc_rows, vel_rows, xmax
        delta, cols = self.delta.tolist(), _columns(rows)
        K = controllable(delta, xmax.tolist(), rows, cols)
        self.x = np.asarray(forward(delta, K, rows, cols))
        # grid points where the motion meets an acceleration limit's speed (the largest x at
        # which some path acceleration keeps it within: a sharp turn there), not at rest
        self.touch = (self.x >= xmax_acc * (1.0 - 1e-9)) & (xmax_acc > 0)
        self._limits = limits

    @functools.cached_property
    def turn(self) -> np.ndarray:
        """Per interval, its turn where the curvature matters (:meth:`_sharp_turns`)."""
        return self._sharp_turns(self._limits)

    @functools.cached_property
    def bend(self) -> np.ndarray:
        """Per interval, how far a channel's share of the speed bends inside it, where it
        nears its velocity limit (:meth:`_bends`; tool paths only)."""
        return self._bends(self._limits)

    def _bends(self, limits) -> np.ndarray:
        """Where several channels share the path, how far each channel's rate per unit of arc
        length (its norm, per axis each component) departs at the collocation point from the
        line between its values at the interval's ends, relative to the largest of the three,
        where the channel is within 10% of its velocity limit there; else 0. The check
        interpolates the geometry quadratically through those three points: a share that
        bends sharply inside an interval (log_bspline's just past a knot, 0.77148 to 0.77312
        in a sixteenth of it) hid a velocity 0.19% over the limit."""
        bend = np.zeros(len(self.delta))
        if len(self.grid_.path.channels) < 2:
            return bend  # one channel: |w_sigma| = 1 everywhere
        xm = (1.0 - self.lam) * self.x[:-1] + self.lam * self.x[1:]
        for lim in limits:
            if not isinstance(lim, VelocityLimit):
                continue
            g, mid = self.grid[lim.channel], self.mids[lim.channel]
            if lim.per_axis:
                v0, vm, v1 = np.abs(g.w_right[:-1]), np.abs(mid.w), np.abs(g.w_left[1:])
            else:
                v0, vm, v1 = (
                    np.linalg.norm(v, axis=-1)[:, None]
                    for v in (g.w_right[:-1], mid.w, g.w_left[1:])
                )
            line = (1.0 - self.lam)[:, None] * v0 + self.lam[:, None] * v1
            top = np.maximum(np.maximum(v0, vm), v1).max(axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                dev = np.where(top > 0, np.abs(vm - line).max(axis=1) / top, 0.0)
            near = lim.ratios(mid.w * np.sqrt(xm)[:, None]) > 0.9
            bend = np.maximum(bend, np.where(near, dev, 0.0))
        return bend

    def _sharp_turns(self, limits) -> np.ndarray:
        """How far the direction of travel turns across every interval (from its start to its
        collocation point and on to its end, rad), where the curvature term of an acceleration
        limit is at least a tenth of the limit at one of those points; else 0."""
        turn = np.zeros(len(self.delta))
        x0, x1 = self.x[:-1], self.x[1:]
        xm = (1.0 - self.lam) * x0 + self.lam * x1
        for lim in limits:
            if not isinstance(lim, AccelerationLimit):
                continue
            g, mid = self.grid[lim.channel], self.mids[lim.channel]
            big = (
                (_ratios(lim, g.a_right[:-1] * x0[:, None]) > 0.1)
                | (_ratios(lim, mid.a * xm[:, None]) > 0.1)
                | (_ratios(lim, g.a_left[1:] * x1[:, None]) > 0.1)
            )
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
            u = np.where(
                self.delta > 0, (x1 - x0) / (2.0 * np.where(self.delta > 0, self.delta, 1)), 0.0
            )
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
        riding = (x1 >= np.minimum(v_hi, xm1) - tol) & (x0 >= xm0 - tol) & (xm0 > 0) & (xm1 > 0)
        # an interval into (or out of) a stop that rides no limit: the motion brakes inside
        # it, an error of the order of its duration (a switch between two limits elsewhere,
        # from riding an acceleration limit to cruising, say, is of the second order in the
        # interval's length, and the refinement's estimate covers it)
        self.transition = (
            ~up
            & ~down
            & ~riding
            & (np.abs(x1 - x0) > tol)
            & (self.delta > 0)
            & ((xm0 <= 0) | (xm1 <= 0))
        )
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
        return (
            np.where(moving, a0, 0.0),
            np.where(moving, a1, 0.0),
            (
                np.where(t0, np.minimum(lo0, hi0), -np.inf),
                np.where(t0, hi0, np.inf),
                np.where(t1, np.minimum(lo1, hi1), -np.inf),
                np.where(t1, hi1, np.inf),
            ),
        )

    def motion(self, curve, path, limits) -> Motion:
        sigma = np.concatenate([[0.0], np.cumsum(self.delta)])
        speeds = (self.speed_r[:-1], self.grid_.speed_m, self.speed_l[1:], self.lam)
        return Motion(
            curve,
            path,
            self.s,
            self.seg,
            sigma,
            self.x,
            self._ends(limits),
            speeds,
            self.s[self.stops[1:-1]],
        )

    def excess(self, motion: Motion, limits) -> np.ndarray:
        """The time factor each interval of ``motion`` needs to be within every limit (1:
        within): at its two ends (one-sided) and at 9 points inside (the eighths, 1/16 and
        15/16), with the geometry interpolated (quadratically in arc length) from its ends and
        its collocation point;
        beside a point where the path's speed vanishes, and in an interval too short to
        halve, at those 9 points even in the curve's own parameter with the geometry there
        (:func:`_exact_geometry`); and in up to :data:`OWN_CHECKS` intervals too short to
        halve where the geometry changes fast, on the motion itself at 33 times."""
        n = len(self.delta)
        # (and at 1/16 and 15/16: where the motion rides one limit, a second one's share can
        # peak in the last eighth, where the cubic law bends to the path acceleration its end
        # allows: a log_bspline tool path's linear acceleration, 0.21% over at 15/16)
        nodes = np.concatenate([[0.0, 1.0], np.arange(1, 8) / 8.0, [1 / 16, 15 / 16]])
        r = nodes[None, :] * np.ones((n, 1))
        i = np.repeat(np.arange(n), r.shape[1]).reshape(n, -1)
        exact = _exact_geometry(self, motion, r)
        if exact is not None:
            r[exact[0]] = exact[1]
            r[exact[0], 0], r[exact[0], 1] = 0.0, 1.0
        x, acc = motion._at_fraction(i, r)
        vel = np.sqrt(x)
        own, evaluated = self._own_checks(motion)
        weights = _lagrange(r, self.lam[:, None])
        factor = np.ones(n)
        # every interval is judged, however short (a turn within 1e-13 of the path's arc,
        # squad_timed's beside a 1 ms interval, is real); one too short to halve is slowed
        # instead (Caps)
        resolved = self.delta > 0
        geometry: dict = {}
        for lim in limits:
            if lim.channel not in geometry:
                geometry[lim.channel] = self._geometry(lim.channel, weights, exact)
            w, a = geometry[lim.channel]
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

    def _own_checks(self, motion: Motion):
        """``(own, evaluated)``: the intervals too short to halve where the geometry changes
        fast (a sharp turn, a minimum of the path's speed, a point where the motion meets an
        acceleration limit's speed), at most :data:`OWN_CHECKS` of them, and the motion's
        rates at 33 times in each, ``{channel: (velocity, acceleration)}`` (None without
        any). (Where a path turns below the rounding of its parameter throughout, as c2's
        swing through a 3e-7 s interval at 84 s, there are 49,000 such intervals; the rest
        keep the interpolated check.)"""
        own = np.flatnonzero(
            ~self.grid_.room()
            & (self.delta > 0)
            & (motion._exact | self.touch[:-1] | self.touch[1:] | (self.turn > SHARP_TURN))
        )
        if own.size > OWN_CHECKS:
            own = np.sort(own[np.argsort(self.delta[own])[-OWN_CHECKS:]])
        if not own.size:
            return own, None
        ii = np.repeat(own, 33)
        tau = np.tile(np.linspace(0.0, 1.0, 33), own.size) * motion._dt[ii] * motion.scale
        names = [c.name for c in self.grid_.path.channels]
        return own, dict(zip(names, motion._both_rates(ii, tau, range(len(names))), strict=True))

    def _geometry(self, channel, weights, exact):
        """A channel's rates per unit of arc length, ``(w, a)`` of shape (n, k, 3), at the
        points of :meth:`excess`: interpolated with the Lagrange ``weights`` from each
        interval's ends and collocation point, and where ``exact`` has them, its own."""
        g, mid = self.grid[channel], self.mids[channel]
        l0, l1, l2 = weights

        def at(v0, vm, v1):
            return (
                l0[..., None] * v0[:, None, :]
                + l1[..., None] * vm[:, None, :]
                + l2[..., None] * v1[:, None, :]
            )

        w = at(g.w_right[:-1], mid.w, g.w_left[1:])
        a = at(g.a_right[:-1], mid.a, g.a_left[1:])
        if exact is not None:
            # beside a point where the path's speed vanishes (a rest end, a cusp) its
            # curvature does not interpolate: there the geometry at the points themselves,
            # and at the two ends the grid's own (the stages' geometry: a turn at a grid
            # point, where the motion meets its acceleration limit's speed, is checked)
            rows, (we, ae) = exact[0], exact[2][channel]
            w[rows], a[rows] = we, ae
            w[rows, 0], a[rows, 0] = g.w_right[rows], g.a_right[rows]
            w[rows, 1], a[rows, 1] = g.w_left[rows + 1], g.a_left[rows + 1]
        return w, a


def _lagrange(r, m):
    """The Lagrange weights of the nodes 0, ``m`` and 1 at ``r``."""
    l0 = (r - m) * (r - 1.0) / m
    l1 = r * (r - 1.0) / (m * (m - 1.0))
    l2 = r * (r - m) / (1.0 - m)
    return l0, l1, l2


def _exact_geometry(stages, motion, r):
    """The geometry at points of the intervals where the motion solves s(sigma) on the path's
    speed (:attr:`Motion._exact`): at the fractions ``r[rows]`` of their own parameter, whose
    fractions of the arc length follow by Gauss-Legendre quadrature of the speed. ``None``, or
    ``(rows, r_arc, {channel: (w, a)})``, ``r_arc`` of shape (len(rows), k) and ``w``, ``a`` of
    shape (len(rows), k, 3)."""
    # (and in intervals too short to halve: a turn there is not interpolated either)
    rows = np.flatnonzero(motion._exact | ~stages.grid_.room())
    if not rows.size:
        return None
    k, g = r.shape[1], len(_GAUSS_X)
    a, b = stages.s[rows], stages.s[rows + 1]
    # not at the ends themselves: where the speed vanishes the direction there is rounding
    # noise (the limits at a rest end are the stages' own); 1/16 of the interval inside
    z = np.where(r[rows] == 0.0, 1.0 / 16.0, np.where(r[rows] == 1.0, 15.0 / 16.0, r[rows]))
    s = a[:, None] + z * (b - a)[:, None]  # (n, k)
    ends = np.concatenate([s, b[:, None]], axis=1)  # the interval's end: its total
    half = 0.5 * (ends - a[:, None])  # (n, k + 1)
    nodes = (a[:, None] + half)[..., None] + half[..., None] * _GAUSS_X  # (n, k + 1, g)
    path, seg = stages.grid_.path, stages.seg[rows]
    sp = path.speed(nodes.ravel(), np.repeat(seg, (k + 1) * g)).reshape(nodes.shape)
    arc = half * (sp @ _GAUSS_W)
    total = np.where(arc[:, -1] > 0, arc[:, -1], 1.0)
    r_arc = np.clip(arc[:, :-1] / total[:, None], 0.0, 1.0)
    flat_s, flat_seg, flat_z = s.ravel(), np.repeat(seg, k), z.ravel()
    out = {c.name: (np.empty((flat_s.size, 3)), np.empty((flat_s.size, 3))) for c in path.channels}
    for side, mask in (("right", flat_z < 1.0), ("left", flat_z >= 1.0)):
        if mask.any():
            geo = path.unit_rates(flat_s[mask], flat_seg[mask], side)
            for c, (w, acc) in zip(path.channels, geo, strict=True):
                out[c.name][0][mask], out[c.name][1][mask] = w, acc
    return (
        rows,
        r_arc,
        {
            name: (w.reshape(len(rows), k, 3), acc.reshape(len(rows), k, 3))
            for name, (w, acc) in out.items()
        },
    )


def _ratios(lim, values) -> np.ndarray:
    """|values| / limit per row (per axis: the largest component's)."""
    if lim.per_axis:
        return (np.abs(values) / np.asarray(lim.limit)).max(axis=1)
    return np.linalg.norm(values, axis=1) / float(lim.limit)


class Caps:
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
