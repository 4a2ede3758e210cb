r"""SQUAD (paper eq. 9), plain and with key times: controls, one kernel, two curves.

A SQUAD segment from :math:`Q_i` to :math:`Q_{i+1}` with an outgoing control :math:`A_i` and an
incoming control :math:`B_{i+1}` is

.. math::
    q(h) = \mathrm{SLERP}(\mathrm{SLERP}(Q_i, Q_{i+1}, h), \mathrm{SLERP}(A_i, B_{i+1}, h),
    2h(1-h)),

every SLERP the great arc as given (eq. 8, no sign flip). The paper's eq. (9) has
:math:`A_i = B_i = S_i`. Writing :math:`A_i = Q_i\exp(a_i)`, :math:`B_i = Q_i\exp(b_i)` and
:math:`L_i = \ln(Q_i^{-1}Q_{i+1})`, the curve leaves :math:`Q_i` with body angular velocity
:math:`2(L_i + 2a_i)` per unit of ``h`` and arrives at :math:`Q_{i+1}` with
:math:`2(L_i - 2b_{i+1})`. So it is C1 at knot ``i`` in real time exactly when
:math:`(L_i + 2a_i)/\Delta t_i = (L_{i-1} - 2b_i)/\Delta t_{i-1} = T_i` for some tangent
:math:`T_i`.

- ``"squad"`` (eq. 9): :math:`a_i = b_i = (L_{i-1} - L_i)/4`, i.e. :math:`T_i = (L_{i-1} + L_i)/2`
  per unit of ``h``: C1 in ``h``, and in time only when neighbouring intervals are equal.
- ``"squad_timed"``: the tangent :math:`T_i = (L_{i-1} + L_i)/(\Delta t_{i-1} + \Delta t_i)`, the
  mean rate over the two intervals (the non-uniform Catmull-Rom tangent), so
  :math:`a_i = (T_i\Delta t_i - L_i)/2`, :math:`b_i = (L_{i-1} - T_i\Delta t_{i-1})/2`. Both are
  convex combinations of :math:`\pm L_{i-1}/2` and :math:`\pm L_i/2`, so :math:`|a_i|, |b_i| \le
  \pi/4` for every ratio of intervals: no exponent passes :math:`\pi` and no logarithm wraps, and
  the curve is C1 in real time at any ratio. For equal intervals it is eq. (9).

The weighting of numpy-quaternion's ``squad`` (the mean of the two segment rates,
:math:`T_i = (L_{i-1}/\Delta t_{i-1} + L_i/\Delta t_i)/2`) gives the same curve for equal
intervals but exponents that grow with the ratio of intervals; past :math:`\pi` the logarithm
wraps and C1 is lost (at ratios of about 12 to 25 for large rotations). quatplan does not use it.

End rule, as the paper's: :math:`A_0 = Q_0`, :math:`B_{n-1} = Q_{n-1}`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._algebra import (
    _conjugate,
    _cross,
    _exp_vec,
    _hemisphere_consistent,
    _log_vec,
    _multiply,
    _rotate,
)
from ._curve import Curve
from ._slerp import _antipodal, _Arcs, _slerp
from .so3 import FixedJacobian, body_rates, jr, jr_inv
from .validation import check_keys, check_parameter, check_quaternion, check_times


def _squad_controls(keys: np.ndarray) -> np.ndarray:
    """Eq. (9), second line, with S_0 = Q_0 and S_(n-1) = Q_(n-1). No validation."""
    s = keys.copy()
    if len(keys) > 2:
        q = keys[1:-1]
        qinv = _conjugate(q)
        tangent = _log_vec(_multiply(qinv, keys[:-2])) + _log_vec(_multiply(qinv, keys[2:]))
        s[1:-1] = _multiply(q, _exp_vec(-0.25 * tangent))
    return s


def _squad_timed_controls(keys: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Outgoing and incoming controls ``A``, ``B`` with the tangent
    ``T_i = (L_(i-1) + L_i) / (dt_(i-1) + dt_i)`` (module docstring). No validation."""
    a = keys.copy()
    b = keys.copy()
    if len(keys) > 2:
        L = _log_vec(_multiply(_conjugate(keys[:-1]), keys[1:]))
        dt = np.diff(times)
        w_out = (dt[1:] / (dt[:-1] + dt[1:]))[:, None]  # dt_i / (dt_(i-1) + dt_i)
        w_in = 1.0 - w_out  # dt_(i-1) / (dt_(i-1) + dt_i)
        span = L[:-1] + L[1:]
        q = keys[1:-1]
        a[1:-1] = _multiply(q, _exp_vec(0.5 * (w_out * span - L[1:])))
        b[1:-1] = _multiply(q, _exp_vec(0.5 * (L[:-1] - w_in * span)))
    return a, b


def _refuse_opposite(c: np.ndarray, s: np.ndarray, segments=None) -> None:
    """Raise where the outer arc's ends are exactly opposite (``s = 0``, ``c < 0``)."""
    bad = (s == 0) & (c < 0)
    if np.any(bad):
        where = "here" if segments is None else f"on segment {int(segments[np.argmax(bad)])}"
        raise ValueError(
            f"SQUAD is undefined {where}: its two inner SLERPs are at opposite quaternions, so the "
            "outer great arc between them is not unique (keys a half turn apart with aligned "
            "tangents); use method='c2' or add a key in between"
        )


def _outer(qa: np.ndarray, qb: np.ndarray, g: np.ndarray, segments=None) -> np.ndarray:
    """The outer SLERP ``qa -> qb`` at fractions ``g``, row by row, in tangent form; refuses
    exactly opposite rows (an undefined arc). No validation otherwise."""
    c = np.einsum("ij,ij->i", qa, qb)
    perp = qb - c[:, None] * qa
    s = np.sqrt(np.einsum("ij,ij->i", perp, perp))
    _refuse_opposite(c, s, segments)
    x = np.arctan2(s, c)
    x *= g
    out = np.cos(x)[:, None] * qa
    out += (np.sin(x) / np.where(s > 0, s, 1.0))[:, None] * perp
    return out


def _check_control_arcs(start: np.ndarray, end: np.ndarray, what: str):
    bad = _antipodal(start, end)
    if bad.any():
        j = int(np.argmax(bad))
        raise ValueError(
            f"SQUAD is undefined on segment {j} (keys[{j}] -> keys[{j + 1}]): its {what} "
            f"controls are opposite quaternions, so the great arc between them is not unique "
            "(this happens when consecutive keys are half turns apart); use method='c2' or add "
            "a key in between"
        )


def squad_controls(
    keys: ArrayLike, shortest_path: bool = True, normalize: bool = False
) -> np.ndarray:
    r"""Auxiliary quaternions :math:`S_i` of SQUAD (paper eq. 9, second line).

    .. math::
        S_i = Q_i \exp\left(-\frac{\ln(Q_i^{-1} Q_{i-1}) + \ln(Q_i^{-1} Q_{i+1})}{4}\right),
        \qquad S_0 = Q_0,\ S_{n-1} = Q_{n-1}

    The end rule is the paper's: the first and last auxiliary quaternions equal the keys.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
        Key poses as unit quaternions, ``n >= 2``.
    shortest_path : bool, default True
        Make the keys hemisphere-consistent first (:func:`hemisphere_consistent`), so that every
        segment turns the short way; the controls then belong to the sign-corrected keys. With
        ``False`` the keys are used as given.
    normalize : bool, default False
        Normalise the keys instead of requiring unit norm (for values rounded in print).

    Returns
    -------
    s : ndarray, shape (n, 4)

    Examples
    --------
    >>> import quatplan as qp
    >>> keys = qp.keys_from_axis_angles([([1, 0, 0], 45), ([0, 0, 1], 60), ([1, 2, 3], 15)])
    >>> qp.squad_controls(keys)[1].round(4)
    array([ 0.7252, -0.1104, -0.0178,  0.6794])
    """
    k = check_keys(keys, "keys", normalize=normalize)
    if shortest_path:
        k = _hemisphere_consistent(k)
    return _squad_controls(k)


def squad_timed_controls(
    keys: ArrayLike, times: ArrayLike | None, shortest_path: bool = True, normalize: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    r"""SQUAD controls for keys at non-uniform times: C1 in real time at any ratio of intervals.

    Each key gets an outgoing control :math:`A_i` (used by segment ``i``) and an incoming one
    :math:`B_i` (used by segment ``i - 1``), with :math:`L_i = \ln(Q_i^{-1} Q_{i+1})` and the
    tangent :math:`T_i = (L_{i-1} + L_i) / (\Delta t_{i-1} + \Delta t_i)`:

    .. math::
        A_i = Q_i \exp\left(\frac{T_i\,\Delta t_i - L_i}{2}\right), \qquad
        B_i = Q_i \exp\left(\frac{L_{i-1} - T_i\,\Delta t_{i-1}}{2}\right).

    For equal intervals :math:`A_i = B_i = S_i` of eq. (9). Every exponent is at most
    :math:`\pi/4` long whatever the intervals (see :mod:`quatplan._squad`). End rule as the
    paper's: :math:`A_0 = Q_0`, :math:`B_{n-1} = Q_{n-1}`.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
    times : array-like, shape (n,)
        Strictly increasing key times.
    shortest_path, normalize : bool
        As in :func:`squad_controls`.

    Returns
    -------
    outgoing, incoming : ndarray, shape (n, 4) each

    References
    ----------
    The ``splines`` package documentation, "Spherical Quadrangle Interpolation (Squad)" and
    "Catmull-Rom splines" (non-uniform tangents), https://splines.readthedocs.io/.
    """
    k = check_keys(keys, "keys", normalize=normalize)
    if shortest_path:
        k = _hemisphere_consistent(k)
    return _squad_timed_controls(k, check_times(times, len(k)))


def squad_segment(
    q_i: ArrayLike, q_next: ArrayLike, s_i: ArrayLike, s_next: ArrayLike, h: ArrayLike
) -> np.ndarray:
    r"""One SQUAD segment (paper eq. 9, first line).

    .. math::
        \mathrm{SQUAD}(Q_i, Q_{i+1}, S_i, S_{i+1}, h) = \mathrm{SLERP}(
        \mathrm{SLERP}(Q_i, Q_{i+1}, h), \mathrm{SLERP}(S_i, S_{i+1}, h), 2h(1-h))

    Every SLERP here is eq. (8) as printed (no sign flip); sign consistency is the job of the
    keys (see :func:`squad_controls`).

    Parameters
    ----------
    q_i, q_next, s_i, s_next : array-like, shape (..., 4)
        Unit quaternions, broadcast together.
    h : float or array-like
        Local parameter(s) in ``[0, 1]``, broadcast against the leading axes.

    Returns
    -------
    q : ndarray, shape (..., 4)
    """
    qi = check_quaternion(q_i, "q_i")
    qn = check_quaternion(q_next, "q_next")
    si = check_quaternion(s_i, "s_i")
    sn = check_quaternion(s_next, "s_next")
    h = check_parameter(h, "h", 0.0, 1.0)
    try:
        shape = np.broadcast_shapes(qi.shape, qn.shape, si.shape, sn.shape, h.shape + (4,))
    except ValueError:
        raise ValueError(
            f"q_i {qi.shape}, q_next {qn.shape}, s_i {si.shape}, s_next "
            f"{sn.shape} and h {h.shape} do not broadcast together"
        ) from None
    for a, b, what in ((qi, qn, "q_i and q_next"), (si, sn, "s_i and s_next")):
        if np.any(_antipodal(*np.broadcast_arrays(a, b))):
            raise ValueError(
                f"{what} are opposite quaternions: the great arc between them is not unique"
            )
    flat = [np.broadcast_to(x, shape).reshape(-1, 4) for x in (qi, qn, si, sn)]
    hh = np.broadcast_to(h[..., None], shape)[..., 0].reshape(-1)
    qa = _slerp(flat[0], flat[1], hh)
    qb = _slerp(flat[2], flat[3], hh)
    return _outer(qa, qb, 2.0 * hh * (1.0 - hh)).reshape(shape)


def _body_rates(qa, qb, wa, wb, h):
    r"""Body angular velocity (per unit of ``h``) and the quaternion of SQUAD samples.

    :math:`q = A \exp(g\psi/2)` with ``A``, ``B`` the inner SLERPs, :math:`\psi = 2\ln(A^*B)`
    and :math:`g = 2h(1-h)`; with the SO(3) right Jacobian

    .. math::
        \omega_b = R(E)^T \omega_{b,A} + J_r(g\psi)\,(g'\psi + g\psi'), \qquad
        \psi' = J_r^{-1}(\psi)\,(\omega_{b,B} - R(A^*B)^T \omega_{b,A}),

    :math:`E = \exp(g\psi/2)`. No validation.
    """
    p = _multiply(_conjugate(qa), qb)
    psi = 2.0 * _log_vec(p)
    dpsi = jr_inv(psi, wb - _rotate(_conjugate(p), wa))
    g = (2.0 * h * (1.0 - h))[:, None]
    dg = (2.0 - 4.0 * h)[:, None]
    phi = g * psi
    e = _exp_vec(0.5 * phi)
    q = _multiply(qa, e)
    omega_b = _rotate(_conjugate(e), wa) + jr(phi, dg * psi + g * dpsi)
    return omega_b, q


def _body_acceleration(qa, qb, wa, wb, h):
    r"""Body angular velocity and acceleration (per unit of ``h``) and the quaternion of SQUAD
    samples, in closed form.

    With the notation of :func:`_body_rates` and :math:`\omega_p = \omega_{b,B} - R(p)^T
    \omega_{b,A}` the body rate of :math:`p = A^*B` (both inner SLERPs turn at constant body
    rates, so :math:`\omega_p' = \omega_p \times R(p)^T\omega_{b,A}`):

    .. math::
        \psi'' = J_r^{-1}(\psi)\,(\omega_p' - \dot J_r(\psi)\,\psi'), \qquad
        \varphi'' = g''\psi + 2g'\psi' + g\psi'', \\
        \alpha_b = -\omega_E \times R(E)^T\omega_{b,A} + J_r(\varphi)\,\varphi''
                    + \dot J_r(\varphi)\,\varphi',

    :math:`\omega_E = J_r(\varphi)\varphi'` the body rate of :math:`E`, :math:`g'' = -4`.
    No validation."""
    p = _multiply(_conjugate(qa), qb)
    psi = 2.0 * _log_vec(p)
    wa_p = _rotate(_conjugate(p), wa)
    w_p = wb - wa_p
    at_psi = FixedJacobian(psi)  # (its coefficients once for the three products)
    dpsi = at_psi.inv(w_p)
    ddpsi = at_psi.inv(_cross(w_p, wa_p) - at_psi.dot(dpsi))
    g = (2.0 * h * (1.0 - h))[:, None]
    dg = (2.0 - 4.0 * h)[:, None]
    phi = g * psi
    dphi = dg * psi + g * dpsi
    ddphi = -4.0 * psi + 2.0 * dg * dpsi + g * ddpsi
    e = _exp_vec(0.5 * phi)
    q = _multiply(qa, e)
    w_e, a_e = body_rates(phi, dphi, ddphi)
    wa_e = _rotate(_conjugate(e), wa)
    return wa_e + w_e, a_e - _cross(w_e, wa_e), q


class SquadCurve(Curve):
    r"""The paper's SQUAD (eq. 9): C1 in ``u``, with the paper's end rule.

    Each segment runs over its local ``h`` uniformly whatever the key times, so with key times
    of unequal intervals its angular velocity jumps at the knots by the ratio of the intervals
    (use ``"squad_timed"``). Angular velocity and acceleration in closed form
    (:func:`_body_rates`, :func:`_body_acceleration`).

    Options
    -------
    controls : array-like, shape (n, 4), optional
        Auxiliary quaternions to use instead of eq. (9)'s (for example a set printed in a paper,
        to see what it implies); used as given (normalised with ``normalize=True``).
    """

    method = "squad"
    continuity_without_times = "C1"
    options: tuple[str, ...] = ("controls",)
    analytic_acceleration = True

    def _setup(self, controls=None):
        if controls is None:
            s_out = s_in = _squad_controls(self.keys)
        else:
            s_out = s_in = check_quaternion(controls, "controls", normalize=self.normalize)
            if s_out.shape != self.keys.shape:
                raise ValueError(
                    f"Expected controls with the shape of keys {self.keys.shape}, got {s_out.shape}"
                )
        self._build(s_out, s_in)

    def _build(self, s_out, s_in):
        k = self.keys
        self.controls_out, self.controls_in = s_out, s_in
        _check_control_arcs(s_out[:-1], s_in[1:], "two")
        self._arcs_q = _Arcs(k[:-1], k[1:])
        self._arcs_s = _Arcs(s_out[:-1], s_in[1:])
        self._wa = 2.0 * _log_vec(_multiply(_conjugate(k[:-1]), k[1:]))
        self._wb = 2.0 * _log_vec(_multiply(_conjugate(s_out[:-1]), s_in[1:]))

    def _values(self, i, h):
        qa = self._arcs_q.at(i, h)
        qb = self._arcs_s.at(i, h)
        g = 1.0 - h
        g *= h
        g *= 2.0
        return _outer(qa, qb, g, i)

    def _inner(self, i, h):
        """The two inner SLERPs at the samples, with their body rates; refused where they are
        opposite (the outer SLERP has no unique arc)."""
        qa = self._arcs_q.at(i, h)
        qb = self._arcs_s.at(i, h)
        c = np.einsum("ij,ij->i", qa, qb)
        perp = qb - c[:, None] * qa
        _refuse_opposite(c, np.einsum("ij,ij->i", perp, perp), i)
        return qa, qb, np.take(self._wa, i, axis=0), np.take(self._wb, i, axis=0)

    def _omega(self, i, h, frame):
        w, q = _body_rates(*self._inner(i, h), h)
        if frame == "world":
            w = _rotate(q, w)
        return w * np.take(self._inv_dt, i)[:, None]

    def _alpha(self, i, h, frame):
        return self._omega_alpha(i, h, frame)[1]

    def _omega_alpha(self, i, h, frame):
        w, a, q = _body_acceleration(*self._inner(i, h), h)
        if frame == "world":
            w, a = _rotate(q, w), _rotate(q, a)
        inv = np.take(self._inv_dt, i)[:, None]
        return w * inv, a * inv**2


class SquadTimedCurve(SquadCurve):
    r"""SQUAD for keys at their own times: C1 in real time at any ratio of intervals.

    Controls from :func:`squad_timed_controls` (the tangent
    :math:`T_i = (L_{i-1} + L_i)/(\Delta t_{i-1} + \Delta t_i)`); without ``times`` it is eq. (9).
    Still only C1: its angular acceleration jumps at the knots.
    """

    method = "squad_timed"
    continuity = "C1"
    options = ()

    def _setup(self):
        s_out, s_in = _squad_timed_controls(self.keys, self.knots)
        self._build(s_out, s_in)
