r"""The Hopf map (paper eq. 10) and the construction curve (eqs. 11-13).

Reading of eq. (10). The printed equation mixes 0-based and 1-based subscripts (it names both
``q0`` and ``q4``). With ``q = (w, x, y, z)`` (the paper's ``q0`` is ``w``), the reading that
reproduces every Hopf point of the paper's Table 1 is

.. math::
    X = 2(wx + yz), \quad Y = 2(wz - xy), \quad Z = w^2 - x^2 + y^2 - z^2 .

It is the map :math:`q \mapsto M\, R(q)\, e_y`: the image of the body y-axis, with the fixed
relabelling :math:`(X, Y, Z) = (v_z, -v_x, v_y)` of its components. ``M`` has det -1, but
:math:`M R(q) e_y = P\, R(q)(-e_y)` with the proper rotation ``P = -M``: the picture is the trace
of the body's -y axis in a rotated frame, not a mirror image. It forgets the rotation about the
body y-axis: its fibre through ``q`` is
:math:`\{ q \otimes (\cos\tfrac{\varphi}{2}, 0, \sin\tfrac{\varphi}{2}, 0) \}`, a great circle of
:math:`S^3` that contains both ``q`` and ``-q``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ._curve import Curve

from ._algebra import _conjugate, _multiply
from ._curve import as_curve
from ._geometry import axis_velocities
from .validation import as_float_array, check_quaternion


def _hopf(q: np.ndarray) -> np.ndarray:
    """Eq. (10) as read above, for (..., 4) arrays. No validation."""
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        (2.0 * (w * x + y * z), 2.0 * (w * z - x * y), w * w - x * x + y * y - z * z), axis=-1
    )


def _relabel(v: np.ndarray) -> np.ndarray:
    """The fixed relabelling ``(v_z, -v_x, v_y)`` that takes the body y-axis ``R(q) e_y`` (or
    a velocity of it) to the Hopf image of eq. (10). No validation."""
    return np.stack((v[..., 2], -v[..., 0], v[..., 1]), axis=-1)


def hopf(q: ArrayLike, normalize: bool = False) -> np.ndarray:
    r"""Hopf map :math:`S^3 \to S^2` of unit quaternions (paper eq. 10).

    .. math::
        X = 2(wx + yz), \quad Y = 2(wz - xy), \quad Z = w^2 - x^2 + y^2 - z^2

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Unit quaternions ``(w, x, y, z)``; the paper's ``(q0, q1, q2, q3)``.
    normalize : bool, default False
        Normalise ``q`` first instead of requiring unit norm.

    Returns
    -------
    p : ndarray, shape (..., 3)
        Points ``(X, Y, Z)`` on the unit sphere.

    Notes
    -----
    The printed eq. (10) reads ``X = 2(q0 q1 + q3 q4)``, ``Y = 2(q0 q4 - q2 q3)``,
    ``Z = q0^2 - q1^2 + q3^2 - q4^2``: its subscripts slip between 0-based and 1-based. The
    reading above (``q0 = w``, then ``q3 q4 -> y z``, ``q0 q4 -> w z``, ``q2 q3 -> x y``) is the
    one that reproduces the paper's Table 1 to its 3 printed decimals.

    The map equals the body y-axis :math:`v = R(q) e_y` relabelled as ``(v_z, -v_x, v_y)``. It
    is invariant under ``q -> -q`` and along the fibre
    ``q -> q * (cos(phi/2), 0, sin(phi/2), 0)`` (a rotation about the body y-axis), so a motion
    about that axis is invisible in the picture (see :func:`hopf_fibre`).

    Examples
    --------
    >>> import quatplan as qp
    >>> qp.hopf(qp.from_axis_angle([1, 0, 0], 45, degrees=True)).round(3)
    array([0.707, 0.   , 0.707])
    """
    return _hopf(check_quaternion(q, "q", normalize=normalize))


def hopf_fibre(q: ArrayLike, phi: ArrayLike) -> np.ndarray:
    r"""Points of the Hopf fibre through ``q``: :math:`q \otimes (\cos\frac\varphi2, 0,
    \sin\frac\varphi2, 0)`.

    Every point of the fibre has the same image under :func:`hopf`; ``phi = 2 pi`` gives ``-q``.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Unit quaternions.
    phi : float or array-like
        Fibre angle(s) in radians (the rotation angle about the body y-axis), broadcast against
        the leading axes of ``q``.

    Returns
    -------
    fibre : ndarray, shape broadcast(q.shape[:-1], phi.shape) + (4,)
    """
    q = check_quaternion(q, "q")
    phi = as_float_array(phi, "phi")
    r = np.zeros(phi.shape + (4,))
    r[..., 0] = np.cos(0.5 * phi)
    r[..., 2] = np.sin(0.5 * phi)
    return _multiply(q, r)


def construction_curve(p0: ArrayLike, p: ArrayLike, s0: ArrayLike) -> np.ndarray:
    r"""The construction curve of the paper's eq. (12): :math:`s = P_0^{-1} P(t)\, s_0`.

    Parameters
    ----------
    p0 : array-like, shape (..., 4)
        Initial pose ``P0 = (a0, a1, a2, a3)``, a unit quaternion.
    p : array-like, shape (..., 4)
        Interpolated poses ``P(t) = (b0, b1, b2, b3)``, unit quaternions.
    s0 : array-like, shape (..., 3) or (..., 4)
        Initial point ``(c1, c2, c3)`` of the curve, or the pure quaternion ``(0, c1, c2, c3)``.

    Returns
    -------
    s : ndarray, shape (..., 4)
        ``(W, X, Y, Z)`` of eq. (13). ``W = -(vector part of P0^-1 P) . s0``, so the curve is a
        3-D vector (``W = 0``) only where ``s0`` is orthogonal to the rotation axis of
        ``Q(t) = P0^-1 P(t)``, as the paper states.

    Notes
    -----
    ``s`` is a left product, not a rotation ``Q s0 Q*`` of ``s0``: with ``W != 0`` it leaves the
    3-space of pure quaternions.
    """
    p0 = check_quaternion(p0, "p0")
    p = check_quaternion(p, "p")
    s0 = as_float_array(s0, "s0")
    if s0.ndim < 1 or s0.shape[-1] not in (3, 4):
        raise ValueError(f"Expected s0 with shape (..., 3) or (..., 4), got shape {s0.shape}")
    if s0.shape[-1] == 4:
        if np.any(np.abs(s0[..., 0]) > 1e-12):
            raise ValueError("s0 given as a quaternion must be pure: (0, c1, c2, c3)")
        s0 = s0[..., 1:]
    s0q = np.concatenate((np.zeros(s0.shape[:-1] + (1,)), s0), axis=-1)
    return _multiply(_multiply(_conjugate(p0), p), s0q)


def hopf_curve(
    keys: ArrayLike | Curve,
    u: ArrayLike,
    method: str | None = None,
    *,
    times: ArrayLike | None = None,
    **options,
) -> np.ndarray:
    """Hopf image (eq. 10) of a planned curve: ``hopf(Curve(keys, method, ...)(u))``.

    ``keys`` may be a :class:`quatplan.Curve`; other arguments as in
    :func:`quatplan.interpolate`.
    """
    return _hopf(as_curve(keys, method, times, **options)(u))


def hopf_velocity(
    keys: ArrayLike | Curve,
    u: ArrayLike,
    method: str | None = None,
    side: str = "right",
    *,
    times: ArrayLike | None = None,
    **options,
) -> np.ndarray:
    r"""Velocity :math:`dp/du` of the Hopf image :math:`p(u) = \mathrm{hopf}(q(u))`.

    With :math:`v = R(q)\,e_y` (the body y-axis) and the relabelling of :func:`hopf`,
    :math:`dp/du` is the relabelled :math:`\omega_\mathrm{world} \times v`. It vanishes when the
    motion is a rotation about the body y-axis (along the Hopf fibre).

    Parameters
    ----------
    keys, u, method, side, times, **options
        As in :func:`quatplan.angular_velocity` (``side`` picks the one-sided value at knots).

    Returns
    -------
    dp : ndarray, shape u.shape + (3,)
    """
    return _relabel(axis_velocities(keys, u, method, side, times=times, **options)[..., 1, :])
