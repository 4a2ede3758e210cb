r"""Rotation vectors and the right Jacobian of SO(3), for the closed-form rates of the curves.

A curve written as :math:`q(t) = Q \otimes \exp(\varphi(t)/2)` with a rotation vector
:math:`\varphi` (angle ``|phi|`` about ``phi/|phi|``) has body angular velocity and acceleration

.. math::
    \omega_b = J_r(\varphi)\,\dot\varphi, \qquad
    \dot\omega_b = J_r(\varphi)\,\ddot\varphi + \dot J_r(\varphi)\,\dot\varphi,

with :math:`J_r(\varphi)x = x - c_1(a)\,\varphi\times x + c_2(a)\,\varphi\times(\varphi\times x)`,
:math:`a = |\varphi|`, :math:`c_1 = (1 - \cos a)/a^2`, :math:`c_2 = (a - \sin a)/a^3`. Its
inverse is :math:`J_r^{-1}x = x + \tfrac12\varphi\times x + c(a)\,\varphi\times(\varphi\times x)`
with :math:`c = 1/a^2 - \cot(a/2)/(2a)`, valid for :math:`a < 2\pi` (written with the cotangent it
is exact at :math:`a = \pi`, a half turn). Every coefficient switches to its Taylor series
(to :math:`a^{16}`) below :data:`SERIES_ANGLE`, where the direct formulas cancel. All functions
here skip validation.
"""

from __future__ import annotations

import numpy as np

from ._algebra import _cross, _log_vec

#: Below this angle the Jacobian coefficients use their Taylor series.
SERIES_ANGLE = 0.5

# Taylor coefficients in a^0, a^2, ..., a^16 (sympy series of the closed forms).
_C1 = np.array(
    [
        1 / 2,
        -1 / 24,
        1 / 720,
        -1 / 40320,
        1 / 3628800,
        -1 / 479001600,
        1 / 87178291200,
        -1 / 20922789888000,
        1 / 6402373705728000,
    ]
)
_C2 = np.array(
    [
        1 / 6,
        -1 / 120,
        1 / 5040,
        -1 / 362880,
        1 / 39916800,
        -1 / 6227020800,
        1 / 1307674368000,
        -1 / 355687428096000,
        1 / 121645100408832000,
    ]
)
_D1 = np.array(
    [
        -1 / 12,
        1 / 180,
        -1 / 6720,
        1 / 453600,
        -1 / 47900160,
        1 / 7264857600,
        -1 / 1494484992000,
        1 / 400148356608000,
        -1 / 135161222676480000,
    ]
)
_D2 = np.array(
    [
        -1 / 60,
        1 / 1260,
        -1 / 60480,
        1 / 4989600,
        -1 / 622702080,
        1 / 108972864000,
        -1 / 25406244864000,
        1 / 7602818775552000,
        -1 / 2838385676206080000,
    ]
)
_CINV = np.array(
    [
        1 / 12,
        1 / 720,
        1 / 30240,
        1 / 1209600,
        1 / 47900160,
        691 / 1307674368000,
        1 / 74724249600,
        3617 / 10670622842880000,
        43867 / 5109094217170944000,
    ]
)


#: The series of each coefficient by name: ``inv`` the inverse's ``c``; ``c1, c2`` and their
#: derivatives ``d1, d2``.
_SERIES = {"inv": _CINV, "c1": _C1, "c2": _C2, "d1": _D1, "d2": _D2}
_STACKED: dict[tuple[str, ...], np.ndarray] = {}


def _series(coef: np.ndarray, a2: np.ndarray) -> np.ndarray:
    """Horner's rule in ``a2`` for the series ``coef`` (..., 9) (several at once: shape
    ``coef.shape[:-1] + a2.shape``), each term as one multiply and one add."""
    lead = coef.shape[:-1]
    c = coef.reshape(lead + (1,) * a2.ndim + coef.shape[-1:])
    out = np.empty(lead + a2.shape)
    out[...] = c[..., -1]
    for j in range(coef.shape[-1] - 2, -1, -1):
        out *= a2
        out += c[..., j]
    return out


def _coefficients(phi: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """The coefficients ``names`` (of ``inv, c1, c2, d1, d2``, in that order; ``d1`` with
    ``d2``) at ``phi`` as rows (len(names), ...): ``c`` of :math:`J_r^{-1}`, ``c1, c2`` of
    :math:`J_r` and ``d1 = c1'(a)/a``, ``d2 = c2'(a)/a``; each closed form written once, the
    angle, its sines and powers shared, the series (one Horner pass) where the angle is below
    :data:`SERIES_ANGLE`."""
    a2 = np.einsum("...i,...i->...", phi, phi)
    a = np.sqrt(a2)
    small = a < SERIES_ANGLE
    s = np.where(small, 1.0, a)
    out = np.empty((len(names),) + s.shape)
    s2 = s * s
    half = 0.5 * s
    row = iter([out[j, ...] for j in range(len(names))])  # views, also of 0-d rows
    if names[0] == "inv":
        np.subtract(1.0 / s2, 1.0 / (2.0 * s * np.tan(half)), out=next(row))
    if "c1" in names:
        one_minus_cos = 2.0 * np.sin(half) ** 2
        sin = np.sin(s)
        s3 = s2 * s
        s_minus_sin = s - sin
        np.divide(one_minus_cos, s2, out=next(row))
        np.divide(s_minus_sin, s3, out=next(row))
    if "d1" in names:
        s4 = s2 * s2
        np.subtract(sin / s3, 2.0 * one_minus_cos / s4, out=next(row))
        np.subtract(one_minus_cos / s4, 3.0 * s_minus_sin / (s4 * s), out=next(row))
    if small.any():
        if names not in _STACKED:
            _STACKED[names] = np.stack([_SERIES[name] for name in names])
        return np.where(small, _series(_STACKED[names], a2), out)  # (not copyto: 2x slower)
    return out


def _inverse_times(phi: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``J_r(phi)^-1 @ x`` from its coefficient ``c``."""
    px = _cross(phi, x)
    return x + 0.5 * px + c[..., None] * _cross(phi, px)


def jr(phi: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``J_r(phi) @ x`` for batches of 3-vectors."""
    c1, c2 = _coefficients(phi, ("c1", "c2"))
    px = _cross(phi, x)
    return x - c1[..., None] * px + c2[..., None] * _cross(phi, px)


def jr_inv(phi: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``J_r(phi)^-1 @ x`` (valid for ``|phi| < 2 pi``)."""
    return _inverse_times(phi, _coefficients(phi, ("inv",))[0], x)


def _dot_times(phi, dphi, coefficients):
    """:func:`jr_dot` without ``x`` from the coefficients ``(c1, c2, d1, d2)``."""
    _, c2, d1, d2 = coefficients
    pd = np.einsum("...i,...i->...", phi, dphi)[..., None]
    px = _cross(phi, dphi)
    ppx = _cross(phi, px)
    return (
        -(d1[..., None] * pd) * px + (d2[..., None] * pd) * ppx + c2[..., None] * _cross(dphi, px)
    )


def jr_dot(phi: np.ndarray, dphi: np.ndarray, x: np.ndarray | None = None) -> np.ndarray:
    r"""``(d/dt J_r(phi(t))) @ x`` given ``phi`` and its derivative ``dphi``; ``x`` defaults to
    ``dphi`` (the term of an acceleration), where the two terms in ``dphi x x`` are exactly 0
    and are left out (the same result to the last bit)."""
    c1, c2, d1, d2 = _coefficients(phi, ("c1", "c2", "d1", "d2"))
    if x is None:
        return _dot_times(phi, dphi, (c1, c2, d1, d2))
    pd = np.einsum("...i,...i->...", phi, dphi)[..., None]
    px = _cross(phi, x)
    ppx = _cross(phi, px)
    return (
        -(d1[..., None] * pd) * px
        - c1[..., None] * _cross(dphi, x)
        + (d2[..., None] * pd) * ppx
        + c2[..., None] * (_cross(dphi, px) + _cross(phi, _cross(dphi, x)))
    )


class FixedJacobian:
    """The right Jacobian at fixed rotation vectors ``phi`` (m, 3), its coefficients computed
    once for several products there (a construction's two :func:`jr_inv` and one
    :func:`jr_dot`): :meth:`inv` is ``jr_inv(phi, x)`` and :meth:`dot` ``jr_dot(phi, dphi)``,
    the same operations on the same values (so the same results to the last bit), with the
    angle and the series (one Horner pass for all five) shared. No validation."""

    __slots__ = ("_inverse", "_rows", "phi")

    def __init__(self, phi: np.ndarray):
        self.phi = phi
        self._inverse, *self._rows = _coefficients(phi, ("inv", "c1", "c2", "d1", "d2"))

    def inv(self, x: np.ndarray) -> np.ndarray:
        """``J_r(phi)^-1 @ x``."""
        return _inverse_times(self.phi, self._inverse, x)

    def dot(self, dphi: np.ndarray) -> np.ndarray:
        """``(d/dt J_r(phi(t))) @ dphi`` (:func:`jr_dot` without ``x``)."""
        return _dot_times(self.phi, dphi, self._rows)


def body_rates(phi: np.ndarray, dphi: np.ndarray, ddphi: np.ndarray | None = None):
    """Body angular velocity ``J_r(phi) dphi`` and, with ``ddphi``, acceleration
    ``J_r(phi) ddphi + Jdot_r dphi`` of ``Q exp(phi/2)``."""
    if ddphi is None:
        return jr(phi, dphi), None
    # jr(phi, dphi), jr(phi, ddphi) + jr_dot(phi, dphi) with the coefficients and the cross
    # products they share computed once (the same operations on the same values)
    c1, c2, d1, d2 = _coefficients(phi, ("c1", "c2", "d1", "d2"))[..., None]
    px = _cross(phi, dphi)
    ppx = _cross(phi, px)
    w = dphi - c1 * px + c2 * ppx
    pd = np.einsum("...i,...i->...", phi, dphi)[..., None]
    jdot = -(d1 * pd) * px + (d2 * pd) * ppx + c2 * _cross(dphi, px)
    pa = _cross(phi, ddphi)
    return w, (ddphi - c1 * pa + c2 * _cross(phi, pa)) + jdot


def rotvec_to_quaternion(phi: np.ndarray) -> np.ndarray:
    """``exp(phi/2)`` as ``(w, x, y, z)``: the rotation by ``|phi|`` about ``phi/|phi|``."""
    half = 0.5 * np.sqrt(np.einsum("...i,...i->...", phi, phi))
    out = np.empty(phi.shape[:-1] + (4,))
    out[..., 0] = np.cos(half)
    # sin(half) / (2 half), with its limit 1/2 at 0
    scale = np.sin(half)
    scale /= np.where(half > 0, 2.0 * half, 2.0)
    scale[half == 0] = 0.5
    out[..., 1:] = scale[..., None] * phi
    return out


def quaternion_to_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vector ``2 log(q)`` of unit ``q``: angle ``2 atan2(|v|, w)`` in [0, 2 pi]."""
    return 2.0 * _log_vec(q)
