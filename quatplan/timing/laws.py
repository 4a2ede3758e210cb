r"""The laws of one interval of a timed path's grid, by the arc length :math:`\sigma` across it.

- the squared path speed :math:`x` as a cubic Hermite in the arc-length fraction :math:`r`
  (:func:`_cubic`), its end slopes from the path accelerations at the interval's ends, kept
  within the limits' (:func:`_end_slopes`);
- the time to a point, :math:`t(\rho)`, a polynomial of degree 9 in a variable :math:`\rho`
  that takes the square-root behaviour out of a start or a stop (:func:`_fraction`,
  :func:`_time_law`, :func:`_horner`);
- the arc-length fraction as a polynomial in the fraction of the curve's own parameter, a
  quintic (or a monotone cubic) (:func:`_s_map`, :func:`_poly5`), and its inverse
  (:func:`_invert`);
- Gauss-Legendre nodes and weights, for the arc length by quadrature of the path's speed.

:class:`~quatplan.timing.motion.Motion` puts them together.
"""

from __future__ import annotations

import numpy as np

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


def _end_slopes(x0, x1, d, ends):
    """The slopes (per unit of r) of each interval's cubic x(r), from ``ends`` (the path
    accelerations at both ends and the bounds the limits allow there, as
    :meth:`~quatplan.timing.stages.Stages._ends` gives them): the path accelerations
    themselves, unless the cubic would dip below 0 or disagree with the change of x across the
    interval; then the secant kept within the bounds (or the secant itself, where that too
    would dip)."""
    a0, a1, (lo0, hi0, lo1, hi1) = ends
    a0, a1 = np.asarray(a0, float), np.asarray(a1, float)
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
    # (only where the path accelerations are not ridden: the same values, fewer rows)
    b = np.flatnonzero(bad)
    xr, _ = _cubic(r[None, :], x0[b, None], x1[b, None], c0[b, None], c1[b, None])
    dips = (xr <= floor[b]).any(axis=1) & (d[b] > 0)
    m0[b] = np.where(dips, (x1 - x0)[b], c0[b])
    m1[b] = np.where(dips, (x1 - x0)[b], c1[b])
    return m0, m1
