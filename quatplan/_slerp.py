r"""SLERP (paper eq. 8): one kernel, the public :func:`slerp`, and the piecewise SLERP curve.

The kernel writes eq. (8) in its tangent form,

.. math::
    \mathrm{SLERP}(Q_1, Q_2, t) = \cos(t\theta)\, Q_1 + \sin(t\theta)\, R, \qquad
    R = \frac{Q_2 - (Q_1\cdot Q_2)\,Q_1}{\|Q_2 - (Q_1\cdot Q_2)\,Q_1\|},
    \quad \theta = \operatorname{atan2}(\|Q_2 - (Q_1\cdot Q_2) Q_1\|,\ Q_1\cdot Q_2),

which equals eq. (8) for every angle but never divides by :math:`\sin\theta`: ``R`` is a unit
vector orthogonal to :math:`Q_1`, so every sample is a unit quaternion to rounding, at
:math:`\theta = 0` (identical keys) and up to :math:`\theta \to \pi` (opposite keys, where the
great arc stops being unique and an exact ``Q_2 = -Q_1`` is refused). The angle from ``atan2`` is
accurate at every angle, unlike ``arccos`` of the dot product near 0 and pi.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._algebra import _conjugate, _log_vec, _multiply, _rotate
from ._curve import Curve, blocks
from .validation import check_bool, check_parameter, check_quaternion

#: Samples per block on the sorted fast path of :meth:`SlerpCurve._evaluate`.
BLOCK_SORTED = 1 << 14

#: A great arc whose end is within this 4-D distance of the antipode of its start is refused:
#: its direction would be decided by rounding.
ANTIPODAL_TOL = 1e-12


def _arc(q0: np.ndarray, q1: np.ndarray):
    """Angle ``theta`` (..., ) in [0, pi] and unit tangent ``r`` (..., 4) of the great arc
    from ``q0`` to ``q1`` (``r`` is 0 where ``q1 = q0``). No validation."""
    c = np.einsum("...i,...i->...", q0, q1)
    perp = q1 - c[..., None] * q0
    s = np.sqrt(np.einsum("...i,...i->...", perp, perp))
    theta = np.arctan2(s, c)
    r = perp / np.where(s > 0, s, 1.0)[..., None]
    return theta, r


def _antipodal(q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Mask of pairs with ``q1`` (numerically) equal to ``-q0``. No validation."""
    d = q0 + q1
    return np.sqrt(np.einsum("...i,...i->...", d, d)) <= ANTIPODAL_TOL


def _slerp(q0: np.ndarray, q1: np.ndarray, t) -> np.ndarray:
    """Eq. (8) for broadcastable unit ``q0``, ``q1`` (..., 4) and ``t`` (...): the great arc
    from q0 to q1 as given (no sign flip). No validation."""
    theta, r = _arc(q0, q1)
    x = np.multiply(t, theta)
    return np.cos(x)[..., None] * q0 + np.sin(x)[..., None] * r


class _Arcs:
    """Great arcs ``start[k] -> end[k]`` prepared for fast per-sample evaluation.

    ``theta[k]`` is the 4-D angle and ``tangent[k]`` the unit tangent at the start. No
    validation.
    """

    __slots__ = ("start", "tangent", "theta")

    def __init__(self, start: np.ndarray, end: np.ndarray):
        self.start = np.ascontiguousarray(start)
        theta, r = _arc(self.start, end)
        self.theta = np.ascontiguousarray(theta)
        self.tangent = np.ascontiguousarray(r)

    def at(self, i: np.ndarray, h: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Points of arcs ``i`` (1-D intp) at fractions ``h`` (1-D), into ``out`` (N, 4)."""
        x = np.take(self.theta, i)
        x *= h
        c = np.cos(x)
        np.sin(x, out=x)
        out = np.take(self.start, i, axis=0, out=out)
        out *= c[:, None]
        tmp = np.take(self.tangent, i, axis=0)
        tmp *= x[:, None]
        out += tmp
        return out


def slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike, shortest_path: bool = True) -> np.ndarray:
    r"""Spherical linear interpolation between two unit quaternions (paper eq. 8).

    .. math::
        \mathrm{SLERP}(Q_1, Q_2, t) = \frac{\sin((1-t)\theta)}{\sin\theta} Q_1
        + \frac{\sin(t\theta)}{\sin\theta} Q_2, \qquad \cos\theta = Q_1 \cdot Q_2

    Parameters
    ----------
    q0, q1 : array-like, shape (..., 4)
        Unit quaternions ``(w, x, y, z)``, broadcast against each other.
    t : float or array-like
        Interpolation parameter(s) in ``[0, 1]``, broadcast against the leading axes of the
        quaternions: one pair with ``t`` of shape ``(N,)`` gives ``(N, 4)``.
    shortest_path : bool, default True
        ``q`` and ``-q`` are the same rotation. With ``True``, ``q1`` is replaced by ``-q1``
        where ``q0 . q1 < 0``, so the result is the shortest rotation between the two poses
        (a rotation angle of at most 180 degrees), and ``t = 1`` returns ``-q1`` there.
        With ``False``, eq. (8) is applied literally: the 4-D great arc from ``q0`` to ``q1``,
        which is the long way round when the dot product is negative.

    Returns
    -------
    q : ndarray, shape (broadcast of q0.shape[:-1], q1.shape[:-1], t.shape) + (4,)
        Unit quaternions (to rounding) at every angle.

    Raises
    ------
    ValueError
        Wrong shape, NaN or inf, a non-unit quaternion, ``t`` outside ``[0, 1]``, or (with
        ``shortest_path=False``) opposite ``q1 = -q0``, for which the great arc is not unique.

    Notes
    -----
    Evaluated in the tangent form of the module docstring (:mod:`quatplan._slerp`), which
    equals eq. (8) and needs no division by :math:`\sin\theta`.

    Examples
    --------
    >>> import quatplan as qp
    >>> q1 = qp.from_axis_angle([1, 0, 0], 45, degrees=True)
    >>> q2 = qp.from_axis_angle([0, 0, 1], 60, degrees=True)
    >>> qp.slerp(q1, q2, 0.5).round(3)
    array([0.943, 0.202, 0.   , 0.264])
    """
    q0 = check_quaternion(q0, "q0")
    q1 = check_quaternion(q1, "q1")
    t = check_parameter(t, "t", 0.0, 1.0)
    check_bool(shortest_path, "shortest_path")
    try:
        np.broadcast_shapes(q0.shape[:-1], q1.shape[:-1], t.shape)
    except ValueError:
        raise ValueError(
            f"q0 {q0.shape}, q1 {q1.shape} and t {t.shape} do not broadcast "
            "together (the quaternions' leading axes against t's)"
        ) from None
    dot = np.einsum("...i,...i->...", q0, q1)
    if shortest_path:
        q1 = np.where((dot < 0)[..., None], -q1, q1)
    elif np.any(_antipodal(q0, q1)):
        raise ValueError(
            "q0 and q1 are opposite (q1 = -q0): the 4-D great arc between them is not unique; "
            "use shortest_path=True (they are the same rotation)"
        )
    lead = np.broadcast_shapes(q0.shape[:-1], q1.shape[:-1])
    if lead == () and t.ndim > 0:
        # One pair and many samples: the arc is prepared once, the samples run in blocks.
        arc = _Arcs(q0[None], q1[None])
        flat = t.ravel()
        out = np.empty(flat.shape + (4,))
        zero = np.zeros(min(flat.size, 1 << 15), dtype=np.intp)
        for sl in blocks(flat.size):
            arc.at(zero[: sl.stop - sl.start], flat[sl], out=out[sl])
        return out.reshape(t.shape + (4,))
    return _slerp(q0, q1, t)


class SlerpCurve(Curve):
    r"""The piecewise SLERP through the keys (paper eq. 8, one great arc per segment).

    Each segment turns at a constant rate about one fixed axis: the body angular velocity is
    :math:`2\ln(Q_i^{-1}Q_{i+1}) / \Delta t_i` and the world one its rotation by
    :math:`R(Q_i)`, both constant on the segment; the angular acceleration is 0 inside segments.
    The velocity jumps at every knot where the axis or the rate changes (C0 only).
    """

    method = "slerp"
    analytic_acceleration = True

    def _setup(self):
        k = self.keys
        # hemisphere-consistent keys (shortest_path, the keys Curve prepares) have k_i . k_i+1
        # >= 0, so |k_i + k_i+1| >= sqrt(2): none is opposite its neighbour
        consistent = self.shortest_path and type(self)._prepare_keys is Curve._prepare_keys
        if not consistent and _antipodal(k[:-1], k[1:]).any():
            j = int(np.argmax(_antipodal(k[:-1], k[1:])))
            raise ValueError(
                f"keys[{j}] and keys[{j + 1}] are opposite quaternions with shortest_path="
                "False: the 4-D great arc between them is not unique (they are the same pose; "
                "use shortest_path=True)"
            )
        self._arcs = _Arcs(k[:-1], k[1:])
        body = 2.0 * _log_vec(_multiply(_conjugate(k[:-1]), k[1:])) * self._inv_dt[:, None]
        self._rate = {"body": body, "world": _rotate(k[:-1], body)}

    def _values(self, i, h):
        return self._arcs.at(i, h)

    def _evaluate(self, u, order, frame, side):
        """Values of sorted samples segment by segment: no per-sample search or gather of the
        keys; anything else as every curve does."""
        flat = u.ravel()
        if order != 0 or flat.size < 64 * self.n_keys or not np.all(flat[1:] >= flat[:-1]):
            return super()._evaluate(u, order, frame, side)
        knots = self.knots
        cut = np.searchsorted(flat, knots[1:-1], side="right" if side == "right" else "left")
        out = np.empty(flat.shape + (4,))
        arcs = self._arcs
        xbuf = np.empty(BLOCK_SORTED)
        cbuf = np.empty(BLOCK_SORTED)
        tbuf = np.empty((BLOCK_SORTED, 4))
        for k, (lo, hi) in enumerate(zip(np.r_[0, cut], np.r_[cut, flat.size], strict=True)):
            # a loop over segments; the samples of each are vectorised, in blocks
            theta, q0, r = arcs.theta[k], arcs.start[k], arcs.tangent[k]
            scale = theta / self.dt[k]
            for b in range(lo, hi, BLOCK_SORTED):
                e = min(b + BLOCK_SORTED, hi)
                n = e - b
                x, c, t = xbuf[:n], cbuf[:n], tbuf[:n]
                np.subtract(flat[b:e], knots[k], out=x)
                x *= scale  # in [0, theta] to rounding: the samples are sorted
                np.cos(x, out=c)
                np.sin(x, out=x)
                o = out[b:e]
                np.multiply(c[:, None], q0, out=o)
                np.multiply(x[:, None], r, out=t)
                o += t
        return out.reshape(u.shape + (4,))

    def _omega(self, i, h, frame):
        return np.take(self._rate[frame], i, axis=0)

    def _alpha(self, i, h, frame):
        return np.zeros(h.shape + (3,))
