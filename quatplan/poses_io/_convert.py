"""Key quaternions from rows of a pose format's columns (vectorised; rows are (n, k) arrays in a
format's documented column order), and from scipy's rotations."""

from __future__ import annotations

from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from scipy.spatial.transform import Rotation

import math

import numpy as np

from ..validation import (
    UNIT_NORM_TOL,
    ZERO_NORM_TOL,
    as_float_array,
    check_bool,
    off_unit_norm,
    scaled_rows,
    zero_norm,
)
from ._formats import _EULER, _check_format_name
from ._refusals import _RowError


def _quaternions(q, normalize):
    """Unit quaternions from rows (n, 4) that must be unit (unless ``normalize``) and not zero,
    by :mod:`quatplan.validation`'s rules; a refusal names its row."""
    scaled, m, s = scaled_rows(q)
    with np.errstate(over="ignore"):
        n = m * s  # inf only beyond 1.8e308: still not 1
    zero = zero_norm(n)
    if zero.any():
        i = int(np.argmax(zero))
        raise _RowError(
            i,
            "zero quaternion (0, 0, 0, 0): it has no rotation (an orientation "
            "never set, such as ROS's default message?)"
            if m[i] == 0
            else f"zero quaternion: its norm {n[i]:.3g} is below {ZERO_NORM_TOL:g}",
        )
    off = off_unit_norm(n)
    if off.any() and not normalize:
        i = int(np.argmax(off))
        shown = f"{n[i]:.7g}" if math.isfinite(n[i]) else "over 1.8e308"
        raise _RowError(
            i,
            f"quaternion norm {shown}, not 1 (tolerance {UNIT_NORM_TOL:g}); "
            "pass --normalize (normalize=True) to accept values rounded in print",
        )
    return scaled / s[:, None]


def _unit_axes(axis):
    """Unit axes from rows (n, 3), none of them zero; a refusal names its row."""
    scaled, m, s = scaled_rows(axis)
    with np.errstate(over="ignore"):
        n = m * s
    zero = zero_norm(n)
    if zero.any():
        i = int(np.argmax(zero))
        raise _RowError(i, "zero rotation axis; an axis needs a direction")
    return scaled / s[:, None]


def _rotvecs_reduced(v):
    """Rotation vectors with the same rotation and angle in [0, 4 pi): no overflow in scipy."""
    scaled, m, s = scaled_rows(v)
    with np.errstate(over="ignore"):
        angle = m * s
    bad = ~np.isfinite(angle)
    if bad.any():
        raise _RowError(
            int(np.argmax(bad)),
            "the rotation vector is too long: its length overflows (over 1.8e308)",
        )
    unit = scaled / np.where(s > 0, s, 1.0)[:, None]
    return unit * np.fmod(angle, 4 * np.pi)[:, None]


def _convert(name, values, normalize):
    """Unit quaternions (n, 4) from the rows (n, k) of format ``name``; raises _RowError."""
    from scipy.spatial.transform import Rotation

    if name in ("quaternion", "abb"):
        return _quaternions(values, normalize)
    if name == "axis-angle":
        axes = _unit_axes(values[:, :3])
        angles = np.radians(np.fmod(values[:, 3], 720.0))
        rot = Rotation.from_rotvec(axes * angles[:, None])
    elif name == "rotvec":
        rot = Rotation.from_rotvec(_rotvecs_reduced(values))
    else:
        seq, degrees = _EULER[name]
        rot = Rotation.from_euler(seq, values, degrees=degrees)
    return np.asarray(rot.as_quat(scalar_first=True), dtype=np.float64).reshape(-1, 4)


def _convert_checked(name, values, normalize):
    """:func:`_convert` that turns any numpy/scipy failure into a _RowError of its row."""
    if len(values) == 0:
        return np.zeros((0, 4))
    try:
        with np.errstate(all="ignore"):
            keys = _convert(name, values, normalize)
    except _RowError:
        raise
    except Exception as exc:  # noqa: BLE001 - any library failure must name its row
        for i in range(len(values)):  # slow path, only after a failure: find the row
            try:
                with np.errstate(all="ignore"):
                    _convert(name, values[i : i + 1], normalize)
            except _RowError as row:
                raise _RowError(i, row.reason) from None
            except Exception as one:  # noqa: BLE001
                raise _RowError(i, f"cannot convert the {name} values: {one}") from None
        raise _RowError(0, f"cannot convert the {name} values: {exc}") from None
    n = np.linalg.norm(keys, axis=-1)
    bad = ~(np.isfinite(keys).all(axis=-1) & (np.abs(n - 1.0) <= 1e-9))
    if bad.any():
        raise _RowError(
            int(np.argmax(bad)),
            f"the {name} values do not give a rotation (the conversion is not a unit quaternion)",
        )
    return keys


def keys_from_format(values: ArrayLike, format: str, normalize: bool = False) -> np.ndarray:
    """Unit quaternions from rows of a pose format's columns (the Euler helper).

    Parameters
    ----------
    values : array-like, shape (..., k)
        The format's columns in its documented order (see :data:`POSE_FORMATS` and the module
        docstring), in its units: ``(w, x, y, z)`` for ``"quaternion"``, ``(q1, q2, q3, q4)``
        for ``"abb"``, ``(axis_x, axis_y, axis_z, angle_deg)`` for ``"axis-angle"``,
        ``(rx, ry, rz)`` radians for ``"rotvec"``, ``(a, b, c)`` degrees for ``"kuka"``,
        ``(w, p, r)`` degrees for ``"fanuc"``, ``(rx, ry, rz)`` degrees for ``"staubli"``,
        ``(roll, pitch, yaw)`` radians for ``"rpy"``.
    format : str
        A key of :data:`POSE_FORMATS`.
    normalize : bool
        For ``"quaternion"`` and ``"abb"``: accept quaternions off unit norm by more than
        :data:`quatplan.UNIT_NORM_TOL` and normalise them. No effect on the other formats.

    Returns
    -------
    keys : ndarray, shape (..., 4)
        Unit quaternions ``(w, x, y, z)``. The sign is the input's for the quaternion formats
        and scipy's otherwise (``q`` and ``-q`` are the same rotation).

    Raises
    ------
    ValueError
        Naming ``values`` and the index of the row: an unknown format, a wrong last axis, NaN
        or inf, a zero axis, a zero or (without ``normalize``) non-unit quaternion.

    Examples
    --------
    >>> keys_from_format([[90, 0, 0]], "kuka").round(4)          # A = 90 deg: about z
    array([[0.7071, 0.    , 0.    , 0.7071]])
    >>> keys_from_format([0, 0, 3.141592653589793], "rotvec").round(4)
    array([0., 0., 0., 1.])
    """
    spec = _check_format_name(format)
    check_bool(normalize, "normalize")
    arr = as_float_array(values, "values", last=len(spec.columns))
    flat = arr.reshape(-1, len(spec.columns))
    try:
        keys = _convert_checked(spec.name, flat, bool(normalize))
    except _RowError as exc:
        where = (
            ""
            if arr.ndim == 1
            else "["
            + ", ".join(str(int(i)) for i in np.unravel_index(exc.index, arr.shape[:-1]))
            + "]"
        )
        raise ValueError(
            f"values{where} ({spec.name}: {','.join(spec.columns)}): {exc.reason}"
        ) from None
    return keys.reshape(arr.shape[:-1] + (4,))


def from_scipy(rotation: Rotation) -> np.ndarray:
    """Quaternions ``(w, x, y, z)`` of a :class:`scipy.spatial.transform.Rotation`.

    Parameters
    ----------
    rotation : scipy.spatial.transform.Rotation
        One rotation or a batch.

    Returns
    -------
    q : ndarray, shape (4,) or rotation.shape + (4,)
        Scalar-first unit quaternions, with scipy's sign (not made canonical).

    Raises
    ------
    ValueError
        If ``rotation`` is not a scipy ``Rotation``.

    Examples
    --------
    >>> from scipy.spatial.transform import Rotation
    >>> from_scipy(Rotation.from_euler("z", 90, degrees=True)).round(4)
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    from scipy.spatial.transform import Rotation

    if not isinstance(rotation, Rotation):
        raise ValueError(
            "Expected rotation to be a scipy.spatial.transform.Rotation, got "
            f"{type(rotation).__name__}"
        )
    return np.array(rotation.as_quat(scalar_first=True), dtype=np.float64)
