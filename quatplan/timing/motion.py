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
with them to the accuracy of :math:`H_j`.
"""

from __future__ import annotations

import numpy as np

from ..toolpath import ToolPath
from ..validation import check_parameter
from .constraints import VelocityLimit

#: Nodes (Chebyshev, on [0, 1]) at which each interval's dt/drho is interpolated; and the
#: matrix that turns the 9 values into the coefficients of t(rho), its integral from 0.
_NODES = 0.5 - 0.5 * np.cos(np.pi * (np.arange(9) + 0.5) / 9)
_POWERS = np.arange(9)
_INTEGRAL = np.linalg.inv(_NODES[:, None] ** _POWERS[None, :]) / (_POWERS + 1.0)[:, None]


def _cubic(r, x0, x1, m0, m1):
    """x(r), dx/dr of the cubic Hermite on r in [0, 1] with values x0, x1 and slopes m0, m1
    (per unit of r)."""
    r2 = r * r
    r3 = r2 * r
    x = (
        (2 * r3 - 3 * r2 + 1) * x0
        + (r3 - 2 * r2 + r) * m0
        + (-2 * r3 + 3 * r2) * x1
        + (r3 - r2) * m1
    )
    dx = (
        (6 * r2 - 6 * r) * x0
        + (3 * r2 - 4 * r + 1) * m0
        + (-6 * r2 + 6 * r) * x1
        + (3 * r2 - 2 * r) * m1
    )
    return x, dx


def _fraction(rho, kind):
    """The arc-length fraction r at ``rho`` and dr/drho: r = rho on a regular interval,
    rho^2 on one that starts at rest (kind 1), 1 - (1 - rho)^2 on one that ends at rest (kind
    2): in rho, the time to a point of a start or a stop has no square-root singularity."""
    r = np.where(kind == 1, rho * rho, np.where(kind == 2, 1.0 - (1.0 - rho) ** 2, rho))
    dr = np.where(kind == 1, 2.0 * rho, np.where(kind == 2, 2.0 * (1.0 - rho), 1.0))
    return r, dr


def _time_law(delta, x0, x1, m0, m1, kind):
    """Coefficients (N, 10) of each interval's t(rho) = sum c_k rho^k, k = 1..9 (c_0 = 0):
    the integral of the degree-8 interpolant of dt/drho = delta dr/drho / sqrt(x) at 9
    Chebyshev nodes."""
    r, dr = _fraction(_NODES[None, :], kind[:, None])
    x, _ = _cubic(r, x0[:, None], x1[:, None], m0[:, None], m1[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(x > 0, delta[:, None] * dr / np.sqrt(np.where(x > 0, x, 1.0)), 0.0)
    c = g @ _INTEGRAL.T  # (N, 9): coefficients of rho^1 .. rho^9
    return np.concatenate([np.zeros((len(delta), 1)), c], axis=1)


def _horner(c, rho):
    """t(rho) and t'(rho) of the time law's coefficients ``c`` (..., 10)."""
    t = np.zeros_like(rho)
    dt = np.zeros_like(rho)
    for k in range(c.shape[-1] - 1, -1, -1):
        dt = dt * rho + t
        t = t * rho + c[..., k]
    return t, dt


def _conditions():
    """The matrix of a quintic's value and slope at z = 0, 1/2 and 1."""
    k = np.arange(6)
    rows = []
    for z in (0.0, 0.5, 1.0):
        rows.append(z**k)
        rows.append(np.where(k > 0, k * z ** np.maximum(k - 1, 0), 0.0))
    return np.linalg.inv(np.array(rows, float))


_QUINTIC = _conditions()
#: Gauss-Legendre nodes and weights (8 points, on [-1, 1]).
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)
#: An interval where the path's speed at one of its ends or its middle is below this fraction
#: of the highest of the three (beside a rest, or across a sharp turn where the speed has a
#: minimum) has its s(sigma) solved on the path's speed.
EXACT_SPEED = 0.5


#: The slope of a quintic at 33 points of [0, 1] from its coefficients of z^1..z^5.
_SLOPES = np.arange(1, 6)[:, None] * np.linspace(0.0, 1.0, 33)[None, :] ** np.arange(5)[:, None]


def _s_map(speed_a, speed_m, speed_b, lam, delta, ds):
    """Coefficients (N, 6) of each interval's arc-length fraction as a polynomial in the
    fraction z of its own parameter: r(z) through (0, 0), (1/2, lam), (1, 1) with the slopes
    of the speeds there (a quintic); where that would not increase throughout, the cubic
    Hermite on the ends with Fritsch and Carlson's bound."""
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(delta > 0, ds / np.where(delta > 0, delta, 1.0), 0.0)
    a, g, b = speed_a * f, speed_m * f, speed_b * f
    rhs = np.stack([np.zeros_like(a), a, lam, g, np.ones_like(a), b], axis=1)
    c = rhs @ _QUINTIC.T
    bad = (c[:, 1:] @ _SLOPES < 0).any(axis=1)
    if bad.any():
        aa, bb = a[bad], b[bad]
        big = aa**2 + bb**2 > 9.0
        fix = np.where(big, 3.0 / np.sqrt(np.where(big, aa**2 + bb**2, 1.0)), 1.0)
        aa, bb = aa * fix, bb * fix
        cub = np.zeros((bad.sum(), 6))
        cub[:, 1] = aa
        cub[:, 2] = 3 - 2 * aa - bb
        cub[:, 3] = aa + bb - 2
        c[bad] = cub
    return c


def _poly5(c, z):
    """P(z), P'(z), P''(z) of coefficients ``c`` (..., 6)."""
    p = np.zeros_like(z)
    dp = np.zeros_like(z)
    ddp = np.zeros_like(z)
    for k in range(5, -1, -1):
        ddp = ddp * z + 2 * dp
        dp = dp * z + p
        p = p * z + c[..., k]
    return p, dp, ddp


def _invert(r, c):
    """``z`` in [0, 1] with P(z) = r (P increasing), by Newton steps kept inside a bracket."""
    lo, hi = np.zeros_like(r), np.ones_like(r)
    z = r.copy()
    for _ in range(60):
        p, dp, _ = _poly5(c, z)
        f = p - r
        lo = np.where(f < 0, z, lo)
        hi = np.where(f > 0, z, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(dp > 0, z - f / dp, 0.5 * (lo + hi))
        outside = ~((step > lo) & (step < hi))
        new = np.where(outside, 0.5 * (lo + hi), step)
        if np.all(np.abs(new - z) <= 1e-15):
            return new
        z = new
    return z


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
        a0, a1, (lo0, hi0, lo1, hi1) = ends
        a0, a1 = np.asarray(a0, float), np.asarray(a1, float)
        x0, x1 = x[:-1], x[1:]
        d = self._delta
        m0, m1 = 2.0 * a0 * d, 2.0 * a1 * d  # slopes per unit of r
        # (lo0 .. hi1: the path accelerations the limits allow at each end; where the motion
        # meets a sharp turn at its limit's speed, only one: what the slopes are kept within)
        # a cubic that would dip below 0 (or stop inside) keeps the constant acceleration
        r = np.linspace(0.0, 1.0, 17)[1:-1]
        xr, _ = _cubic(r[None, :], x0[:, None], x1[:, None], m0[:, None], m1[:, None])
        floor = 1e-12 * np.maximum(x0, x1)[:, None]
        bad = (xr <= floor).any(axis=1) & (d > 0)
        # end slopes that do not agree with the change of x across the interval (the
        # acceleration the limit allows at its ends is not what the interval does, as where
        # the path grazes a limit's own bound on the speed) are not ridden either
        secant = x1 - x0
        bad |= np.abs(0.5 * (m0 + m1) - secant) > 0.25 * (np.abs(m0) + np.abs(m1) + np.abs(secant))

        def per_r(u, free):  # a path acceleration as a slope per unit of r
            return np.where(np.isfinite(u), 2.0 * np.where(np.isfinite(u), u, 0.0) * d, free)

        c0 = np.clip(x1 - x0, per_r(lo0, -np.inf), per_r(hi0, np.inf))
        c1 = np.clip(x1 - x0, per_r(lo1, -np.inf), per_r(hi1, np.inf))
        xr, _ = _cubic(r[None, :], x0[:, None], x1[:, None], c0[:, None], c1[:, None])
        dips = (xr <= floor).any(axis=1) & (d > 0)
        m0 = np.where(bad, np.where(dips, x1 - x0, c0), m0)
        m1 = np.where(bad, np.where(dips, x1 - x0, c1), m1)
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

    def _check_t(self, t):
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

    def path_parameter(self, t):
        r"""The curve's own parameter and its time derivatives at times ``t``.

        Returns
        -------
        s, s_dot, s_ddot : ndarray, each of shape t.shape
            :math:`s(t)` in ``curve.domain``, :math:`\dot s` (per second), :math:`\ddot s` (per
            second squared); at a grid point, of the interval that starts there.
        """
        t = self._check_t(t)
        flat = t.ravel()
        i = self._interval(flat)
        s, sd, sdd = self._state(i, flat - self.grid_times[i])
        return s.reshape(t.shape), sd.reshape(t.shape), sdd.reshape(t.shape)

    def __call__(self, t, order=0):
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

    def orientation(self, t, order=0):
        """The orientation at times ``t``: :meth:`__call__`."""
        return self(t, order)

    def position(self, t, order=0):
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

    def limit_ratios(self, t) -> dict:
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

    def sampled_ratios(self, per_interval: int = 4):
        """:meth:`limit_ratios` on the samples of :meth:`sampled` (both one-sided values at
        every grid point, for drawing): ``(t, {name: ratio})``."""
        out, t = {}, None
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

    def sampled(self, per_interval: int = 4, channel: str = "orientation"):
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

    def samples(self, per_interval: int = 4):
        """Times covering every grid interval at ``per_interval`` + 1 evenly spaced points, its
        ends included, with the interval each belongs to (so that both one-sided values at a
        grid point are there). Returns ``(i, tau)``: interval indices and times after its
        start (seconds)."""
        moving = np.flatnonzero(self._dt > 0)
        lam = np.linspace(0.0, 1.0, per_interval + 1)
        i = np.repeat(moving, len(lam))
        tau = (np.tile(lam, len(moving)) * self._dt[i]) * self.scale
        return i, tau
