"""Quaternion algebra of the paper's eqs. (1)-(7), batched over leading axes.

Conventions: scalar-first ``(w, x, y, z)``, float64 arrays of shape ``(..., 4)``, Hamilton
product (``i*j = k``). Functions whose name starts with ``_`` skip input validation.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .validation import (
    ZERO_NORM_TOL,
    as_float_array,
    check_keys,
    check_quaternion,
    first_bad_index,
    row_norm,
    safe_norm,
    unit_rows,
)

_CONJ = np.array([1.0, -1.0, -1.0, -1.0])

#: Consecutive keys closer than this rotation angle (rad) are a hold: the same pose, as a robot
#: exports it. 0.001 deg (1.75e-5 rad): above the rounding of every export quatplan reads (KUKA
#: and Staubli angles to 1e-4 deg, Fanuc's to 1e-3 deg, ABB quaternions to 1e-6, so at most
#: about 1e-5 rad), and far below any pose a program means to reach.
HOLD_TOL = float(np.radians(1e-3))


# --------------------------------------------------------------------------------------------
# Unchecked kernels (callers guarantee shapes, finiteness and, where needed, unit norm).
# --------------------------------------------------------------------------------------------

# The Hamilton product's 16 terms in the order of the expanded sums of :func:`_multiply`: row
# ``r`` of each is ``p[_P[r, j]] * q[_Q[r, j]] * _S[r, j]`` for ``j = 0 .. 3``.
_P = np.tile(np.arange(4), 4)
_Q = np.array([0, 1, 2, 3, 1, 0, 3, 2, 2, 3, 0, 1, 3, 2, 1, 0])
_S = np.array([1, -1, -1, -1, 1, 1, 1, -1, 1, -1, 1, 1, 1, 1, -1, 1], dtype=float)
#: Up to this many components in ``p`` and ``q`` together, :func:`_multiply` gathers the 16
#: terms in two indexing calls (the construction of a curve: 2.5x faster at 50 keys); beyond,
#: component by component (the evaluation's blocks: gathering is 10x slower there).
_GATHER_MAX = 4096


def _multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product of broadcastable ``(..., 4)`` arrays; no validation.

    Both ways of computing it add the same products in the same order (a negated product
    added is the product subtracted, exactly), so they agree to the last bit."""
    if p.size + q.size <= _GATHER_MAX:
        t = p[..., _P] * (q[..., _Q] * _S)
        t = t.reshape(t.shape[:-1] + (4, 4))
        # C order, as np.stack gives it (the gathered terms come out in Fortran order, and a
        # reduction over the last axis of the product would round differently)
        out = np.add(t[..., 0], t[..., 1], order="C")
        out += t[..., 2]
        out += t[..., 3]
        return out
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        (
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ),
        axis=-1,
    )


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of broadcastable (..., 3) arrays, component by component (without
    ``np.cross``'s checks and axis handling). No validation."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(a.shape if a.shape == b.shape else np.broadcast_shapes(a.shape, b.shape))
    np.subtract(a1 * b2, a2 * b1, out=out[..., 0])
    np.subtract(a2 * b0, a0 * b2, out=out[..., 1])
    np.subtract(a0 * b1, a1 * b0, out=out[..., 2])
    return out


def _conjugate(q: np.ndarray) -> np.ndarray:
    return q * _CONJ


def _log_vec(q: np.ndarray) -> np.ndarray:
    """Vector part of log(q) for unit ``q``: ``theta * n`` with ``q = (cos theta, sin theta n)``.

    ``theta = atan2(|v|, w)`` is accurate for all angles, and ``theta / |v|`` is replaced by its
    series ``1 + |v|^2 / 6`` for tiny ``|v|``, so identical quaternions give 0, not 0/0.
    No validation.
    """
    v = q[..., 1:]
    s = row_norm(v)
    theta = np.arctan2(s, q[..., 0])
    # The series of theta/|v| holds near the identity (w > 0). Near q = -1 (w < 0, |v| -> 0)
    # theta/|v| is large but exact; at |v| = 0 there the axis is undefined: callers keep
    # w >= 0 (hemisphere-consistent keys) and the public log() refuses that case.
    near = s < 1e-8
    if not near.any():  # neither case below: the same factor, theta / |v|
        return (theta / s)[..., None] * v
    small = near & (q[..., 0] > 0)
    tiny = s < 1e-300
    factor = np.where(small, 1.0 + s * s / 6.0, theta / np.where(small | tiny, 1.0, s))
    return factor[..., None] * v


def _exp_vec(v: np.ndarray) -> np.ndarray:
    """exp of the pure quaternion ``(0, v)``: ``(cos|v|, sin|v| v/|v|)``, stable at ``v = 0``.

    No validation.
    """
    a = np.linalg.norm(v, axis=-1)
    # sin(a)/a with numpy's normalised sinc, exact at 0.
    sinc = np.sinc(a / np.pi)
    return np.concatenate((np.cos(a)[..., None], sinc[..., None] * v), axis=-1)


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate 3-vectors ``v`` by unit quaternions ``q``: ``q (0, v) q*``. No validation.

    Uses the expanded form ``v + 2 w (u x v) + 2 u x (u x v)`` with ``u`` the vector part.
    """
    w = q[..., :1]
    u = q[..., 1:]
    t = _cross(u, v)
    t *= 2.0
    out = _cross(u, t)
    out += v
    out += w * t
    return out


def _rotation_angle(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rotation angle (radians, in [0, pi]) of ``p^-1 q`` for unit ``p``, ``q``, sign-blind and
    accurate near 0 and pi: ``4 atan2(|p - s q|, |p + s q|)`` with ``s`` the sign of ``p . q``.
    No validation."""
    s = np.where(np.einsum("...i,...i->...", p, q) < 0, -1.0, 1.0)[..., None]
    d = p - s * q
    e = p + s * q
    return 4.0 * np.arctan2(
        np.sqrt(np.einsum("...i,...i->...", d, d)), np.sqrt(np.einsum("...i,...i->...", e, e))
    )


def _canonical_sign(q: np.ndarray) -> np.ndarray:
    """+1 or -1 per quaternion: the sign that makes ``w > 0``, or, where ``w == 0`` exactly (a
    half turn), the first non-zero vector component positive. ``s * q`` is then the same for
    ``q`` and ``-q``. No validation."""
    lead = q[..., 0]
    for j in (1, 2, 3):
        lead = np.where(lead == 0, q[..., j], lead)
    return np.where(lead < 0, -1.0, 1.0)


def _is_minus_one(q: np.ndarray) -> np.ndarray:
    """Where a unit quaternion is (numerically) -1: a turn of 360 degrees, whose logarithm
    ``(0, pi n)`` has no unique axis ``n``. No validation."""
    return (q[..., 0] < 0) & (np.linalg.norm(q[..., 1:], axis=-1) <= 1e-12)


def _flips(keys: np.ndarray) -> np.ndarray:
    """The signs (n,) that :func:`_hemisphere_consistent` applies. No validation."""
    # the scalar part of keys[i]* keys[i+1] is their dot product, summed in the order the
    # Hamilton product sums it; only exact ties (w == 0) need the vector part
    t = keys[:-1] * keys[1:]
    w = t[:, 0] + t[:, 1]
    w += t[:, 2]
    w += t[:, 3]
    if (w == 0).any():
        sign = _canonical_sign(_multiply(_conjugate(keys[:-1]), keys[1:]))
    else:
        sign = np.where(w < 0, -1.0, 1.0)
    flips = np.empty(len(keys))
    flips[0] = 1.0
    np.cumprod(sign, out=flips[1:])
    return flips


def _hemisphere_consistent(keys: np.ndarray) -> np.ndarray:
    """Flip signs so that each key's relative rotation from the previous one,
    ``keys[i]* keys[i+1]``, has ``w >= 0`` (the short way; a dot product >= 0), with ties at
    exactly ``w = 0`` (half turns) broken by :func:`_canonical_sign`. The first key is kept.
    Negating any input key gives the same output. No validation."""
    return keys * _flips(keys)[:, None]


# --------------------------------------------------------------------------------------------
# Public, validated functions.
# --------------------------------------------------------------------------------------------


def from_axis_angle(axis: ArrayLike, angle: ArrayLike, degrees: bool = False) -> np.ndarray:
    r"""Unit quaternion of a rotation by ``angle`` about ``axis`` (paper eq. 6).

    .. math:: Q = [\cos(\varphi/2), \sin(\varphi/2)\,(a, b, c)/\|(a, b, c)\|]

    Parameters
    ----------
    axis : array-like, shape (..., 3)
        Rotation axis; it need not be unit length but must not be zero.
    angle : array-like, shape (...)
        Rotation angle, right-handed about ``axis``; radians unless ``degrees=True``.
    degrees : bool

    Returns
    -------
    q : ndarray, shape (..., 4)
        ``(w, x, y, z)`` with ``w >= 0`` for angles in ``[-180, 180]`` degrees.

    Examples
    --------
    >>> from_axis_angle([1, 0, 0], 45, degrees=True).round(3)
    array([0.924, 0.383, 0.   , 0.   ])
    """
    axis = as_float_array(axis, "axis", last=3)
    angle = as_float_array(angle, "angle")
    zero = safe_norm(axis) < ZERO_NORM_TOL
    if zero.any():
        raise ValueError(
            f"axis{first_bad_index(zero)} is a zero vector; a rotation axis needs a direction"
        )
    angle = np.radians(angle) if degrees else np.asarray(angle, dtype=float)
    half = 0.5 * angle
    unit_axis = unit_rows(axis, "axis", "zero vector; a rotation axis needs a direction")
    w = np.cos(half)
    vec = np.sin(half)[..., None] * unit_axis
    w, vec = np.broadcast_arrays(w[..., None], vec)
    return np.concatenate((w[..., :1], vec), axis=-1)


def keys_from_axis_angles(poses: Sequence[Any], degrees: bool = True) -> np.ndarray:
    """Key quaternions from ``(axis, angle)`` pairs (eq. 6), one per pose, in order.

    Parameters
    ----------
    poses : sequence of (axis, angle)
        ``axis`` a 3-vector (any non-zero length), ``angle`` in degrees (radians with
        ``degrees=False``), right-handed about the axis in the fixed frame.
    degrees : bool, default True

    Returns
    -------
    keys : ndarray, shape (n, 4)

    Examples
    --------
    >>> keys_from_axis_angles([((1, 0, 0), 45), ((0, 0, 1), 60)]).round(3)
    array([[0.924, 0.383, 0.   , 0.   ],
           [0.866, 0.   , 0.   , 0.5  ]])
    """
    if isinstance(poses, (str, bytes)) or not hasattr(poses, "__len__"):
        raise ValueError(f"Expected poses to be a sequence of (axis, angle) pairs, got {poses!r}")
    keys = []
    for j, pose in enumerate(poses):
        try:
            axis, angle = pose
        except (TypeError, ValueError):
            raise ValueError(f"poses[{j}] must be (axis, angle), got {pose!r}") from None
        try:
            a = as_float_array(angle, "angle")
            if a.shape != ():
                raise ValueError(f"angle must be one number, got shape {a.shape}")
            q = from_axis_angle(axis, a, degrees=degrees)
            if q.shape != (4,):
                raise ValueError(f"axis must be one 3-vector, got shape {np.shape(axis)}")
            keys.append(q)
        except ValueError as exc:
            raise ValueError(f"poses[{j}]: {exc}") from None
    if not keys:
        raise ValueError("Expected at least one pose in poses, got none")
    return np.array(keys)


def multiply(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    r"""Hamilton product ``p * q`` of quaternions (any norm), broadcast over leading axes.

    Parameters
    ----------
    p, q : array-like, shape (..., 4)

    Returns
    -------
    pq : ndarray, shape (..., 4)

    Notes
    -----
    Hamilton's convention ``i j = k``: rotating by ``p * q`` rotates first by ``q`` then by ``p``
    (both in the fixed frame).
    """
    return _multiply(as_float_array(p, "p", last=4), as_float_array(q, "q", last=4))


def conjugate(q: ArrayLike) -> np.ndarray:
    """Conjugate ``(w, -x, -y, -z)`` (paper eq. 3), shape (..., 4)."""
    return _conjugate(as_float_array(q, "q", last=4))


def norm(q: ArrayLike) -> np.ndarray:
    r"""Norm :math:`\sqrt{w^2 + x^2 + y^2 + z^2}` (paper eq. 4); shape ``q.shape[:-1]``."""
    return safe_norm(as_float_array(q, "q", last=4))


def normalize(q: ArrayLike) -> np.ndarray:
    """Unit quaternion ``q / ||q||``; a zero quaternion raises ``ValueError``.

    Use it on values pasted from print (the paper's 3-decimal values are off unit norm by ~4e-4).
    The norm is taken without overflow (``[1e200, 0, 0, 0]`` gives ``[1, 0, 0, 0]``).
    """
    return check_quaternion(q, "q", normalize=True)


def inverse(q: ArrayLike) -> np.ndarray:
    """Inverse ``q* / ||q||^2`` (paper eq. 5); a zero quaternion raises ``ValueError``."""
    arr = check_quaternion(q, "q", unit=False)
    n = safe_norm(arr)
    return _conjugate(arr) / n[..., None] / n[..., None]


def log(q: ArrayLike) -> np.ndarray:
    r"""Logarithm of unit quaternions: the pure quaternion ``(0, theta n)``.

    For :math:`q = (\cos\theta, \sin\theta\, n)` with :math:`\theta \in [0, \pi]`,
    :math:`\log q = (0, \theta n)`; :math:`\theta` is half the rotation angle. The angle is
    computed with ``atan2(|v|, w)`` (accurate near 0 and pi), and the identity gives
    ``(0, 0, 0, 0)``.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Unit quaternions (within :data:`quatplan.UNIT_NORM_TOL`).

    Returns
    -------
    log_q : ndarray, shape (..., 4)
        Scalar part 0.

    Notes
    -----
    ``log(-q) != log(q)``: ``-q`` is the same rotation reached the long way round
    (:math:`\theta \to \pi - \theta`, axis reversed).
    """
    arr = check_quaternion(q, "q")
    near_minus_one = _is_minus_one(arr)
    if near_minus_one.any():
        raise ValueError(
            f"q{first_bad_index(near_minus_one)} is (numerically) -1: its logarithm (0, pi n) "
            "has no unique axis n"
        )
    out = np.zeros_like(arr)
    out[..., 1:] = _log_vec(arr)
    return out


def exp(q: ArrayLike) -> np.ndarray:
    r"""Exponential of pure quaternions ``(0, v)``: ``(cos|v|, sin|v| v/|v|)``, a unit quaternion.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Pure quaternions (scalar part 0 within 1e-12); ``exp(log(q)) == q`` for unit ``q``.
    """
    arr = as_float_array(q, "q", last=4)
    bad = np.abs(arr[..., 0]) > 1e-12
    if bad.any():
        idx = tuple(np.argwhere(bad)[0])
        raise ValueError(
            f"q{first_bad_index(bad)} has scalar part {float(arr[..., 0][idx]):.3g}; exp is "
            "defined here for pure quaternions (0, x, y, z) only"
        )
    return _exp_vec(arr[..., 1:])


def rotate(q: ArrayLike, v: ArrayLike) -> np.ndarray:
    r"""Rotate vectors by unit quaternions (paper eq. 7): :math:`v_1 = Q v_0 Q^{-1}`.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Unit quaternions.
    v : array-like, shape (..., 3)
        Vectors, expressed in the fixed frame; broadcast against ``q``.

    Returns
    -------
    v1 : ndarray, shape (..., 3)
        Rotated vectors in the same fixed frame. ``q`` and ``-q`` give the same result.
    """
    return _rotate(check_quaternion(q, "q"), as_float_array(v, "v", last=3))


def rotation_angle(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    r"""Angle (radians, in ``[0, pi]``) of the rotation that takes pose ``p`` to pose ``q``.

    Sign-blind (``q`` and ``-q`` are one pose) and accurate near 0 and pi: computed as
    :math:`4\operatorname{atan2}(|p - s q|, |p + s q|)` with ``s`` the sign of ``p . q``, not
    from ``arccos`` of the dot product, which loses half the digits near 0.

    Parameters
    ----------
    p, q : array-like, shape (..., 4)
        Unit quaternions, broadcast together.

    Returns
    -------
    angle : ndarray, shape broadcast(p, q)[:-1]

    Examples
    --------
    >>> round(float(rotation_angle([1, 0, 0, 0], from_axis_angle([0, 0, 1], 30, degrees=True))), 6)
    0.523599
    """
    a = check_quaternion(p, "p")
    b = check_quaternion(q, "q")
    try:
        np.broadcast_shapes(a.shape, b.shape)
    except ValueError:
        raise ValueError(f"p {a.shape} and q {b.shape} do not broadcast together") from None
    return _rotation_angle(a, b)


def hemisphere_consistent(keys: ArrayLike) -> np.ndarray:
    """Flip key signs so each key is on the same 4-D hemisphere as the previous one.

    ``q`` and ``-q`` are the same pose (double cover). Interpolating between consecutive keys
    with a negative dot product goes the long way round (more than 180 degrees of rotation);
    flipping the later key of such a pair keeps every rotation the same and makes every segment
    the short way. The first key is never flipped. Where two keys are exactly a half turn apart
    (dot product 0) both signs are equally short; the tie is broken so that the relative
    rotation ``keys[i]* keys[i+1]`` has its first non-zero component positive, which makes the
    result the same whichever sign each input key had.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
        Unit quaternions.

    Returns
    -------
    keys : ndarray, shape (n, 4)
        Same poses, ``keys[i] . keys[i+1] >= 0`` for all ``i``.
    """
    k = check_keys(keys, "keys", min_keys=1)
    # The signs come from the validated keys; the keys themselves are returned only sign-flipped.
    raw = as_float_array(keys, "keys", last=4)
    return raw * _flips(k)[:, None]
