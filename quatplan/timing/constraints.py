r"""Limits on a timed path, each as bounds of the timing's stages.

Along the arc length :math:`\sigma`, with :math:`x = \dot\sigma^2` and :math:`u = \ddot\sigma`,
a channel (the orientation, or the position) moves with velocity :math:`w_\sigma\dot\sigma`
and acceleration :math:`w_\sigma u + a_\sigma x` (:mod:`quatplan.timing.path`). The timing
(:mod:`quatplan.timing.passes`) holds ``u`` constant on each grid interval, so ``x`` is linear
in :math:`\sigma` there: from :math:`x_j` to :math:`y = x_{j+1}` over :math:`\Delta_j`, with
:math:`u = (y - x_j) / 2\Delta_j`. The limits are enforced at the grid points (velocity) and at
one point inside each interval, the *collocation point* at the fraction :math:`\lambda` of its
arc length (the middle of the interval in its own parameter: second-order accurate), where
:math:`x = (1 - \lambda) x_j + \lambda y`. There, in terms of the stage's two unknowns
:math:`(x_j, y)`:

- a velocity limit is :math:`x \le W^2 / |w_\sigma|^2` (norm) or
  :math:`W_k^2 / w_{\sigma,k}^2` (per axis): at a grid point a bound on :math:`x_j`, at the
  collocation point a half-plane of :math:`(x_j, y)` (:class:`LinearRows`);
- an acceleration limit is :math:`|P x_j + Q y| \le A` with
  :math:`P = -w_\sigma / 2\Delta + (1 - \lambda) a_\sigma` and
  :math:`Q = w_\sigma / 2\Delta + \lambda a_\sigma`: on the norm an elliptic strip
  (:class:`NormRows`: for given :math:`x_j` an interval of ``y`` between the roots of a
  quadratic), per axis a pair of half-planes (:class:`LinearRows`).

Every limit gives its bounds in these forms, so any number of them join in the same passes. A
limit also measures how far a sampled motion is from it (:meth:`VelocityLimit.ratio`): how
the timing checks its result.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._algebra import _cross


@dataclass(frozen=True)
class NormRows:
    """A norm limit of each stage: :math:`|P x + Q y| \\le A`, as ``pp = |P|^2``,
    ``qq = |Q|^2``, ``pq = P.Q`` and ``aa = A^2`` (arrays over the stages); and, computed
    without cancellation, ``dd = pp qq - pq^2 = |P x Q|^2`` and ``qa = pq + qq = Q.(P + Q)``.

    On a short interval :math:`P` and :math:`Q` are nearly opposite, of size
    :math:`1 / 2\\Delta`: ``pp qq - pq^2`` would cancel to nothing (at :math:`\\Delta = 10^{-7}`
    it loses every digit), and the roots ``(-pq x + r) / qq`` would lose ``y - x``, the change
    across the interval. With ``dd`` and ``qa`` the roots are ``x + (-qa x +- r) / qq``, exact
    to rounding on any interval."""

    pp: np.ndarray
    qq: np.ndarray
    pq: np.ndarray
    aa: float
    dd: np.ndarray
    qa: np.ndarray


@dataclass(frozen=True)
class LinearRows:
    """Linear bounds of each stage: ``y`` between ``lo0 + lo1 x`` and ``hi0 + hi1 x`` (rows of
    shape (k, stages); ``-inf`` / ``inf`` where a side is free)."""

    lo0: np.ndarray
    lo1: np.ndarray
    hi0: np.ndarray
    hi1: np.ndarray


def _norm_sq(v):
    return np.einsum("ij,ij->i", v, v)


def _squares(w, limit, per_axis):
    """``limit^2 / w^2``: the bound on x of a velocity limit for rates ``w`` (N, 3)."""
    if per_axis:
        w2 = w**2
        with np.errstate(divide="ignore"):
            return np.where(w2 > 0, np.asarray(limit) ** 2 / np.where(w2 > 0, w2, 1), np.inf).min(
                axis=1
            )
    w2 = _norm_sq(w)
    return np.where(w2 > 0, float(limit) ** 2 / np.where(w2 > 0, w2, 1), np.inf)


#: What a channel's rates are called in a limit's name.
_KIND = {"orientation": "angular", "position": "linear"}


def _ratios(v, limit, per_axis):
    if per_axis:
        return np.max(np.abs(v) / np.asarray(limit), axis=-1, initial=0.0)
    return np.linalg.norm(v, axis=-1) / float(limit)


@dataclass(frozen=True)
class VelocityLimit:
    """A limit on a channel's velocity: on its norm, or on each world component (``per_axis``,
    ``limit`` of shape (3,)).

    Attributes
    ----------
    channel : str
        ``"orientation"`` (rad/s) or ``"position"`` (length units per second).
    limit : float or ndarray, shape (3,)
    per_axis : bool
    """

    channel: str
    limit: object
    per_axis: bool = False

    def xmax(self, geo) -> np.ndarray:
        """The largest ``x`` at every grid point (both one-sided rates): shape (m,)."""
        return np.minimum(
            _squares(geo.w_right, self.limit, self.per_axis),
            _squares(geo.w_left, self.limit, self.per_axis),
        )

    def rows(self, mid, lam, delta) -> LinearRows:
        """At the collocation points: :math:`(1 - \\lambda) x + \\lambda y \\le` the bound."""
        bound = _squares(mid.w, self.limit, self.per_axis)
        with np.errstate(invalid="ignore"):
            hi0 = np.where(np.isfinite(bound), bound / lam, np.inf)
        hi1 = -(1.0 - lam) / lam
        n = len(lam)
        return LinearRows(
            lo0=np.full((1, n), -np.inf), lo1=np.zeros((1, n)), hi0=hi0[None], hi1=hi1[None]
        )

    def u_bounds(self, w, a, x):
        """The path accelerations allowed at points of rates ``w``, ``a`` and squared speeds
        ``x``: a velocity limit allows any."""
        n = len(x)
        return np.full(n, -np.inf), np.full(n, np.inf)

    @property
    def name(self) -> str:
        """``"angular velocity"`` or ``"linear velocity"``."""
        return f"{_KIND[self.channel]} velocity"

    def ratios(self, velocity: np.ndarray) -> np.ndarray:
        """|velocity| / limit of samples (..., 3) (per axis: the largest component over its
        own limit), shape velocity.shape[:-1]."""
        return _ratios(velocity, self.limit, self.per_axis)

    def ratio(self, velocity: np.ndarray) -> float:
        """The largest of :meth:`ratios` over samples (N, 3)."""
        return float(self.ratios(velocity).max(initial=0.0))


@dataclass(frozen=True)
class AccelerationLimit:
    """A limit on a channel's acceleration: on its norm, or on each world component."""

    channel: str
    limit: object
    per_axis: bool = False

    def xmax(self, geo) -> np.ndarray:
        """The largest ``x`` at every grid point for which some path acceleration ``u`` keeps
        :math:`w u + a x` within the limit (both one-sided geometries): the maximum-velocity
        curve of the limit, :math:`x \\le A |w| / |w \\times a|` on the norm (:math:`A / |a|`
        where the rate vanishes, a rest end), and per axis the least over pairs of axes of
        :math:`(A_k / |w_k| + A_l / |w_l|) / |a_k / w_k - a_l / w_l|` (an axis that does not
        move: :math:`A_k / |a_k|`). A sharp turn the collocation points on either side do not
        see (a near-cusp of log_bspline, curvature 3.3e9 at a grid point) is met at rest
        speed there, not at full speed."""
        return np.minimum(self._xmax(geo.w_right, geo.a_right), self._xmax(geo.w_left, geo.a_left))

    def _xmax(self, w, a) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            if not self.per_axis:
                A: float | np.ndarray = float(self.limit)  # type: ignore[arg-type]
                nw = np.sqrt(_norm_sq(w))
                turn = np.where(
                    nw > 0,
                    np.sqrt(_norm_sq(_cross(w, a))) / np.where(nw > 0, nw, 1),
                    np.sqrt(_norm_sq(a)),
                )
                return np.where(turn > 0, A / np.where(turn > 0, turn, 1), np.inf)
            A = np.asarray(self.limit, dtype=float)
            moving = w != 0
            ws = np.where(moving, w, 1.0)
            # an axis that does not move: |a_k| x <= A_k
            still = np.where(~moving & (a != 0), A / np.where(a != 0, np.abs(a), 1), np.inf)
            bound = still.min(axis=1)
            centre, half = a / ws, A / np.abs(ws)
            for k, m in ((0, 1), (0, 2), (1, 2)):
                both = moving[:, k] & moving[:, m]
                gap = np.abs(centre[:, k] - centre[:, m])
                pair = np.where(
                    both & (gap > 0), (half[:, k] + half[:, m]) / np.where(gap > 0, gap, 1), np.inf
                )
                bound = np.minimum(bound, pair)
            return bound

    def rows(self, mid, lam, delta):
        """At the collocation points: :math:`|P x + Q y| \\le A` (see the module docstring)."""
        two = 2.0 * np.where(delta > 0, delta, 1.0)[:, None]
        P = -mid.w / two + (1.0 - lam)[:, None] * mid.a
        Q = mid.w / two + lam[:, None] * mid.a
        if not self.per_axis:
            A = float(self.limit)
            # P x Q = -(w x a) / 2 Delta, and P + Q = a: no cancellation
            return NormRows(
                pp=_norm_sq(P),
                qq=_norm_sq(Q),
                pq=np.einsum("ij,ij->i", P, Q),
                aa=A * A,
                dd=_norm_sq(_cross(mid.w, mid.a)) / two[:, 0] ** 2,
                qa=np.einsum("ij,ij->i", Q, mid.a),
            )
        A = np.asarray(self.limit, dtype=float)[:, None]
        P, Q = P.T, Q.T  # (3, stages)
        moving = Q != 0
        Qs = np.where(moving, Q, 1.0)
        slope = -P / Qs
        lo0 = np.where(moving, -A / np.abs(Qs), -np.inf)
        hi0 = np.where(moving, A / np.abs(Qs), np.inf)
        slope = np.where(moving, slope, 0.0)
        return LinearRows(lo0=lo0, lo1=slope, hi0=hi0, hi1=slope)

    def u_bounds(self, w, a, x):
        """The path accelerations ``u`` allowed at points of rates ``w``, ``a`` (N, 3) and
        squared speeds ``x`` (N,): ``(lo, hi)``, the roots of :math:`|w u + a x| = A` (norm) or
        the tightest per-axis pair; ``(-inf, inf)`` where the rate vanishes."""
        if not self.per_axis:
            A = float(self.limit)
            e = _norm_sq(w)
            b = np.einsum("ij,ij->i", w, a)
            d = np.maximum(e * _norm_sq(a) - b * b, 0.0)
            r = np.sqrt(np.maximum(e * A * A - d * x * x, 0.0))
            ok = e > 0
            es = np.where(ok, e, 1.0)
            return (
                np.where(ok, (-b * x - r) / es, -np.inf),
                np.where(ok, (-b * x + r) / es, np.inf),
            )
        A = np.asarray(self.limit, dtype=float)
        moving = w != 0
        ws = np.where(moving, w, 1.0)
        lo = np.where(moving, -A / np.abs(ws) - a / ws * x[:, None], -np.inf).max(axis=1)
        hi = np.where(moving, A / np.abs(ws) - a / ws * x[:, None], np.inf).min(axis=1)
        return lo, hi

    @property
    def name(self) -> str:
        """``"angular acceleration"`` or ``"linear acceleration"``."""
        return f"{_KIND[self.channel]} acceleration"

    def ratios(self, acceleration: np.ndarray) -> np.ndarray:
        """As :meth:`VelocityLimit.ratios`."""
        return _ratios(acceleration, self.limit, self.per_axis)

    def ratio(self, acceleration: np.ndarray) -> float:
        return float(self.ratios(acceleration).max(initial=0.0))
