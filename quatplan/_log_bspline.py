r"""Method ``"log_bspline"``: the paper's first author's own C2 answer, as published.

PU Ya-song et al., "C2-Continuous Orientation Planning for Robot End-Effector with B-Spline Curve
Based on Logarithmic Quaternion", Mathematical Problems in Engineering 2020, article 2543824:
take the logarithm of each key quaternion to a point of :math:`\mathbb{R}^3`, interpolate the
points with a cubic B-spline with zero curvature at the end points, and take the exponential
back: :math:`q(t) = \exp(p(t))`, :math:`p(t) \in \mathbb{R}^3` the interpolating natural cubic
B-spline through :math:`p_k = \ln Q_k` (at the key times, or at ``u = k``). The interpolating
natural cubic B-spline is the natural cubic spline (the interpolant is unique); quatplan builds
it with scipy's ``make_interp_spline(k=3, bc_type="natural")``, takes its per-segment
polynomials, and evaluates each segment on its own, so a value at a knot is the
one-sided value of the segment asked for.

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
    _rotate,
)
from ._curve import Curve
from ._so3 import body_rates, rotvec_to_quaternion
from ._spline import cubic_pieces

#: |w| of a step's relative rotation below which the step is a half turn (a tie: both signs of
#: the next key are as short a way).
TIE = 1e-12


def _away_from_minus_one_at_ties(k: np.ndarray) -> np.ndarray:
    """Hemisphere-consistent keys where a key is -1 only if the way to it demands it.

    Where the step to a key is a half turn, either sign of that key is as short a way, and the
    tie-break of :func:`quatplan.hemisphere_consistent` may give -1, which has no logarithm.
    Then the key and all after it are negated: +1 there, and every later step keeps its sign.
    A key of -1 reached by steps shorter than a half turn (a full turn in three 120 deg steps)
    stays, and is refused. One pass over the keys (not over samples)."""
    k = k.copy()
    for j in range(1, len(k)):
        step_w = float(np.dot(k[j - 1], k[j]))
        if _is_minus_one(k[j]) and abs(step_w) <= TIE:
            k[j:] *= -1.0
    return k


class LogBSplineCurve(Curve):
    r"""Pu et al. (2020): a natural cubic B-spline through the keys' logarithms, exponentiated.

    See :mod:`quatplan._log_bspline`: C2 wherever defined, but it depends on the keys' signs,
    detours where the logarithm wraps past a full turn, and changes shape under a change of
    world frame. Rates and accelerations in closed form.
    """

    method = "log_bspline"
    analytic_acceleration = True

    def __init__(self, keys, method=None, times=None, *, shortest_path=True, normalize=False,
                 **options):
        super().__init__(keys, method, times, shortest_path=False, normalize=normalize,
                         **options)
        if shortest_path:
            k = self.keys * _canonical_sign(self.keys[:1])[:, None]
            self.keys = _away_from_minus_one_at_ties(_hemisphere_consistent(k))
            self.shortest_path = True
        self._build()

    def _build(self):
        from scipy.interpolate import make_interp_spline

        k = self.keys
        minus_one = _is_minus_one(k)
        if minus_one.any():
            j = int(np.argmax(minus_one))
            raise ValueError(f"keys[{j}] is (numerically) -1, a turn of 360 degrees: its "
                             "logarithm has no unique axis, so the log-quaternion B-spline "
                             "cannot pass through it")
        logs = _log_vec(k)
        self.logs = logs
        bspline = make_interp_spline(self.knots, logs, k=3, bc_type="natural")
        # Each segment's cubic, from the derivatives at its first key (a B-spline evaluated at
        # a knot takes the piece that starts there): powers tau^3 .. tau^0.
        start = self.knots[:-1]
        d = [bspline(start, nu) for nu in (3, 2, 1, 0)]
        self._coef = np.ascontiguousarray(
            np.stack((d[0] / 6.0, d[1] / 2.0, d[2], d[3]), axis=1))  # (n - 1, 4, 3)

    def _phi(self, i, h):
        """Rotation vector ``2 p`` and its first two derivatives on segments ``i`` at ``h``."""
        p, dp, ddp = cubic_pieces(self._coef, i, h * np.take(self.dt, i))
        return 2.0 * p, 2.0 * dp, 2.0 * ddp

    def _values(self, i, h):
        return rotvec_to_quaternion(self._phi(i, h)[0])

    def _rates(self, i, h, frame, acceleration):
        phi, dphi, ddphi = self._phi(i, h)
        w, a = body_rates(phi, dphi, ddphi if acceleration else None)
        out = a if acceleration else w
        if frame == "world":
            out = _rotate(rotvec_to_quaternion(phi), out)
        return out

    def _omega(self, i, h, frame):
        return self._rates(i, h, frame, False)

    def _alpha(self, i, h, frame):
        return self._rates(i, h, frame, True)
