r"""Method ``"c2"``: C2 through every key at its time, from rest to rest, in closed form.

Construction (quatplan's own; every step is exact or a linear solve):

1. **Knot rates.** Each segment's world chord rate is :math:`v_i = R(Q_i)\,r_i/\Delta t_i` with
   :math:`r_i` the rotation vector of :math:`Q_i^{-1}Q_{i+1}` (the constant world angular
   velocity of SLERP on that segment). The world angular velocity :math:`m_k` at every key comes
   from the tridiagonal system of a cubic spline through those chords,

   .. math::
       \Delta t_k\, m_{k-1} + 2(\Delta t_{k-1} + \Delta t_k)\, m_k + \Delta t_{k-1}\, m_{k+1}
       = 3(\Delta t_k v_{k-1} + \Delta t_{k-1} v_k),

   with :math:`m_0 = m_{n-1} = 0` for ``ends="rest"`` or the natural end rows
   (:math:`2m_0 + m_1 = 3v_0`, zero curvature) for ``ends="natural"``; the angular acceleration
   :math:`\alpha_k` at an interior key is that cubic's second derivative there (the same from
   both sides), and 0 at the two end keys in both modes.
2. **Segments.** On segment ``i``, :math:`q(h) = Q_i \exp(\varphi(h)/2)` with :math:`\varphi` the
   quintic Hermite polynomial in ``h`` that matches, at both ends, the rotation
   (:math:`\varphi(0) = 0`, :math:`\varphi(1) = r_i`), the angular velocity and the angular
   acceleration of step 1, converted to :math:`\varphi'` and :math:`\varphi''` through the SO(3)
   right Jacobian (:mod:`quatplan.so3`).

So the curve passes through every key exactly, and its angular velocity and acceleration at a
key are the same values from both sides: it is C2 on SO(3) by construction, at any key times.
With ``ends="rest"`` it starts and stops at rest (:math:`\omega = \alpha = 0`); through two keys
it is the minimum-jerk rest-to-rest turn about the geodesic axis
(:math:`\varphi = (10h^3 - 15h^4 + 6h^5)\,r`). With ``ends="natural"`` through two keys it is
SLERP. At a hold (two consecutive equal keys) it stops by default (``holds="stop"``):
:math:`\omega = \alpha = 0` at both keys, so the arm stays exactly still in between. The
construction uses only relative rotations and world-frame rates, so it does not depend on the
choice of world frame or of body frame (rotating all keys on either side rotates the curve with
them). Rates and accelerations are in closed form.
"""

from __future__ import annotations

import numpy as np

from ._algebra import HOLD_TOL, _conjugate, _multiply, _rotate, _rotation_angle
from ._chart import ChartCurve
from ._spline import slope_system, tridiagonal_solve
from .so3 import FixedJacobian, quaternion_to_rotvec
from .validation import check_choice, check_positive

ENDS = ("rest", "natural")
HOLDS = ("stop", "pass")

# Quintic Hermite basis on [0, 1] as coefficients of h^0..h^5; rows: d1(0), d2(0), value(1),
# d1(1), d2(1) (the value at 0 is 0 in the segment's chart).
_BASIS = np.array(
    [
        [0.0, 1.0, 0.0, -6.0, 8.0, -3.0],
        [0.0, 0.0, 0.5, -1.5, 1.5, -0.5],
        [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
        [0.0, 0.0, 0.0, -4.0, 7.0, -3.0],
        [0.0, 0.0, 0.0, 0.5, -1.0, 0.5],
    ]
)


#: The backward form's data are the forward ones reordered and signed, ``(-d1, dd1, -d, -d0,
#: dd0)``: rows of ``(d0, dd0, d, d1, dd1)`` and the signs folded into the basis (a product
#: with ``-b`` is exactly the negated product with ``b``).
_ORDER = np.array([0, 1, 2, 3, 4, 3, 4, 2, 0, 1])
_SIGNED = np.array([1.0, 1.0, 1.0, 1.0, 1.0, -1.0, 1.0, -1.0, -1.0, 1.0])[:, None] * np.tile(
    _BASIS, (2, 1)
)
_HIGH = np.ascontiguousarray(_SIGNED[:, 3:, None])  # (10, 3, 1): the powers h^3 .. h^5
_LOW = _SIGNED.reshape(2, 5, 6)[:, [0, 1], [1, 2], None]  # (2, 2, 1): h^1 from d0, h^2 from dd0


def hermite_quintics(d0, dd0, d, d1, dd1):
    """The quintic Hermite segments from their first and second derivatives at both ends
    (``d0, dd0`` at ``h = 0``, ``d1, dd1`` at ``h = 1``, each (m, k)) and their change ``d``
    over the segment: ``(forward, backward)``, each (m, 6, k), the powers ``h^0 .. h^5`` of
    the change from the segment's start and the powers of ``g = 1 - h`` of the change from
    its end. The backward form is built from the end's own data (the mirror image: slope
    ``-d1``, curvature ``dd1``), so a zero end slope is exactly zero in it.

    Each power is the sum over the five data of data times :data:`_BASIS`, added in the
    data's order from 0 (as ``einsum`` adds them), both forms at once: the sum of the basis'
    non-zero terms (a zero term adds nothing, and a sum from 0 is never -0: ``+ 0.0``)."""
    m, k = d.shape
    n = m * k
    data = np.concatenate((d0, dd0, d, d1, dd1)).reshape(5, 1, n)[_ORDER]  # (10, 1, n)
    out = np.empty((2, 6, n))
    out[:, 0] = 0.0
    np.multiply(data.reshape(2, 5, n)[:, :2], _LOW, out=out[:, 1:3])
    np.add.reduce((data * _HIGH).reshape(2, 5, 3, n), axis=1, out=out[:, 3:])
    out[:, 1:] += 0.0
    both = out.reshape(2, 6, m, k).transpose(0, 2, 1, 3)
    return np.ascontiguousarray(both[0]), np.ascontiguousarray(both[1])


def _horner(c, x, derivatives):
    """Powers ``c`` (N, 6, k) at ``x`` (N,): the value and up to 2 derivatives."""
    x = x[:, None]
    p = c[:, 5] * x
    for k in (4, 3, 2, 1):
        p += c[:, k]
        p *= x
    p += c[:, 0]
    if derivatives == 0:
        return p, None, None
    dp = (5.0 * c[:, 5]) * x
    for k in (4, 3, 2):
        dp += k * c[:, k]
        dp *= x
    dp += c[:, 1]
    if derivatives == 1:
        return p, dp, None
    ddp = (20.0 * c[:, 5]) * x
    for k in (4, 3):
        ddp += k * (k - 1) * c[:, k]
        ddp *= x
    ddp += 2.0 * c[:, 2]
    return p, dp, ddp


def quintic_values(forward, backward, whole, i, h, derivatives=2):
    """The change from each segment's start and its first ``derivatives`` derivatives in
    ``h``, at local ``h`` on segments ``i``, from :func:`hermite_quintics` and each segment's
    whole change ``whole`` (m, k): the forward powers where ``h <= 1/2``; beyond, ``whole +
    q(1 - h)`` with ``q`` the backward powers (its derivatives ``-q'``, ``q''``). No
    validation."""
    back = h > 0.5
    if not back.any():
        return _horner(np.take(forward, i, axis=0), h, derivatives)
    out = [np.empty((len(h), forward.shape[2])) if k <= derivatives else None for k in range(3)]
    for mask, coef, x in ((~back, forward, h), (back, backward, 1.0 - h)):
        if not mask.any():
            continue
        vals = list(_horner(np.take(coef, i[mask], axis=0), x[mask], derivatives))
        if coef is backward:
            vals[0] = vals[0] + np.take(whole, i[mask], axis=0)
            if derivatives >= 1:
                vals[1] = -vals[1]
        for k in range(derivatives + 1):
            out[k][mask] = vals[k]
    return tuple(out)


def _knot_rates(v: np.ndarray, dt: np.ndarray, ends: str, stops=None):
    """World angular velocities ``m`` (n, 3) and accelerations ``alpha`` (n, 3) at the keys,
    from the cubic-spline system over the chord rates ``v`` (n - 1, 3); keys where ``stops``
    (n,) is True get ``m = alpha = 0``. No validation."""
    n = len(dt) + 1
    ab, rhs = slope_system(v, dt)  # the interior knots; the ends and stops below
    if ends == "rest":
        ab[1, 0] = ab[1, -1] = 1.0
    else:
        ab[1, 0], ab[0, 1], rhs[0] = 2.0, 1.0, 3.0 * v[0]
        ab[1, -1], ab[2, -2], rhs[-1] = 2.0, 1.0, 3.0 * v[-1]
    if stops is not None and not stops.any():
        stops = None  # no key stops: nothing to set
    if stops is not None:
        for j in np.flatnonzero(stops).tolist():  # row j becomes m_j = 0 (banded storage)
            ab[1, j] = 1.0
            if j >= 1:
                ab[2, j - 1] = 0.0  # a[j, j-1]
            if j + 1 < n:
                ab[0, j + 1] = 0.0  # a[j, j+1]
            rhs[j] = 0.0
    m = tridiagonal_solve(ab, rhs)
    # the rows m_j = 0 hold exactly: the solver's row pivoting (an end row's 1 beside a
    # neighbour's interval of 680 s) leaves rounding of the other rows there (2.8e-11 mm/s in
    # a tool path's positions), a speed that is not zero and sets the direction of travel
    # within 1e-7 of the segment's start
    if ends == "rest":
        m[0] = m[-1] = 0.0
    if stops is not None:
        m[stops] = 0.0
    alpha = np.zeros((n, 3))
    if n > 2:
        alpha[1:-1] = (6.0 * v[1:] - 4.0 * m[1:-1] - 2.0 * m[2:]) / dt[1:, None]
    if stops is not None:
        alpha[stops] = 0.0
    return m, alpha


class C2Curve(ChartCurve):
    r"""C2 through every key at the given times, exact at the keys, with closed-form rates.

    See :mod:`quatplan._c2` for the construction.

    Options
    -------
    ends : {"rest", "natural"}, default "rest"
        ``"rest"``: angular velocity and acceleration are zero at the first and last key (the
        arm starts and stops at rest). ``"natural"``: zero acceleration (curvature) at the ends,
        the end velocity is free (a natural cubic spline's).
    holds : {"stop", "pass"}, default "stop"
        Where two consecutive keys are the same pose (a hold), ``"stop"`` makes the angular
        velocity and acceleration zero at both keys, so the arm stays exactly still for the
        whole hold (and is still C2); ``"pass"`` treats a hold like any segment (the curve then
        leaves the held pose inside it, as SQUAD and the splines do).
    hold_tol : float, default :data:`quatplan.HOLD_TOL` (0.001 deg, in rad)
        Two consecutive keys closer than this rotation angle are a hold: a pose a robot export
        repeats with its rounding (1e-4 deg apart, say) holds still too, between the two
        (within their distance) instead of swinging away (22.7 deg on KUKA A, B, C rows
        90,0,0 / 90.0001,0,0 with 1e-9). 0 holds only exact repeats.
    """

    method = "c2"
    continuity = "C2"
    options = ("ends", "holds", "hold_tol")
    analytic_acceleration = True

    def _setup(self, ends="rest", holds="stop", hold_tol=HOLD_TOL):
        self.ends = check_choice(ends, "ends", ENDS)
        self.holds = check_choice(holds, "holds", HOLDS)
        self.hold_tol = check_positive(hold_tol, "hold_tol", minimum=0.0)
        k = self.keys
        dt = self.dt
        r = quaternion_to_rotvec(_multiply(_conjugate(k[:-1]), k[1:]))  # (n - 1, 3) body
        v = _rotate(k[:-1], r) / dt[:, None]  # world chords
        stops = None
        if self.holds == "stop":
            held = _rotation_angle(k[:-1], k[1:]) <= self.hold_tol
            stops = np.zeros(len(k), dtype=bool)
            stops[:-1] |= held
            stops[1:] |= held
        m, alpha = _knot_rates(v, dt, self.ends, stops)
        self.knot_velocity, self.knot_acceleration = m, alpha  # world frame
        wb, ab = _rotate(_conjugate(k), np.stack((m, alpha)))  # body at each key, both at once
        dts = dt[:, None]
        d0 = dts * wb[:-1]
        dd0 = dts**2 * ab[:-1]
        jacobian = FixedJacobian(r)  # its coefficients once for the three products
        d1 = jacobian.inv(dts * wb[1:])
        dd1 = jacobian.inv(dts**2 * ab[1:] - jacobian.dot(d1))
        # powers h^0..h^5 of each segment's quintic, and its end value r_i kept exactly
        self._poly, self._poly_end = hermite_quintics(d0, dd0, r, d1, dd1)
        self._end = np.ascontiguousarray(r)

    def _phi(self, i, h, derivatives=2):
        """The quintic (and its first ``derivatives`` derivatives) in ``h`` on segments ``i``.

        Horner's rule on the powers of ``h`` in the first half of a segment and on those of
        ``1 - h`` (:func:`hermite_quintics`) in the second, so that the rates near either end
        are as accurate as at it (a rest end's are not rounding of cancelling terms); at
        ``h = 1`` the value is the segment's rotation vector ``r_i`` itself."""
        p, dp, ddp = quintic_values(self._poly, self._poly_end, self._end, i, h, derivatives)
        end = h == 1.0
        if end.any():
            p[end] = np.take(self._end, i[end], axis=0)
        return p, dp, ddp

    def _chart(self, i, h, derivatives):
        """The chart of :class:`quatplan.ChartCurve`: about each segment's first key, in ``h``
        (so ``inv`` is 1 / dt)."""
        p, dp, ddp = self._phi(i, h, derivatives)
        inv = np.take(self._inv_dt, i)[:, None] if derivatives else None
        return np.take(self.keys, i, axis=0), p, dp, ddp, inv
