r"""Geometry of a motion: the traces of the three body axes, their tangents, turning angles.

A jump :math:`\Delta\omega` of angular velocity turns the trace of every body axis that is not
parallel to :math:`\Delta\omega`, so at least two of the three traces show a kink that changes
the direction of the motion; the three traces together determine the rotation (up to the sign
of ``q``), unlike the Hopf image, which follows one axis only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ._curve import Curve

from ._algebra import _cross, _rotate
from ._curve import as_curve
from .validation import as_float_array, check_quaternion


def vector_angle(a: np.ndarray, b: np.ndarray, scale=None) -> np.ndarray:
    """Angle between vectors, ``atan2(|a x b|, a . b)`` (accurate near 0 and pi); NaN where
    either is (numerically) zero: at most 1e-12 of ``scale`` (default the larger of the two).
    No validation."""
    na = np.linalg.norm(a, axis=-1)
    nb = np.linalg.norm(b, axis=-1)
    big = np.maximum(na, nb) if scale is None else np.asarray(scale, dtype=float)
    ok = (na > 1e-12 * big) & (nb > 1e-12 * big)
    ang = np.arctan2(np.linalg.norm(_cross(a, b), axis=-1), np.einsum("...i,...i->...", a, b))
    return np.where(ok, ang, np.nan)


def body_axes(q: ArrayLike) -> np.ndarray:
    """The three body axes of unit quaternions in the fixed frame: shape (..., 3, 3), axis
    ``j`` (x, y, z) in ``[..., j, :]``. Unlike the Hopf image, the three traces together
    determine the rotation (up to the sign of ``q``)."""
    q = check_quaternion(q, "q")
    return _rotate(q[..., None, :], np.eye(3))


def axis_velocities(
    keys: ArrayLike | Curve,
    u: ArrayLike,
    method: str | None = None,
    side: str = "right",
    *,
    times: ArrayLike | None = None,
    **options,
) -> np.ndarray:
    r"""Velocities of the traces of the three body axes, :math:`\omega_w \times R(q) e_j`.

    Parameters
    ----------
    keys, u, method, side, times, **options
        As in :func:`quatplan.angular_velocity` (``keys`` may be a :class:`quatplan.Curve`).

    Returns
    -------
    ndarray, shape u.shape + (3, 3)
        Axis ``j`` in ``[..., j, :]``.
    """
    curve = as_curve(keys, method, times, **options)
    u = curve.check_parameter(u)
    omega = curve(u, 1, "world", side)
    axes = _rotate(curve(u, 0, side=side)[..., None, :], np.eye(3))
    return _cross(omega[..., None, :], axes)


def axis_tangent_angles(
    keys: ArrayLike | Curve, method: str | None = None, *, times: ArrayLike | None = None, **options
) -> np.ndarray:
    r"""Angle (radians) between the incoming and outgoing tangents of each body-axis trace at
    each interior knot: shape (n - 2, 3); NaN where a trace is stationary on one side.

    A jump of speed alone (same direction) turns none of the traces.
    """
    curve = as_curve(keys, method, times, **options)
    n = curve.n_keys
    left, right = np.arange(n - 2), np.arange(1, n - 1)
    ones, zeros = np.ones(n - 2), np.zeros(n - 2)
    wl = curve.on_segments(left, ones, 1, "world")
    wr = curve.on_segments(right, zeros, 1, "world")
    vl = _cross(wl[:, None, :], _rotate(curve.on_segments(left, ones, 0)[:, None, :], np.eye(3)))
    vr = _cross(wr[:, None, :], _rotate(curve.on_segments(right, zeros, 0)[:, None, :], np.eye(3)))
    scale = np.maximum(np.linalg.norm(wl, axis=-1), np.linalg.norm(wr, axis=-1))[:, None]
    return vector_angle(vl, vr, scale)


def turning_angle(before: ArrayLike, at: ArrayLike, after: ArrayLike) -> np.ndarray:
    """Turning angle (radians) of a sampled curve at a point: the angle between the chords
    ``at - before`` and ``after - at``. 0 for a straight continuation, pi for a fold back."""
    b = as_float_array(before, "before", last=3)
    a = as_float_array(at, "at", last=3)
    f = as_float_array(after, "after", last=3)
    return vector_angle(a - b, f - a)
