"""Rows of a pose format's columns from key quaternions (the samples written back in the file's
own format), and scipy's rotations from them."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

from ..validation import check_quaternion
from ._formats import _EULER, _check_format_name

#: The Euler formats as extrinsic Tait-Bryan axes (0 = x) and whether their angles are in the
#: reverse order: intrinsic "ZYX" (A, B, C) is extrinsic x-y-z with (C, B, A).
_TAIT_BRYAN = {"ZYX": ((0, 1, 2), True), "xyz": ((0, 1, 2), False), "XYZ": ((2, 1, 0), True)}


def _tait_bryan(q, seq):
    """Angles (n, 3), radians, of unit quaternions (n, 4) ``(w, x, y, z)`` for a scipy Euler
    sequence of :data:`_TAIT_BRYAN`: scipy's half-sum / half-difference formula with no
    gimbal-lock case, so near the lock the ill-determined combination of the outer angles
    (error about eps over the distance to the lock) moves the rotation only by rounding."""
    (i, j, k), reverse = _TAIT_BRYAN[seq]
    v = q[:, 1:]
    sign = (i - j) * (j - k) * (k - i) // 2
    a = q[:, 0] - v[:, j]
    b = v[:, i] + sign * v[:, k]
    c = v[:, j] + q[:, 0]
    d = sign * v[:, k] - v[:, i]
    middle = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b)) - np.pi / 2
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    out = np.column_stack([half_sum - half_diff, middle, sign * (half_sum + half_diff)])
    out[:, [0, 2]] = (out[:, [0, 2]] + np.pi) % (2 * np.pi) - np.pi
    return out[:, ::-1] if reverse else out


def format_from_keys(q: ArrayLike, format: str) -> np.ndarray:
    """Rows of a pose format's columns from unit quaternions: the inverse of
    :func:`keys_from_format`.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Unit quaternions ``(w, x, y, z)``.
    format : str
        A key of :data:`POSE_FORMATS`.

    Returns
    -------
    values : ndarray, shape (..., k)
        The format's columns in its documented order and units (degrees or radians as the
        format defines them). ``"quaternion"`` and ``"abb"``: ``q`` itself (renormalised),
        its sign kept (a motion's samples stay continuous). ``"rotvec"``: scipy's rotation
        vector, angle in [0, pi]. ``"axis-angle"``: its unit axis and angle in degrees,
        [0, 180]; the identity gets the axis (1, 0, 0) (the reader needs an axis). Euler
        formats: scipy's canonical
        range, the first and last angle in [-180, 180) (radians for ``"rpy"``: [-pi, pi)), the
        middle one in [-90, 90], by scipy's quaternion formula (Bernardes and Viollet 2022)
        but without its gimbal-lock threshold: scipy's ``as_euler`` sets the last angle to 0
        within 1e-7 rad of the lock (middle angle +-90 deg) and so misses the rotation by up
        to about 1e-7 rad there; here every rotation is kept to rounding. At the lock itself
        the turn about the common axis is split between the first and last angle as the
        formula gives (any split is the same rotation).

    Raises
    ------
    ValueError
        Naming ``q``: an unknown format, a wrong last axis, NaN or inf, zero or not unit norm.

    Examples
    --------
    >>> format_from_keys([0.7071067811865476, 0, 0, 0.7071067811865476], "kuka").round(9)
    array([90.,  0.,  0.])
    >>> format_from_keys([1.0, 0, 0, 0], "axis-angle")
    array([1., 0., 0., 0.])
    """
    from scipy.spatial.transform import Rotation

    spec = _check_format_name(format)
    arr = check_quaternion(q, "q")
    flat = arr.reshape(-1, 4)
    if spec.name in ("quaternion", "abb"):
        out = flat.copy()
    else:
        rot = Rotation.from_quat(flat, scalar_first=True)
        if spec.name in ("rotvec", "axis-angle"):
            out = rot.as_rotvec()
            if spec.name == "axis-angle":
                angle = np.linalg.norm(out, axis=-1)
                axis = np.where(
                    angle[:, None] > 0,
                    out / np.where(angle > 0, angle, 1.0)[:, None],
                    np.array([1.0, 0.0, 0.0]),
                )
                # degrees(pi) is 180.00000000000003: kept within [0, 180]
                out = np.column_stack([axis, np.minimum(np.degrees(angle), 180.0)])
        else:
            seq, degrees = _EULER[spec.name]
            out = _tait_bryan(flat, seq)
            if degrees:
                out = np.degrees(out)
    return np.asarray(out, dtype=np.float64).reshape(arr.shape[:-1] + (len(spec.columns),))


def to_scipy(q: ArrayLike, normalize: bool = False) -> Rotation:
    """A :class:`scipy.spatial.transform.Rotation` from quaternions ``(w, x, y, z)``.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Scalar-first unit quaternions (quatplan's convention; scipy's default is scalar-last).
    normalize : bool
        Accept and normalise quaternions off unit norm by more than
        :data:`quatplan.UNIT_NORM_TOL`.

    Returns
    -------
    rotation : scipy.spatial.transform.Rotation
        One rotation for shape (4,), a batch of shape ``q.shape[:-1]`` otherwise.

    Raises
    ------
    ValueError
        Naming ``q`` and the index: wrong shape, NaN or inf, zero, or not unit norm.

    Examples
    --------
    >>> to_scipy([0.7071067811865476, 0, 0, 0.7071067811865476]).as_rotvec().round(4)
    array([0.    , 0.    , 1.5708])
    """
    from scipy.spatial.transform import Rotation

    arr = check_quaternion(q, "q", normalize=normalize)
    return Rotation.from_quat(arr, scalar_first=True)
