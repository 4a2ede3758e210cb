r"""A timed traversal of a path: :class:`Motion`.

The timing (:func:`quatplan.time_optimal`) gives the squared path speed :math:`x_j` at every
grid point of the arc length :math:`\sigma`, and the path acceleration at both ends of every
interval (on the limit that binds there, where one does; else the interval's constant one).
On each interval :math:`x(\sigma)` is the cubic Hermite with those end values and slopes
:math:`dx/d\sigma = 2\ddot\sigma`: so the motion follows a curved limit to second order between
grid points (a constant acceleration would leave it by an amount proportional to the grid
step). Time is :math:`t(\sigma) = \int d\sigma / \sqrt{x}`, by 8-point Gauss-Legendre
quadrature in a variable that takes the square-root behaviour out of a start or a stop
(:math:`\sigma = \Delta (3 z^2 - 2 z^3)`), and inverted by Newton steps;
:math:`\dot\sigma = \sqrt{x}`, :math:`\ddot\sigma = x'(\sigma) / 2`.

The curve's own parameter ``s`` follows from :math:`\sigma` through each interval's quintic
:math:`H_j(s)` with the arc length and the speed :math:`\sigma_s` at its ends and its middle
(where that would not increase throughout, the cubic on the ends, monotone by Fritsch and
Carlson's bound), inverted by safeguarded Newton steps. The rates are given in arc-length
form, :math:`w_\sigma \dot\sigma` and :math:`w_\sigma \ddot\sigma + a_\sigma \dot\sigma^2`
with the geometry at the point reached: a finite difference of the pose :math:`q(s(t))` agrees
with them to the accuracy of :math:`H_j`. Those laws of one interval are
:mod:`~quatplan.timing.laws`'.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..toolpath import ToolPath
from ..validation import check_parameter
from .constraints import VelocityLimit
from .laws import (
    _GAUSS_W,
    _GAUSS_X,
    _cubic,
    _end_slopes,
    _fraction,
    _horner,
    _invert,
    _poly5,
    _s_map,
    _time_law,
)

#: An interval where the path's speed at one of its ends or its middle is below this fraction
#: of the highest of the three (beside a rest, or across a sharp turn where the speed has a
#: minimum) has its s(sigma) solved on the path's speed.
EXACT_SPEED = 0.5


class Motion:
    r"""A timed traversal of a curve's path, ``t`` in ``[0, duration]`` seconds, from rest to
    rest. Built by :func:`quatplan.time_optimal`.

    Attributes
    ----------
    duration : float
        Seconds from the first key to the last.
    curve
        The curve whose path is traversed (of a tool path: its orientation).
    tool : quatplan.ToolPath or None
        The tool path whose positions and orientations are traversed, or None for a curve.
    grid : ndarray, shape (m,)
        Path parameters (the curve's own) of the timing grid; it holds every knot.
    grid_times : ndarray, shape (m,)
        The times at which the motion passes them.
    stops : ndarray of float
        Path parameters where the motion comes to rest inside the path (corners at knots,
        cusps), in order.
    accuracy : float
        An estimate of how far ``duration`` is above the converged optimum, relative: the change
        of the duration from the previous grid (half as fine) of the refinement.
    scale : float
        The factor (at least 1) by which the times of the grid's optimum were stretched so that
        the motion, sampled densely, is within every limit.
    limits : tuple of VelocityLimit and AccelerationLimit
        The limits it was timed within (:meth:`limit_ratios` says where each binds).
    """

    def __init__(self, curve, path, s, seg, sigma, x, ends, speeds, stops, scale=1.0):
        self.tool = curve if isinstance(curve, ToolPath) else None
        self.curve = curve.orientation if self.tool is not None else curve
        self._path = path
        self._channels, self._knots = path.channels, np.asarray(path.knots, float)
        self.grid = np.asarray(s, float)
        self._seg = np.asarray(seg, int)
        self._sigma = np.asarray(sigma, float)
        self._delta = np.diff(self._sigma)
        x = np.maximum(np.asarray(x, float), 0.0)
        x0, x1 = x[:-1], x[1:]
        d = self._delta
        m0, m1 = _end_slopes(x0, x1, d, ends)
        self._x0, self._x1, self._m0, self._m1 = x0, x1, m0, m1
        tiny = 1e-14 * np.maximum(x0, x1)
        self._kind = np.where(x0 <= tiny, 1, np.where(x1 <= tiny, 2, 0))
        self._law = _time_law(d, x0, x1, m0, m1, self._kind)
        dt = np.where(d > 0, self._law.sum(axis=1), 0.0)
        if not np.all(np.isfinite(dt)):
            raise ValueError(
                "the motion would rest on both ends of a grid interval that moves "
                "(a grid too coarse between two stops)"
            )
        self._dt = dt
        self._t = np.concatenate([[0.0], np.cumsum(dt)])
        self._smap = _s_map(*speeds, self._delta, np.diff(self.grid))
        # beside a point where the path's speed vanishes (a rest end, a hold, a cusp) the arc
        # length grows as a power of the parameter that no polynomial in it follows (as s^3
        # for c2 at rest), and across a sharp minimum of the speed inside an interval (a
        # near-kink) a quintic's second derivative is far off: there s(sigma) is solved on the
        # path's own speed (_exact_s)
        lowest = np.minimum(np.minimum(speeds[0], speeds[1]), speeds[2])
        highest = np.maximum(np.maximum(speeds[0], speeds[1]), speeds[2])
        self._exact = (lowest <= EXACT_SPEED * highest) & (self._delta > 0)
        self.stops = np.asarray(stops, float)
        self.scale = float(scale)
        self.accuracy = float("nan")
        self.limits = ()

    # ---- time --------------------------------------------------------------------------------

    @property
    def duration(self) -> float:
        return float(self._t[-1] * self.scale)

    @property
    def grid_times(self) -> np.ndarray:
        return self._t * self.scale

    def scaled(self, factor: float) -> Motion:
        """The same path, ``factor`` times slower (velocities over ``factor``, accelerations
        over its square)."""
        out = object.__new__(Motion)
        out.__dict__.update(self.__dict__)
        out.scale = self.scale * float(factor)
        return out

    def __repr__(self):
        return f"Motion(duration={self.duration:.6g} s, {len(self.grid)} grid points)"

    # ---- evaluation --------------------------------------------------------------------------

    def _check_t(self, t: ArrayLike) -> np.ndarray:
        return check_parameter(t, "t", 0.0, self.duration)

    def _interval(self, t):
        i = np.searchsorted(self.grid_times, t, side="right") - 1
        return np.clip(i, 0, len(self.grid) - 2)

    def _state(self, i, tau):
        """Path parameter ``s`` and its time derivatives on intervals ``i`` at times ``tau``
        (seconds) after each interval's start."""
        return self._reached(i, tau)[0]

    def _reached(self, i, tau):
        """``(s, s_dot, s_ddot), sigma_dot, sigma_ddot`` on intervals ``i`` at ``tau``."""
        moved, sig_dot, sig_ddot = self._sigma_state(i, tau)
        delta = self._delta[i]
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(delta > 0, moved / delta, 0.0)
        c = self._smap[i]
        z = _invert(r, c)
        ds = self.grid[i + 1] - self.grid[i]
        s = self.grid[i] + z * ds
        _, dp, ddp = _poly5(c, z)
        with np.errstate(divide="ignore", invalid="ignore"):
            h1 = np.where(ds > 0, delta / ds * dp, 0.0)
            h2 = np.where(ds > 0, delta / ds**2 * ddp, 0.0)
        exact = self._exact[i]
        if exact.any():
            s[exact], h1[exact], h2[exact] = self._exact_s(i[exact], r[exact], s[exact])
        with np.errstate(divide="ignore", invalid="ignore"):
            flat = h1 <= 1e-12 * np.where(ds > 0, delta / ds, 1.0)
            # where H' = 0 (the speed of the path vanishes: a rest end), the limit of
            # sigma_dot / H' as both go to 0
            s_dot = np.where(
                flat,
                np.sqrt(np.maximum(np.where(h2 != 0, sig_ddot / h2, 0.0), 0.0)),
                sig_dot / np.where(flat, 1.0, h1),
            )
            s_ddot = np.where(flat, 0.0, (sig_ddot - h2 * s_dot**2) / np.where(flat, 1.0, h1))
        s_dot = np.where(delta > 0, s_dot, 0.0)
        s_ddot = np.where(delta > 0, s_ddot, 0.0)
        return (s, s_dot, s_ddot), sig_dot, sig_ddot

    def _exact_s(self, i, r, s):
        """``s`` where the arc length from the start of interval ``i`` is the fraction ``r``
        of the interval's, with :math:`d\\sigma/ds` and :math:`d^2\\sigma/ds^2` there: Newton
        steps from the guess ``s``, kept inside the interval, on the arc length by 8-point
        Gauss-Legendre quadrature of the path's speed (scaled so that the interval's own
        quadrature is its length)."""
        path, seg = self._path, self._seg[i]
        a, b = self.grid[i], self.grid[i + 1]
        nodes = len(_GAUSS_X)

        def arc_and_speed(hi, with_total=False):
            # the speed at the Gauss nodes of [a, hi] (and of [a, b]) and at hi: one call
            half = 0.5 * (hi - a)
            parts = [(a + half)[:, None] + half[:, None] * _GAUSS_X[None, :], hi[:, None]]
            if with_total:
                hb = 0.5 * (b - a)
                parts.append((a + hb)[:, None] + hb[:, None] * _GAUSS_X[None, :])
            pts = np.concatenate(parts, axis=1)
            sp = path.speed(pts.ravel(), np.repeat(seg, pts.shape[1])).reshape(pts.shape)
            arc = half * (sp[:, :nodes] @ _GAUSS_W)
            total = 0.5 * (b - a) * (sp[:, nodes + 1 :] @ _GAUSS_W) if with_total else None
            return arc, sp[:, nodes], total

        s = np.clip(s, a, b)
        arc, sp, total = arc_and_speed(s, with_total=True)
        total = np.where(total > 0, total, 1.0)
        lo, hi = a.copy(), b.copy()
        for _ in range(30):
            f = arc / total - r
            lo, hi = np.where(f < 0, s, lo), np.where(f > 0, s, hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                step = np.where(sp > 0, s - f * total / np.where(sp > 0, sp, 1.0), 0.5 * (lo + hi))
            new = np.where((step > lo) & (step < hi), step, 0.5 * (lo + hi))
            new = np.where(r <= 0.0, a, np.where(r >= 1.0, b, new))
            moved = np.abs(new - s) > 1e-15 * np.maximum(np.abs(s), 1.0)
            s = new
            if not moved.any():
                break
            arc, sp, _ = arc_and_speed(s)
        sp, slope = path.speed_and_slope(s, seg)
        scale = self._delta[i] / total
        return s, sp * scale, slope * scale

    def _sigma_state(self, i, tau):
        """Arc length moved from the interval's start, and its first two time derivatives,
        on intervals ``i`` at ``tau`` seconds after each interval's start."""
        k = self.scale
        d, x0, x1, m0, m1 = (v[i] for v in (self._delta, self._x0, self._x1, self._m0, self._m1))
        T = self._dt[i]
        law = self._law[i]
        target = np.clip(tau / k, 0.0, T)
        # Newton steps on rho with t(rho) = target (t increasing), kept in a bracket
        with np.errstate(divide="ignore", invalid="ignore"):
            rho = np.clip(np.where(T > 0, target / np.where(T > 0, T, 1.0), 0.0), 0.0, 1.0)
        lo, hi = np.zeros_like(rho), np.ones_like(rho)
        for _ in range(50):
            t, g = _horner(law, rho)
            f = t - target
            lo = np.where(f < 0, rho, lo)
            hi = np.where(f > 0, rho, hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                step = np.where(g > 0, rho - f / np.where(g > 0, g, 1.0), 0.5 * (lo + hi))
            new = np.where((step >= lo) & (step <= hi), step, 0.5 * (lo + hi))
            done = np.abs(f) <= 1e-13 * np.maximum(T, 1e-300)
            rho = np.where(done, rho, new)
            if np.all(done):
                break
        r, _ = _fraction(rho, self._kind[i])
        x, dx = _cubic(r, x0, x1, m0, m1)
        x = np.maximum(x, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            acc = np.where(d > 0, dx / (2.0 * np.where(d > 0, d, 1.0)), 0.0)
        return np.clip(r * d, 0.0, d), np.sqrt(x) / k, acc / (k * k)

    def _at_fraction(self, i, r):
        """Squared speed and path acceleration at the fraction ``r`` of the arc length of
        intervals ``i`` (unscaled)."""
        d = self._delta[i]
        x, dx = _cubic(r, self._x0[i], self._x1[i], self._m0[i], self._m1[i])
        with np.errstate(divide="ignore", invalid="ignore"):
            acc = np.where(d > 0, dx / (2.0 * np.where(d > 0, d, 1.0)), 0.0)
        return np.maximum(x, 0.0), acc

    def _rates(self, i, tau, order, channel=0):
        r"""Velocity (order 1) or acceleration (2) of a channel, in the arc-length form
        :math:`w_\sigma \dot\sigma` and :math:`w_\sigma \ddot\sigma + a_\sigma
        \dot\sigma^2`, with the geometry at the point the motion has reached."""
        return self._both_rates(i, tau, [channel])[0][order - 1]

    def _both_rates(self, i, tau, channels):
        """``[(velocity, acceleration)]`` of each of ``channels`` (indices), one evaluation."""
        (s, _, _), sig_dot, sig_ddot = self._reached(i, tau)
        seg = self._seg[i]
        s = np.clip(s, self._knots[seg], self._knots[seg + 1])
        geo = self._path.unit_rates(s, seg)
        return [
            (
                geo[c][0] * sig_dot[:, None],
                geo[c][0] * sig_ddot[:, None] + geo[c][1] * (sig_dot**2)[:, None],
            )
            for c in channels
        ]

    def path_parameter(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r"""The curve's own parameter and its time derivatives at times ``t``.

        Returns
        -------
        s, s_dot, s_ddot : ndarray, each of shape t.shape
            :math:`s(t)` in ``curve.domain``, :math:`\dot s` (per second), :math:`\ddot s` (per
            second squared); at a grid point, of the interval that starts there.
        """
        times = self._check_t(t)
        flat = times.ravel()
        i = self._interval(flat)
        s, sd, sdd = self._state(i, flat - self.grid_times[i])
        return s.reshape(times.shape), sd.reshape(times.shape), sdd.reshape(times.shape)

    def __call__(self, t: ArrayLike, order: int = 0) -> np.ndarray:
        r"""Evaluate the motion at times ``t``.

        Parameters
        ----------
        t : float or array-like
            Seconds in ``[0, duration]``.
        order : {0, 1, 2}
            0: unit quaternions ``(w, x, y, z)`` on the curve's path, shape t.shape + (4,);
            1: world-frame angular velocity (rad/s), shape t.shape + (3,);
            2: world-frame angular acceleration (rad/s^2); at a grid point, of the interval
            that starts there.
        """
        return self._evaluate(t, order, "orientation")

    def orientation(self, t: ArrayLike, order: int = 0) -> np.ndarray:
        """The orientation at times ``t``: :meth:`__call__`."""
        return self(t, order)

    def position(self, t: ArrayLike, order: int = 0) -> np.ndarray:
        """The tool's position (order 0), linear velocity (1) or acceleration (2) at times
        ``t`` (length units of the tool path's positions, per second and per second squared);
        at a grid point, the acceleration of the interval that starts there. Shape
        ``t.shape + (3,)``. Only for the motion of a :class:`quatplan.ToolPath`."""
        if self.tool is None:
            raise ValueError(
                "this motion times a curve, which has no positions: time a "
                "quatplan.ToolPath for them"
            )
        return self._evaluate(t, order, "position")

    def limit_ratios(self, t: ArrayLike) -> dict[str, np.ndarray]:
        """How close the motion is to each of its limits at times ``t``: per limit, named
        ``"angular velocity"``, ``"angular acceleration"`` (and, for a tool path, ``"linear
        velocity"``, ``"linear acceleration"``), the norm over the limit (per axis: the
        largest component over its limit), shape ``t.shape``. A limit binds where its ratio
        is 1 (to the motion's accuracy); at a grid point, the acceleration is the interval's
        that starts there."""
        return {
            lim.name: lim.ratios(
                self._evaluate(t, 1 if isinstance(lim, VelocityLimit) else 2, lim.channel)
            )
            for lim in self.limits
        }

    def sampled_ratios(self, per_interval: int = 4) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """:meth:`limit_ratios` on the samples of :meth:`sampled` (both one-sided values at
        every grid point, for drawing): ``(t, {name: ratio})``."""
        out: dict[str, np.ndarray] = {}
        t = np.empty(0)
        for lim in self.limits:
            t, w, a = self.sampled(per_interval, lim.channel)
            out[lim.name] = lim.ratios(w if isinstance(lim, VelocityLimit) else a)
        return t, out

    def _evaluate(self, t, order, name):
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
        t = self._check_t(t)
        flat = t.ravel()
        i = self._interval(flat)
        tau = flat - self.grid_times[i]
        if order == 0:
            s, _, _ = self._state(i, tau)
            if name == "orientation":
                q = np.asarray(self.curve(np.clip(s, self._knots[0], self._knots[-1])), float)
                return q.reshape(t.shape + (4,))
            seg = self._seg[i]
            s = np.clip(s, self._knots[seg], self._knots[seg + 1])
            h = np.clip((s - self._knots[seg]) / np.diff(self._knots)[seg], 0.0, 1.0)
            return self.tool.on_segments(seg, h, 0).reshape(t.shape + (3,))
        channel = [c.name for c in self._channels].index(name)
        return self._rates(i, tau, order, channel).reshape(t.shape + (3,))

    def sampled(
        self, per_interval: int = 4, channel: str = "orientation"
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The motion sampled interval by interval: times ``t`` (increasing; a grid time twice,
        with the values of the interval that ends there and of the one that starts there),
        angular velocities and accelerations (world frame; with ``channel="position"``, of a
        tool path: linear ones), shapes (N,) and (N, 3). Where the acceleration jumps (at a
        grid point, where the limit that binds changes) both values are there, whatever the
        last bits of the times: for drawing it."""
        names = [c.name for c in self._channels]
        if channel not in names:
            raise ValueError(f"Expected channel to be one of {', '.join(names)}, got {channel!r}")
        i, tau = self.samples(per_interval)
        ((w, a),) = self._both_rates(i, tau, [names.index(channel)])
        return self.grid_times[i] + tau, w, a

    def samples(self, per_interval: int = 4) -> tuple[np.ndarray, np.ndarray]:
        """Times covering every grid interval at ``per_interval`` + 1 evenly spaced points, its
        ends included, with the interval each belongs to (so that both one-sided values at a
        grid point are there). Returns ``(i, tau)``: interval indices and times after its
        start (seconds)."""
        moving = np.flatnonzero(self._dt > 0)
        lam = np.linspace(0.0, 1.0, per_interval + 1)
        i = np.repeat(moving, len(lam))
        tau = (np.tile(lam, len(moving)) * self._dt[i]) * self.scale
        return i, tau


def accuracy_text(accuracy: float) -> str:
    """How far a time-optimal duration may be above the converged optimum
    (:attr:`Motion.accuracy`), as the tables show it: ``< 0.01%``, ``0.013%``; ``unknown``
    when it could not be estimated."""
    if not np.isfinite(accuracy):
        return "unknown"
    pct = 100.0 * accuracy
    return "< 0.01%" if pct < 0.01 else f"{pct:.2g}%"
