r"""Constructed motions where the Hopf picture of the paper misleads.

The Hopf map (eq. 10) shows the body y-axis only (see :func:`quatplan.hopf`): it forgets the
rotation about that axis and the sign of ``q``. Each function here builds a motion that exploits
one of these blind spots; notebook 06 draws them and ``tests/test_counterexamples.py`` asserts
what the notebook claims.
"""

from __future__ import annotations

import numpy as np

from .._algebra import _exp_vec, _multiply, from_axis_angle
from ..validation import as_float_array, check_quaternion

_EY = np.array([0.0, 1.0, 0.0])


def fibre_motion(q0, angles) -> np.ndarray:
    r"""(a) Keys that differ only by rotations about the body y-axis:
    :math:`Q_k = q_0 \otimes R_y(\varphi_k)`. Every curve through them stays on one Hopf fibre,
    so the whole motion maps to a single point on the sphere.

    Parameters
    ----------
    q0 : array-like, shape (4,)
    angles : array-like, shape (n,)
        Rotation angles about the body y-axis, radians.

    Returns
    -------
    keys : ndarray, shape (n, 4)
    """
    q0 = check_quaternion(q0, "q0")
    angles = as_float_array(angles, "angles")
    return _multiply(q0, from_axis_angle(_EY, angles))


def hidden_kink(q_knot, omega_in, extra_about_y: float) -> np.ndarray:
    r"""(b) Three keys whose SLERP path kinks at the middle key without the Hopf image noticing.

    The first segment arrives at ``q_knot`` with body angular velocity ``omega_in`` (rad per
    unit of ``u``); the second leaves with ``omega_in + extra_about_y * e_y``. The jump lies
    along the body y-axis, which the Hopf map forgets: the image's tangent (and its speed) is
    the same on both sides, while the angular velocity jumps by ``|extra_about_y|``.

    Returns
    -------
    keys : ndarray, shape (3, 4)
    """
    qk = check_quaternion(q_knot, "q_knot")
    w_in = as_float_array(omega_in, "omega_in", last=3)
    w_out = w_in + float(extra_about_y) * _EY
    # SLERP from Q1 to Q2 has body rate 2 ln(Q1^-1 Q2): choose Q1 = Q2 exp(-w_in / 2).
    return np.stack(
        [_multiply(qk, _exp_vec(-0.5 * w_in)), qk, _multiply(qk, _exp_vec(0.5 * w_out))]
    )


def folding_motion(u, beta: float = 0.8, spin: float = 1.5):
    r"""(c) A smooth motion whose Hopf image folds back on itself (a false alarm).

    :math:`q(u) = R_x(\beta u^2) \otimes R_y(s\,u)` for ``u`` in ``[-1, 1]``: the body y-axis
    swings out along a great circle and back (a cusp at ``u = 0``), while the body spins about
    its own y-axis at the constant rate ``s``. The motion is analytic; its body angular velocity
    is :math:`R_y(s u)^T (2 \beta u\, e_x) + s\, e_y`, never slower than ``|s|``.

    Returns
    -------
    q : ndarray, shape u.shape + (4,)
    omega_body : ndarray, shape u.shape + (3,)
        Closed form, rad per unit of ``u``.
    """
    u = as_float_array(u, "u")
    q = _multiply(from_axis_angle([1.0, 0.0, 0.0], beta * u**2), from_axis_angle(_EY, spin * u))
    c, s = np.cos(spin * u), np.sin(spin * u)
    rate = 2.0 * beta * u
    # R_y(a)^T e_x = (cos a, 0, sin a)
    omega = np.stack((rate * c, np.full_like(u, spin), rate * s), axis=-1)
    return q, omega


def short_and_long_way(q0, q1, t):
    r"""(d) The two great arcs between the same two poses: ``q0 -> q1`` the short way and
    ``q0 -> -q1`` the long way (``q1`` and ``-q1`` are one pose). Both end at the same rotation.

    Returns
    -------
    short, long : ndarray, shape t.shape + (4,)
    """
    from .._slerp import slerp

    q0 = check_quaternion(q0, "q0")
    q1 = check_quaternion(q1, "q1")
    if q0 @ q1 < 0:
        q1 = -q1
    return slerp(q0, q1, t), slerp(q0, -q1, t, shortest_path=False)


def speed_jump(axis, angles) -> np.ndarray:
    r"""(e) Keys about one fixed axis with unequal steps: the SLERP path never changes direction,
    only speed, so no picture of it has a corner while its angular velocity jumps.

    Returns
    -------
    keys : ndarray, shape (len(angles), 4)
    """
    return from_axis_angle(axis, as_float_array(angles, "angles"))
