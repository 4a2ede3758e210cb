r"""Method ``"log_bspline"``: the paper's first author's own C2 answer, as published.

PU Ya-song et al., "C2-Continuous Orientation Planning for Robot End-Effector with B-Spline Curve
Based on Logarithmic Quaternion", Mathematical Problems in Engineering 2020, article 2543824:
take the logarithm of each key quaternion to a point of :math:`\mathbb{R}^3`, interpolate the
points with a cubic B-spline with zero curvature at the end points, and take the exponential
back: :math:`q(t) = \exp(p(t))`, :math:`p(t) \in \mathbb{R}^3` an interpolating cubic
B-spline through :math:`p_k = \ln Q_k` (at the key times, or at ``u = k``).

Two end conditions (option ``ends``); both give a C2 cubic spline through the logarithms, and
both have zero curvature of the :math:`\mathbb{R}^3` curve at its ends:

- ``ends="natural"`` (the default): :math:`\ddot p = 0` at the first and last key, the natural
  cubic spline (the interpolant is unique; equal to scipy's ``make_interp_spline(k=3,
  bc_type="natural")`` to 2e-14, tested). This is how the paper's *text* reads ("zero
  curvature at endpoints") and what InterpolatePy's ``LogQuaternionInterpolation`` does.
- ``ends="repeated"``: the end control points of the uniform cubic B-spline repeated,
  :math:`d_0 = d_1` and :math:`d_{n+1} = d_n`, which is what the paper's *worked example*
  computed (its Table 2 prints :math:`d_0 = d_1` and :math:`d_5 = d_4`; its Tables 4-5 are
  reproduced by this curve and by no natural spline: notebook 10, :mod:`quatplan.app.c2paper`).
  For unit knots it is :math:`\ddot p = 2\dot p` at the first key and
  :math:`\ddot p = -2\dot p` at the last: :math:`\ddot p \parallel \dot p`, so the curvature
  :math:`|\dot p\times\ddot p|/|\dot p|^3` is zero there too, but :math:`\ddot p \ne 0`. With
  key times quatplan uses the same relation over the end interval,
  :math:`\ddot p = 2\dot p/\Delta t_0` at the start and :math:`\ddot p = -2\dot p/\Delta
  t_{n-2}` at the end (equally spaced times give the uniform curve, retimed); the paper
  itself has no key times. quatplan solves the tridiagonal system for the slopes at the keys
  itself (the ends' rows :math:`3m_0 + m_1 = 3s_0` and :math:`m_{n-2} + 3m_{n-1} = 3s_{n-2}`,
  :math:`s` the chords' slopes; the natural spline has :math:`2m_0 + m_1 = 3s_0`).

quatplan keeps each segment's cubic about both of its keys and evaluates it from the nearer one,
each segment on its own, so a value at a knot is the one-sided value of the segment asked for,
and both sides of a knot give its value and slope exactly.

What the method is and is not (tested in ``tests/test_log_bspline.py``, shown in notebook 07):

- It is C2 on SO(3) wherever it is defined: :math:`p` is C2 and :math:`\exp` is smooth, so the
  angular velocity :math:`J_r(2p)\,2\dot p` and acceleration are continuous.
- It depends on the sign of each key: :math:`\ln(-q) \ne \ln q` (the same pose, a different
  point of :math:`\mathbb{R}^3`). quatplan makes the first key's scalar part non-negative and
  the sequence hemisphere-consistent before taking logarithms (``shortest_path=True``); with
  ``shortest_path=False`` the keys' own signs are used, as a reader of the paper would.
- The logarithm wraps at :math:`q = -1` (a turn of 360 degrees): two nearly equal poses on either
  side of it have logarithms about :math:`2\pi` apart, so a sequence of keys that turns past a
  full turn in total makes the spline take a detour (its path length jumps), and a key exactly at
  ``-1`` has no logarithm at all (refused). Where the step to a key is a half turn, both signs
  of the key are as short, and quatplan takes the one that is not -1.
- It is not invariant under a change of world frame: rotating every key by the same :math:`R`
  moves the points :math:`\ln(R Q_k)` non-linearly, and the curve changes shape (not only its
  orientation). SLERP, SQUAD and ``"c2"`` are invariant.
"""

from __future__ import annotations

import numpy as np

from ._algebra import (
    _canonical_sign,
    _hemisphere_consistent,
    _is_minus_one,
    _log_vec,
)
from ._chart import ChartCurve
from ._spline import cubic_pieces, slope_system, tridiagonal_solve
from .validation import check_choice

#: |w| of a step's relative rotation below which the step is a half turn (a tie: both signs of
#: the next key are as short a way).
TIE = 1e-12

#: The end conditions of option ``ends``: zero second derivative of the logarithms' spline
#: (``"natural"``), or the uniform B-spline's end control points repeated (``"repeated"``,
#: the paper's worked example).
ENDS = ("natural", "repeated")


def _away_from_minus_one_at_ties(k: np.ndarray) -> np.ndarray:
    """Hemisphere-consistent keys where a key is -1 only if the way to it demands it.

    Where the step to a key is a half turn, either sign of that key is as short a way, and the
    tie-break of :func:`quatplan.hemisphere_consistent` may give -1, which has no logarithm.
    Then the key and all after it are negated: +1 there, and every later step keeps its sign.
    A key of -1 reached by steps shorter than a half turn (a full turn in three 120 deg steps)
    stays, and is refused. A loop over the keys that are +1 or -1 only: negating keys never
    makes another key one of them."""
    k = k.copy()
    candidates = (np.linalg.norm(k[:, 1:], axis=-1) <= 1e-12) & (k[:, 0] != 0)
    for j in np.flatnonzero(candidates[1:]) + 1:
        step_w = float(np.dot(k[j - 1], k[j]))
        if _is_minus_one(k[j]) and abs(step_w) <= TIE:
            k[j:] *= -1.0
    return k


def _end_pieces(p: np.ndarray, dt: np.ndarray, ends: str):
    r"""Per-segment cubics (powers ``tau^3 .. tau^0``, ``tau`` in the parameter since the
    segment's first key) of the C2 cubic spline through ``p`` (n, 3) at knot intervals ``dt``.
    ``ends="natural"``: :math:`\ddot p = 0` at the first and last knot. ``ends="repeated"``:
    :math:`\ddot p = 2\dot p/\Delta t_0` at the first knot and
    :math:`\ddot p = -2\dot p/\Delta t_{n-2}` at the last, for unit intervals the uniform
    cubic B-spline whose end control points are repeated. One banded solve for the slopes
    :math:`m` at the knots; then each segment's Hermite cubic, from its own two keys and
    slopes only, in two forms: about its first key (``forward``) and about its last
    (``backward``, powers of ``tau - dt``). Evaluated from the nearer key, the two sides of a
    knot give its value and slope exactly: an error of 3e-11 in the value at a knot, where the
    curve turns at 3e5 rad/s beside a 1e-6 s interval, was an angular acceleration jump of
    1.1e-6 of the acceleration, a C2 knot judged not C2."""
    s = np.diff(p, axis=0) / dt[:, None]  # chord slopes (n - 1, 3)
    ab, rhs = slope_system(s, dt)  # the interior knots
    # the ends: natural 2 m0 + m1 = 3 s0 and m_{n-2} + 2 m_{n-1} = 3 s_{n-2} (p'' = 0);
    # repeated 3 m0 + m1 = 3 s0 and m_{n-2} + 3 m_{n-1} = 3 s_{n-2}
    diagonal = 2.0 if ends == "natural" else 3.0
    ab[1, 0], ab[0, 1], rhs[0] = diagonal, 1.0, 3.0 * s[0]
    ab[1, -1], ab[2, -2], rhs[-1] = diagonal, 1.0, 3.0 * s[-1]
    m = tridiagonal_solve(ab, rhs)
    d = dt[:, None]
    c3 = (m[:-1] + m[1:] - 2.0 * s) / d**2
    c2 = (3.0 * s - 2.0 * m[:-1] - m[1:]) / d
    forward = np.stack((c3, c2, m[:-1], p[:-1]), axis=1)  # (n - 1, 4, 3)
    # the same cubic about each segment's last key (powers of tau - dt): its value and slope
    # there are that key's own, exactly, as the next segment's are at its start
    backward = np.stack((c3, c2 + 3.0 * c3 * d, m[1:], p[1:]), axis=1)
    return np.ascontiguousarray(forward), np.ascontiguousarray(backward)


class LogBSplineCurve(ChartCurve):
    r"""Pu et al. (2020): a cubic B-spline through the keys' logarithms, exponentiated.

    See :mod:`quatplan._log_bspline`: C2 wherever defined, but it depends on the keys' signs,
    detours where the logarithm wraps past a full turn, and changes shape under a change of
    world frame. Rates and accelerations in closed form.

    Options
    -------
    ends : {"natural", "repeated"}, default "natural"
        ``"natural"``: zero second derivative of the logarithms' spline at the first and last
        key (the natural cubic spline; how the paper's text reads). ``"repeated"``: the uniform
        B-spline's end control points repeated, :math:`d_0 = d_1`, :math:`d_{n+1} = d_n`
        (what the paper's worked example computed: its Tables 2, 4 and 5); for unit knots
        :math:`\ddot p = 2\dot p` at the start and :math:`-2\dot p` at the end, with key
        times the same over the end interval.

    Attributes
    ----------
    ends : str
    logs : ndarray, shape (n, 3)
        The keys' logarithms :math:`\ln Q_k` (half the rotation vectors).
    """

    method = "log_bspline"
    continuity = "C2"
    options = ("ends",)
    analytic_acceleration = True

    def _prepare_keys(self, keys, shortest_path):
        """With ``shortest_path``: the first key's scalar part non-negative, the sequence
        hemisphere-consistent, and -1 avoided where a half turn leaves the sign free (the
        logarithms depend on the signs); else the keys as given."""
        if not shortest_path:
            return keys
        k = keys * _canonical_sign(keys[:1])[:, None]
        return _away_from_minus_one_at_ties(_hemisphere_consistent(k))

    def _setup(self, ends="natural"):
        self.ends = check_choice(ends, "ends", ENDS)
        k = self.keys
        minus_one = _is_minus_one(k)
        if minus_one.any():
            j = int(np.argmax(minus_one))
            raise ValueError(
                f"keys[{j}] is (numerically) -1, a turn of 360 degrees: its "
                "logarithm has no unique axis, so the log-quaternion B-spline "
                "cannot pass through it"
            )
        logs = _log_vec(k)
        self.logs = logs
        self._coef, self._coef_end = _end_pieces(logs, self.dt, self.ends)

    def rotation_vectors(self, u, order: int = 0, side: str = "right") -> np.ndarray:
        r"""The spline in :math:`\mathbb{R}^3` itself: the rotation vector :math:`2p(u)`
        (the paper's "logarithm point", angle times axis) or its ``order``-th derivative in the
        curve parameter (1 or 2), one-sided at a knot by ``side``.

        Returns
        -------
        ndarray, shape u.shape + (3,)
        """
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
        check_choice(side, "side", ("right", "left"))
        u = self.check_parameter(u)
        i, h = self.locate(u.ravel(), side)
        return self._phi(i, h)[order].reshape(u.shape + (3,))

    def _phi(self, i, h):
        """Rotation vector ``2 p`` and its first two derivatives on segments ``i`` at ``h``."""
        d = np.take(self.dt, i)
        back = h > 0.5
        if not back.any():
            p, dp, ddp = cubic_pieces(self._coef, i, h * d)
        else:  # from each segment's nearer key
            p, dp, ddp = (np.empty((len(h), 3)) for _ in range(3))
            for mask, coef, tau in (
                (~back, self._coef, h * d),
                (back, self._coef_end, (h - 1.0) * d),
            ):
                p[mask], dp[mask], ddp[mask] = cubic_pieces(coef, i[mask], tau[mask])
        return 2.0 * p, 2.0 * dp, 2.0 * ddp

    def _chart(self, i, h, derivatives):
        """The chart of :class:`quatplan.ChartCurve`: about the identity, in the parameter
        since each segment's first key."""
        phi, dphi, ddphi = self._phi(i, h)
        return None, phi, dphi, ddphi, None
