r"""Time-optimal timing of an orientation path under angular velocity and acceleration limits.

A curve ``q(s)`` of orientations (``s`` its parameter, in ``curve.domain``) is traversed as
``s(t)``, from rest to rest. With the path's angular velocity per unit of ``s``,
:math:`w_s(s)` (world frame, ``curve(s, 1)``) and its derivative :math:`a_s(s)`
(``curve(s, 2)``), the motion's angular velocity and acceleration are

.. math:: \omega = w_s\,\dot s, \qquad \alpha = w_s\,\ddot s + a_s\,\dot s^2 .

With :math:`x = \dot s^2` and :math:`u = \ddot s` (so :math:`dx/ds = 2u`), the limits become

- :math:`|\omega| \le W`: :math:`x \le W^2 / |w_s|^2`, a bound on ``x`` alone;
- :math:`|\alpha| \le A`: :math:`\| w_s u + a_s x \|_2 \le A`, a second-order cone in
  ``(u, x)``;
- per-axis limits :math:`|\omega_k| \le W_k`, :math:`|\alpha_k| \le A_k`: linear in ``(u, x)``.

The path, not its parametrisation
---------------------------------
What is timed is the curve's geometric path. A jump of :math:`|w_s|` at a knot with the same
direction on both sides (SQUAD given key times: C1 in its local parameter, so its rate per
second jumps by the ratio of the intervals) is only a jump of the parametrisation's speed: the
optimal motion passes it, with :math:`\dot s` jumping by the inverse ratio and
:math:`\omega` continuous. So the path is first reparametrised piecewise linearly,
:math:`ds/d\sigma = c_j` on segment ``j``, with the :math:`c_j` chosen so that
:math:`|w_\sigma| = c_j |w_s|` is continuous at every knot where the direction of ``w_s`` is
(:func:`_reparametrisation`); TOPP-RA times :math:`\sigma`, and the :class:`Motion` maps it
back to ``s``. Only a knot where the direction jumps (:data:`KINK_ANGLE`; SLERP's kinks) or
where one side has :math:`w_s = 0` is a stop.

The solver
----------
The fastest :math:`\sigma(t)` under the limits is found by toppra's TOPP-RA (reachability
analysis, :class:`toppra.algorithm.TOPPRA`) on a grid (the grid of ``s``, mapped). The path is
handed to it as a :class:`toppra.interpolator.AbstractGeometricPath` whose first and second
derivatives are :math:`w_\sigma` and :math:`a_\sigma`. The constraints are toppra constraint
classes (:class:`toppra.constraint.LinearConstraint`, and
:class:`toppra.constraint.conic_constraint.ConicConstraint` in its canonical form
``a u + b x + c + ||P^T [u, x, 1]|| <= 0``). The stage problems of the norm limits are solved
by this module's stage solver (exactly where it can, by ECOS otherwise); per-axis limits are
linear and solved by toppra's ``seidel`` LP wrapper, or by the same stage solver if seidel
fails.

Implementation notes (see :func:`time_optimal` for the user-facing summary):

- toppra 0.6.10 ships an ECOS wrapper but reports ECOS as unavailable
  (``available_solvers`` hard-codes it off), so it cannot be selected by name. This module has
  its own :class:`toppra.solverwrapper.SolverWrapper` subclass, handed to toppra's
  :class:`~toppra.algorithm.TOPPRA` (whose algorithm is unchanged). The rows of every stage
  are built once, vectorised, and scaled (each row by its largest coefficient).
- A stage problem with ``x`` given (toppra's forward pass) is a problem in ``u`` alone: every
  linear row and every cone (here ``||w u + a x|| <= A``) is an interval of ``u``, so it is
  solved exactly, from coefficients precomputed for all stages. ECOS's tolerance made that
  pass fail against controllable sets it had computed itself.
- "max x" / "min x" (toppra's controllable sets): the stage's own bound on ``x`` is taken
  when the exact test finds a ``u`` for it (the common case); else ECOS, in variables scaled
  by the next stage's size, and its optimum moved inside the feasible set by the exact test;
  if ECOS fails (a stage whose next ``x`` is pinned, as before a rest end, has no interior),
  bisection with the exact test. toppra's ``1e-9 u`` tie-break term is dropped (ECOS stalls
  on it where the path does not turn; only ``x`` is read back). (toppra's own ECOS wrapper
  writes the cone with the sign of ``(u, x)`` flipped, harmless only when the cone has no
  constant part, as here; a test checks that both agree.)
- The acceleration limit is enforced at both ends of every grid interval (toppra's
  "interpolation" discretisation, with ``x`` at the far end ``x + 2 Delta u``), and at 15
  points inside the interval, where ``x`` is ``x + 2 lam Delta u`` and the acceleration is again
  linear in ``(u, x)``; with the one-sided values of ``w_s``, ``a_s`` of the segment the
  interval lies in. The velocity limit is enforced at the grid points (both sides) and at 15
  points inside every interval. Between those points the limits are met up to the
  discretisation error (measured in :func:`time_optimal`).
- Time is scaled internally so that the squared path speed ``x`` is of order 1 (interior-point
  solvers dislike large bounds); results are scaled back.
- Where the path barely turns (a held pose) the path speed is capped (:data:`SPEED_CAP`),
  relative to each segment's own rates, so that a segment that turns slowly is not held back
  by the fastest one.
- The curve's rates must be continuous inside segments: kinks are looked for at knots only.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_float_array, check_parameter

__all__ = ["Motion", "time_optimal", "uniform_scaling_duration"]

#: A one-sided path rate ``|w_s|`` below this fraction of the largest ``|w_s|`` of the path
#: counts as zero (a pose held, or a path at rest at a knot).
KINK_RTOL = 1e-6

#: A knot where the directions of the two one-sided path rates ``w_s`` differ by more than this
#: angle (rad), or where one of them is zero (:data:`KINK_RTOL`) and the other is not, is a
#: kink: the motion must come to rest there, because a jump of the direction of the angular
#: velocity at non-zero speed needs an infinite acceleration. A jump of ``|w_s|`` alone (the
#: same direction) is not a kink: it is a change of the speed of the parametrisation, not of
#: the path, and the motion passes it without stopping (see :func:`time_optimal`).
KINK_ANGLE = 1e-6

#: Where the path barely turns (``w_s`` = 0: a held pose), the limits do not bound the path
#: speed. It is capped at ``SPEED_CAP`` times the reference path speed (the speed at which the
#: fastest-turning point of the path turns at ``omega_max``, or less if the acceleration limit
#: is the tighter one), so a held stretch of the path is crossed in a short, finite time. On a
#: segment that turns, but more slowly (per unit of the timed parameter) than the fastest
#: point, the reference is that segment's own (up to ``SPEED_CAP`` times higher), so the cap
#: does not bind where the limits do not.
SPEED_CAP = 1000.0

#: A curve that turns by less than this (rad; bounded by ``max |w_s| (hi - lo)``) does not
#: turn: its rates are rounding noise (the logarithm of a near-identity quaternion is accurate
#: to about 1e-8 rad), and there is nothing to time.
STILL_ANGLE = 1e-6

#: Bound on the internal x = s'^2 at a kink (internal units: x of order 1 elsewhere).
_KINK_X = 1e-12

#: A stage constraint (scaled to order 1) violated by at most this counts as met, in the
#: exact solution of toppra's forward-pass stages.
_FEAS_TOL = 1e-9

_MIN, _MAX = np.minimum.reduce, np.maximum.reduce  # without np.min's dispatch, in the hot path

#: Where inside each grid interval the velocity limit is checked too (fractions of it): at
#: 15 points, so that the velocity stays within 0.05% of its limit between them (measured;
#: with 7 points it was 0.18%).
_INNER = np.arange(1, 16) / 16.0

#: Where inside each grid interval the acceleration limit is checked too: indices into
#: :data:`_INNER` (all 15 points), and the fractions. The acceleration at the interval's ends
#: alone overshot by up to 4% inside intervals where the path speed is high and ``a_s x``
#: varies fast (a path at rest at its ends, or at a hold, near them); at the quarters, 0.26% on
#: the families of time_optimal's notes and 4.6% through a hold (c2); at all 15 points, 0.012%
#: and 0.45% (measured; about 10% more time per call than at the quarters).
_ACCEL_AT = np.arange(15)
_ACCEL_INNER = _INNER[_ACCEL_AT]

#: Default grid: at least this many intervals in all, and at least ``_PER_SEGMENT`` per segment.
_MIN_INTERVALS = 400
_PER_SEGMENT = 40


# ---------------------------------------------------------------------------- validation ----

def _check_curve(curve):
    """Check the duck-typed curve interface; return ``(lo, hi, knots)``."""
    if not callable(curve):
        raise ValueError(f"Expected curve to be callable as curve(u, order, ...), got {curve!r}")
    for attr in ("domain", "knots"):
        if not hasattr(curve, attr):
            raise ValueError(f"Expected curve to have a '{attr}' attribute "
                             "(the interface of quatplan.Curve)")
    try:
        lo, hi = (float(v) for v in curve.domain)
    except (TypeError, ValueError):
        raise ValueError(f"Expected curve.domain to be two numbers (lo, hi), got {curve.domain!r}"
                         ) from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError(f"Expected curve.domain with finite lo < hi, got {(lo, hi)!r}")
    knots = as_float_array(curve.knots, "curve.knots")
    if knots.ndim != 1 or knots.size < 2:
        raise ValueError(f"Expected curve.knots of shape (n,) with n >= 2, got {knots.shape}")
    if np.any(np.diff(knots) <= 0):
        raise ValueError("Expected curve.knots to be strictly increasing")
    if knots[0] != lo or knots[-1] != hi:
        raise ValueError(f"Expected curve.knots to start at curve.domain[0] = {lo:g} and end at "
                         f"curve.domain[1] = {hi:g}, got {knots[0]:g} .. {knots[-1]:g}")
    return lo, hi, knots


#: The limits time_optimal accepts (rad/s and rad/s^2): tested at both ends on every method,
#: norm and per-axis limits; beyond them the squared path speeds overflow or underflow
#: (1e300 gave an infinite acceleration, 1e-300 a division by zero).
LIMIT_RANGE = (1e-12, 1e12)


def _check_limit(value, name: str, per_axis: bool) -> np.ndarray:
    """A positive finite limit: a scalar, or (per-axis) a scalar or length-3 array -> shape (3,)
    for per-axis, shape () otherwise."""
    arr = as_float_array(value, name)
    if per_axis:
        if arr.shape not in ((), (3,)):
            raise ValueError(f"Expected {name} to be a number or 3 numbers (per axis), "
                             f"got shape {arr.shape}")
        arr = np.broadcast_to(arr, (3,)).astype(float)
    elif arr.shape != ():
        raise ValueError(f"Expected {name} to be a number (a limit on the norm; pass "
                         f"per_axis=True for per-axis limits), got shape {arr.shape}")
    if np.any(arr <= 0):
        raise ValueError(f"Expected {name} > 0, got {value!r}")
    if np.any(arr < LIMIT_RANGE[0]) or np.any(arr > LIMIT_RANGE[1]):
        raise ValueError(f"Expected {name} between {LIMIT_RANGE[0]:g} and {LIMIT_RANGE[1]:g} "
                         f"(rad/s or rad/s^2), got {value!r}: quatplan times paths within these "
                         "limits, far beyond any arm's, where the squared speeds of the "
                         "timing stay well inside double precision")
    return arr


def _fmt(limit) -> str:
    return np.array2string(np.asarray(limit), precision=6) if np.ndim(limit) else f"{limit:g}"


def _check_flag(value, name: str) -> None:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"Expected {name} to be True or False, got {value!r}")


def _evaluate(curve, s, order, side):
    """``curve(s, order, frame="world", side=side)`` checked for shape (N, 3) and finiteness."""
    try:
        out = curve(s, order, frame="world", side=side)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"curve(s, {order}) failed on the timing grid: {exc}") from None
    out = np.asarray(out, dtype=float)
    if out.shape != s.shape + (3,):
        raise ValueError(f"Expected curve(s, {order}) to return shape {s.shape + (3,)}, got "
                         f"{out.shape}")
    if not np.isfinite(out).all():
        raise ValueError(f"curve(s, {order}) returned NaN or inf")
    return out


def _make_grid(lo, hi, knots, grid):
    """Grid of the path parameter: strictly increasing, from lo to hi, containing every knot."""
    if grid is None or np.ndim(grid) == 0:
        if grid is None:
            total = max(_MIN_INTERVALS, _PER_SEGMENT * (len(knots) - 1))
            per_seg_min = _PER_SEGMENT
        else:
            if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or grid < 1:
                raise ValueError(f"Expected grid to be a positive integer (a number of grid "
                                 f"intervals) or an array of path parameters, got {grid!r}")
            total = int(grid)
            per_seg_min = 2  # a segment between two stops needs an interior grid point
        lengths = np.diff(knots)
        counts = np.maximum(per_seg_min, np.ceil(total * lengths / (hi - lo) - 1e-9)).astype(int)
        pieces = [np.linspace(knots[j], knots[j + 1], counts[j] + 1)[:-1]
                  for j in range(len(knots) - 1)]
        return np.concatenate(pieces + [np.array([hi])])
    g = as_float_array(grid, "grid")
    if g.ndim != 1 or g.size < 2:
        raise ValueError(f"Expected grid of shape (m,) with m >= 2, got {g.shape}")
    if g[0] != lo or g[-1] != hi:
        raise ValueError(f"Expected grid to start at {lo:g} and end at {hi:g} (curve.domain), "
                         f"got {g[0]:g} .. {g[-1]:g}")
    if np.any(np.diff(g) <= 0):
        raise ValueError("Expected grid to be strictly increasing")
    return np.union1d(g, knots)


# ----------------------------------------------------------------- the path, for toppra ----

def _toppra():
    """Import toppra (and the names used here) lazily: quatplan imports without it."""
    try:
        import toppra  # noqa: F401
        from toppra.algorithm import TOPPRA
        from toppra.algorithm.algorithm import ParameterizationAlgorithm, ParameterizationReturnCode
        from toppra.constraint import ConstraintType, LinearConstraint
        from toppra.constraint.conic_constraint import ConicConstraint
        from toppra.interpolator import AbstractGeometricPath
        from toppra.solverwrapper import SolverWrapper
    except ImportError as exc:  # pragma: no cover - toppra is in requirements.txt
        raise ImportError("quatplan.time_optimal needs toppra (pip install toppra)") from exc
    return dict(TOPPRA=TOPPRA, ParameterizationAlgorithm=ParameterizationAlgorithm,
                ReturnCode=ParameterizationReturnCode, ConstraintType=ConstraintType,
                LinearConstraint=LinearConstraint, ConicConstraint=ConicConstraint,
                AbstractGeometricPath=AbstractGeometricPath, SolverWrapper=SolverWrapper)


class _GridRates:
    """One-sided path rates on the grid: ``w_s``, ``a_s`` of the segment that starts at (right)
    and ends at (left) every grid point. At the first point both are the right values, at the
    last both are the left values. No validation beyond :func:`_evaluate`."""

    def __init__(self, curve, ss):
        self.ss = ss
        self.w_right = _evaluate(curve, ss, 1, "right")
        self.w_left = _evaluate(curve, ss, 1, "left")
        self.a_right = _evaluate(curve, ss, 2, "right")
        self.a_left = _evaluate(curve, ss, 2, "left")
        self.w_left[0], self.a_left[0] = self.w_right[0], self.a_right[0]
        self.w_right[-1], self.a_right[-1] = self.w_left[-1], self.a_left[-1]
        # w_s inside every interval, at s_i + lam * Delta_i: shape (N, len(lam), 3)
        inner = ss[:-1, None] + _INNER[None, :] * np.diff(ss)[:, None]
        self.w_inner = _evaluate(curve, inner.ravel(), 1, "right").reshape(inner.shape + (3,))
        # a_s at the points of _ACCEL_INNER (a subset of _INNER): shape (N, len(_ACCEL_AT), 3)
        at = inner[:, _ACCEL_AT]
        self.a_inner = _evaluate(curve, at.ravel(), 2, "right").reshape(at.shape + (3,))

    def interval_peaks(self) -> np.ndarray:
        """The largest ``|w_s|`` of every grid interval (its ends and inner points), (N,)."""
        ends = np.maximum(np.linalg.norm(self.w_right[:-1], axis=-1),
                          np.linalg.norm(self.w_left[1:], axis=-1))
        return np.maximum(ends, np.linalg.norm(self.w_inner, axis=-1).max(axis=-1))

    def rescale(self, c: np.ndarray, sigma: np.ndarray) -> None:
        """Turn the rates into rates per unit of a new parameter ``sigma`` with
        ``ds / dsigma = c[i]`` on grid interval ``i``: ``w`` times ``c``, ``a`` times ``c^2``
        (each one-sided value with the ``c`` of its own interval)."""
        c_right = np.append(c, c[-1])   # the interval that starts at each grid point
        c_left = np.insert(c, 0, c[0])  # the interval that ends there
        self.w_right *= c_right[:, None]
        self.a_right *= (c_right**2)[:, None]
        self.w_left *= c_left[:, None]
        self.a_left *= (c_left**2)[:, None]
        self.w_inner *= c[:, None, None]
        self.a_inner *= (c**2)[:, None, None]
        self.ss = sigma


def _reparametrisation(rates, ss, knots, wmax):
    r"""The piecewise-linear reparametrisation under which the path is timed, and its stops.

    On segment ``j`` the new parameter ``sigma`` runs at ``ds / dsigma = c[j]``, so the path
    rate per unit of ``sigma`` is ``c[j] w_s``. At an interior knot where both one-sided rates
    are non-zero and point the same way (within :data:`KINK_ANGLE`), ``c`` is chosen so that
    ``|c w_s|`` is continuous there: ``c[j] |w_s^+| = c[j - 1] |w_s^-|``. The segments between
    two other knots form a chain with one free factor, set so that the chain's largest
    ``|c w_s|`` is ``wmax`` (the largest ``|w_s|`` of the path; ``c = 1`` on a chain that does
    not turn). No validation.

    Returns
    -------
    c : ndarray, shape (n - 1,)
        ``ds / dsigma`` of every segment.
    stop : ndarray of bool, shape (n - 2,)
        The interior knots where the direction of ``w_s`` jumps or exactly one side is zero.
    peak : ndarray, shape (n - 1,)
        The largest ``|w_s|`` of every segment on the grid (per unit of ``s``).
    """
    nseg = len(knots) - 1
    at = np.searchsorted(ss, knots[1:-1])  # the knots are grid points
    wl, wr = rates.w_left[at], rates.w_right[at]
    nl, nr = np.linalg.norm(wl, axis=-1), np.linalg.norm(wr, axis=-1)
    zl, zr = nl <= KINK_RTOL * wmax, nr <= KINK_RTOL * wmax
    angle = np.arctan2(np.linalg.norm(np.cross(wl, wr), axis=-1),
                       np.einsum("ij,ij->i", wl, wr))
    stop = (zl != zr) | (~zl & ~zr & (angle > KINK_ANGLE))
    link = ~zl & ~zr & ~stop
    step = np.log(np.where(link, nl, 1.0)) - np.log(np.where(link, nr, 1.0))
    logc = np.concatenate([[0.0], np.cumsum(step)])
    chain = np.concatenate([[0], np.cumsum(~link)])        # chain index of every segment
    first = np.concatenate([[0], np.flatnonzero(~link) + 1])
    logc -= logc[first][chain]                             # log c = 0 where a chain starts
    seg = np.clip(np.searchsorted(knots, ss[:-1], side="right") - 1, 0, nseg - 1)
    peak = np.zeros(nseg)
    np.maximum.at(peak, seg, rates.interval_peaks())
    # a segment that turns by no more than rounding (a held pose: |w_s| ~ 1e-17) does not set
    # its chain's scale: scaling noise up to wmax would squeeze the chain into nothing
    turning = peak > KINK_RTOL * wmax
    with np.errstate(divide="ignore"):
        top = np.full(chain[-1] + 1, -np.inf)
        np.maximum.at(top, chain, np.where(turning, logc + np.log(np.where(turning, peak, 1.0)),
                                           -np.inf))
    shift = np.where(np.isfinite(top), np.log(wmax) - top, 0.0)
    return np.exp(logc + shift[chain]), stop, peak


def _make_path_class(tp):
    class _AngularPath(tp["AbstractGeometricPath"]):
        """The orientation path as toppra sees it, in the parameter ``sigma`` of
        :func:`_reparametrisation` (``s = s_i + c_i (sigma - sigma_i)`` on grid interval ``i``):
        order 1 gives ``c w_s`` (N, 3), order 2 ``c^2 a_s`` (world frame, the segment that
        starts at a knot), order 0 the quaternions (N, 4) (an orientation has no global
        3-vector coordinates; toppra's constraints use orders 1, 2). The one-sided rates on
        the grid are in ``rates`` (per unit of ``sigma``)."""

        def __init__(self, curve, ss, sigma, c, rates):
            self.curve = curve
            self.ss, self.sigma, self.c = ss, sigma, c
            self._interval = np.array([sigma[0], sigma[-1]])
            self.rates = rates

        def to_s(self, sigma):
            """Curve parameters ``s`` (and the interval of each) of path parameters ``sigma``."""
            i = np.clip(np.searchsorted(self.sigma, sigma, side="right") - 1, 0, len(self.c) - 1)
            s = np.take(self.ss, i) + (sigma - np.take(self.sigma, i)) * np.take(self.c, i)
            return np.clip(s, np.take(self.ss, i), np.take(self.ss, i + 1)), i

        def __call__(self, path_positions, order=0):
            sig = np.asarray(path_positions, dtype=float)
            scalar = sig.ndim == 0
            s, i = self.to_s(np.atleast_1d(sig))
            if order == 0:
                out = self.curve(s)
            else:
                out = _evaluate(self.curve, s, order, "right") * (np.take(self.c, i)
                                                                  ** order)[:, None]
            return out[0] if scalar else out

        @property
        def dof(self):
            return 3

        @property
        def path_interval(self):
            return self._interval

    return _AngularPath


# -------------------------------------------------------------------------- constraints ----

def _speed_bounds(rates, W, per_axis, kinks, x_cap):
    """Upper bounds of ``x = s'^2`` from the velocity limit: at every grid point (both sides;
    0 at kinks), shape (N+1,), and at the points :data:`_INNER` inside every interval, shape
    (N, len(_INNER)). ``x_cap`` (N,): the cap of every interval (the held-pose cap); a grid
    point has the larger cap of its two intervals."""
    def r2(w):
        if per_axis:
            return np.max((w / W) ** 2, axis=-1)
        return np.einsum("...i,...i->...", w, w) / W**2

    cap = np.maximum(np.append(x_cap, x_cap[-1]), np.insert(x_cap, 0, x_cap[0]))
    xmax = np.minimum(cap, 1.0 / np.maximum(np.maximum(r2(rates.w_right), r2(rates.w_left)),
                                            1.0 / cap))
    # rest at a kink: x <= 1e-12 rather than x <= 0, since an exact point set trips toppra's
    # seidel LP on rounding (lower bound 1e-16 above the upper); the speed is set to 0 after
    xmax[kinks] = _KINK_X
    xin = np.minimum(x_cap[:, None], 1.0 / np.maximum(r2(rates.w_inner), 1.0 / x_cap[:, None]))
    return xmax, xin


def _acceleration_rows(rates, deltas):
    """Coefficients of the angular acceleration at both ends of each grid interval and at the
    points :data:`_ACCEL_INNER` inside it, linear in the stage variables ``(u, x)`` of the
    interval's start: ``alpha_start = w u + a x``, ``alpha(lam) = (w(lam) + 2 lam Delta
    a(lam)) u + a(lam) x`` inside (``x`` there is ``x + 2 lam Delta u``), and ``alpha_end`` the
    same with ``lam = 1`` and the left-sided values at the end. Returns ``(Mu, Mx)``, each
    (N+1, 2 + len(_ACCEL_INNER), 3); the last grid point has no interval, and all of its rows
    are its own (left) values."""
    n1 = len(rates.ss)
    k = len(_ACCEL_INNER)
    mu = np.empty((n1, 2 + k, 3))
    mx = np.empty((n1, 2 + k, 3))
    mu[:, 0] = rates.w_right
    mx[:, 0] = rates.a_right
    mu[:-1, 1] = rates.w_left[1:] + 2.0 * deltas[:, None] * rates.a_left[1:]
    mx[:-1, 1] = rates.a_left[1:]
    if k:
        lam = (2.0 * deltas[:, None] * _ACCEL_INNER[None, :])[..., None]
        mu[:-1, 2:] = rates.w_inner[:, _ACCEL_AT] + lam * rates.a_inner
        mx[:-1, 2:] = rates.a_inner
    mu[-1], mx[-1] = rates.w_left[-1], rates.a_left[-1]
    return mu, mx


def _make_constraint_classes(tp):
    class _SpeedLimit(tp["LinearConstraint"]):
        """The velocity limit as bounds on ``x = s'^2``: ``x <= xmax[i]`` at every grid point
        (toppra's direct x-bound; it also holds the held-pose cap and the kink stops), and
        ``x + 2 lam Delta u <= xin[i, j]`` at the points ``s_i + lam_j Delta`` inside every
        interval (between grid points ``x`` is linear in ``s``, so these are the bounds there;
        linear rows ``F (a u + b x + c) <= g`` with ``a = 2 lam Delta``, ``b = 1``, ``c = 0``,
        ``F = I``)."""

        def __init__(self, xmax, xin):
            super().__init__()
            self.xmax, self.xin = xmax, xin
            self.dof = 3
            self._format_string = "    angular velocity limit as bounds on x = s'^2\n"

        def compute_constraint_params(self, path, gridpoints):
            n1, k = len(gridpoints), self.xin.shape[1]
            a = np.zeros((n1, k))
            a[:-1] = 2.0 * np.diff(gridpoints)[:, None] * _INNER[None, :]
            b = np.ones((n1, k))
            c = np.zeros((n1, k))
            F = np.broadcast_to(np.eye(k), (n1, k, k))
            g = np.vstack([self.xin, np.full((1, k), self.xmax[-1])])
            xbound = np.zeros((n1, 2))
            xbound[:, 1] = self.xmax
            return a, b, c, F, g, None, xbound

    class _BoxAcceleration(tp["LinearConstraint"]):
        """``|alpha_k| <= A_k`` at both ends of every interval (linear; toppra's canonical
        ``F (a u + b x + c) <= g`` with one identical ``F``)."""

        def __init__(self, A):
            super().__init__()
            self.A = A
            self.dof = 3
            self.identical = True
            self._format_string = "    per-axis angular acceleration limit\n"

        def compute_constraint_params(self, path, gridpoints):
            mu, mx = _acceleration_rows(path.rates, np.diff(gridpoints))
            m = mu.shape[1] * 3
            a = mu.reshape(len(gridpoints), m)
            b = mx.reshape(len(gridpoints), m)
            c = np.zeros_like(a)
            F = np.vstack([np.eye(m), -np.eye(m)])
            g = np.tile(self.A, 2 * mu.shape[1])
            return a, b, c, F, g, None, None

    class _NormAcceleration(tp["ConicConstraint"]):
        """``||w u + a x||_2 <= A`` at both ends of every interval, in toppra's canonical conic
        form ``a u + b x + c + ||P^T [u, x, 1]||_2 <= 0`` with ``a = b = 0``, ``c = -A`` and
        ``P^T = [w, a, 0]`` (columns)."""

        def __init__(self, A):
            super().__init__()
            self.A = float(A)
            self.dof = 3
            self._format_string = "    angular acceleration norm limit (second-order cone)\n"

        def compute_constraint_params(self, path, gridpoints):
            mu, mx = _acceleration_rows(path.rates, np.diff(gridpoints))
            n1, k = mu.shape[:2]
            a = np.zeros((n1, k))
            b = np.zeros((n1, k))
            c = np.full((n1, k), -self.A)
            P = np.zeros((n1, k, 3, 3))
            P[:, :, 0, :] = mu
            P[:, :, 1, :] = mx
            return a, b, c, P, None, None

    return _SpeedLimit, _BoxAcceleration, _NormAcceleration


def _scale_rows(G, h, cones: bool):
    """Divide each row of ``G z <= h`` (or each cone: a group of 4 rows) by its largest
    coefficient. ``G``: (n, rows, 2) or (n, cones, 4, 2); ``h`` without the last axis."""
    if cones:
        size = np.maximum(np.abs(G).max(axis=(-2, -1)), np.abs(h).max(axis=-1))[..., None]
    else:
        size = np.maximum(np.abs(G).max(axis=-1), np.abs(h))
    size = np.where(size > 0, size, 1.0)
    return G / size[..., None], h / size


def _rescale_stage(G, h, n_linear):
    """One stage of ``h - G z`` in (R+^l x Q^4 x ...): each linear row, and each cone (4 rows),
    divided by its largest coefficient (of ``G`` and ``h``)."""
    size = np.maximum(np.abs(G).max(axis=-1), np.abs(h))
    cones = size[n_linear:].reshape(-1, 4)
    size[n_linear:] = np.repeat(cones.max(axis=-1), 4)
    size = np.where(size > 0, size, 1.0)
    return G / size[:, None], h / size


def _make_ecos_wrapper(tp):
    import ecos
    import scipy.sparse

    linear = tp["ConstraintType"].CanonicalLinear
    conic = tp["ConstraintType"].CanonicalConic

    class _EcosWrapper(tp["SolverWrapper"]):
        """Stage problems with canonical linear and conic constraints, solved by ECOS.

        ``min g . (u, x)`` subject to the stage's constraints, ``x_min <= x <= x_max`` and
        ``x_next_min <= x + 2 Delta u <= x_next_max`` (bounds given as NaN are absent). The rows
        of all stages are built once in ``__init__``; a call assembles one stage.
        """

        def __init__(self, constraint_list, path, path_discretization):
            super().__init__(constraint_list, path, path_discretization)
            n1 = self.N + 1
            self._xlo = np.zeros(n1)
            self._xhi = np.full(n1, np.inf)
            lin_G, lin_h, cone_G, cone_h = [], [], [], []
            for cons, params in zip(self.constraints, self.params, strict=True):
                kind = cons.get_constraint_type()
                if kind == linear:
                    a, b, c, F, g, ubound, xbound = params
                    if a is not None:
                        Fs = np.broadcast_to(F, (n1,) + F.shape) if cons.identical else F
                        gs = np.broadcast_to(g, (n1,) + g.shape) if cons.identical else g
                        G = np.stack([np.einsum("nkm,nm->nk", Fs, a),
                                      np.einsum("nkm,nm->nk", Fs, b)], axis=-1)
                        lin_G.append(G)
                        lin_h.append(gs - np.einsum("nkm,nm->nk", Fs, c))
                elif kind == conic:
                    a, b, c, P, ubound, xbound = params
                    # a u + b x + c + ||P^T [u, x, 1]|| <= 0 as ECOS's h - G z in Q^4, z = (u, x)
                    Pt = np.swapaxes(P, -1, -2)                       # (n1, m, 3, 3)
                    G = np.empty(P.shape[:2] + (4, 2))
                    h = np.empty(P.shape[:2] + (4,))
                    G[..., 0, 0], G[..., 0, 1], h[..., 0] = a, b, -c
                    G[..., 1:, :] = -Pt[..., :2]
                    h[..., 1:] = Pt[..., 2]
                    cone_G.append(G.reshape(n1, -1, 2))
                    cone_h.append(h.reshape(n1, -1))
                else:  # pragma: no cover - only the two canonical kinds exist
                    raise NotImplementedError(f"constraint type {kind}")
                if ubound is not None:
                    lin_G.append(np.broadcast_to([[[1.0, 0.0], [-1.0, 0.0]]], (n1, 2, 2)))
                    lin_h.append(np.stack([ubound[:, 1], -ubound[:, 0]], axis=-1))
                if xbound is not None:
                    self._xlo = np.maximum(self._xlo, xbound[:, 0])
                    self._xhi = np.minimum(self._xhi, xbound[:, 1])
            self._lin_G = np.concatenate(lin_G, axis=1) if lin_G else np.zeros((n1, 0, 2))
            self._lin_h = np.concatenate(lin_h, axis=1) if lin_h else np.zeros((n1, 0))
            self._cone_G = np.concatenate(cone_G, axis=1) if cone_G else np.zeros((n1, 0, 2))
            self._cone_h = np.concatenate(cone_h, axis=1) if cone_h else np.zeros((n1, 0))
            m = self._cone_h.shape[1] // 4
            self._cone_G = self._cone_G.reshape(n1, m, 4, 2)
            self._cone_h = self._cone_h.reshape(n1, m, 4)
            # Scaling, for the interior-point solver: each row (each cone) divided by its size,
            # and u replaced by v = 2 Delta u (then x_next = x + v; u itself can be far larger
            # than x where the acceleration limit is loose)
            self._lin_G, self._lin_h = _scale_rows(self._lin_G, self._lin_h, cones=False)
            self._cone_G, self._cone_h = _scale_rows(self._cone_G, self._cone_h, cones=True)
            self._kappa = 2.0 * np.append(self.deltas, self.deltas[-1])
            # A cone without variables (zero rows: the path does not turn there) is a constant
            # condition: leave it out when it holds (interior-point solvers stall on such
            # cones), and make the stage infeasible when it does not.
            constant = ~self._cone_G.any(axis=(2, 3))
            holds = self._cone_h[..., 0] >= np.linalg.norm(self._cone_h[..., 1:], axis=-1)
            self._cone_keep = ~constant
            self._stage_infeasible = (constant & ~holds).any(axis=1)
            # the first row of every cone (its "t") free of (u, x): then, with x given, each cone
            # is an interval of u (the only kind of cone this module builds)
            self._t_free = not self._cone_G[:, :, 0, :].any()
            if self._t_free:
                self._setup_exact()
            self._csc = scipy.sparse.csc_matrix
            self._solve = ecos.solve

        def solve_stagewise_optim(self, i, H, g, x_min, x_max, x_next_min, x_next_max):
            if H is not None and np.any(H):
                raise NotImplementedError("quadratic stage objectives are not supported")
            fail = np.full(2, np.nan)
            lo = self._xlo[i] if np.isnan(x_min) else max(self._xlo[i], x_min)
            hi = self._xhi[i] if np.isnan(x_max) else min(self._xhi[i], x_max)
            if lo > hi or self._stage_infeasible[i]:
                return fail
            g = np.array(g, float)[:2]
            x_objective = abs(g[0]) <= 1e-6 * abs(g[1])
            if self._t_free:
                if lo == hi:
                    # x given (toppra's forward pass): a problem in u alone, solved exactly
                    u = self._feasible_u(i, lo, x_next_min, x_next_max, g[0])
                    return fail if u is None else np.array([u, lo])
                if x_objective:
                    # "max x" or "min x" (toppra's controllable sets): the bound itself, when it
                    # is feasible (the common case: a velocity bound, or rest)
                    x = hi if g[1] < 0 else lo
                    u = self._feasible_u(i, x, x_next_min, x_next_max, 0.0)
                    if u is not None:
                        return np.array([u, x])
            z = self._solve_ecos(i, g, lo, hi, x_next_min, x_next_max, x_objective)
            if not (self._t_free and x_objective):
                return fail if z is None else z
            upward = g[1] < 0  # max x
            if z is not None:
                # the interior-point optimum can be outside the feasible set by the solver's
                # tolerance, enough for the exact forward pass to find no u: move it inside
                x, step = z[1], 1e-10 * max(abs(z[1]), 1e-300)
                for _ in range(12):
                    u = self._feasible_u(i, x, x_next_min, x_next_max, 0.0)
                    if u is not None:
                        return np.array([u, x])
                    x = min(max(x - step if upward else x + step, lo), hi)
                    step *= 4.0
            # ECOS failed (a stage whose next x is pinned, as at a rest end, has no interior):
            # bisect for the bound of the feasible interval of x, with the exact test
            return self._bisect_x(i, lo, hi, x_next_min, x_next_max, upward)

        def _bisect_x(self, i, lo, hi, x_next_min, x_next_max, upward):
            """The largest (``upward``) or smallest feasible ``x`` of stage ``i`` in
            ``[lo, hi]`` by bisection with :meth:`_u_interval` (the feasible ``x`` form an
            interval: the stage's feasible set is convex); ``(u, x)``, or NaN if no ``x`` of a
            few candidates is feasible."""
            top = hi if np.isfinite(hi) else max(1.0, 2.0 * lo)
            cands = np.concatenate([[lo, top], lo + (top - lo) * np.geomspace(1e-12, 1.0, 25)])
            inside = None
            for x in (cands[::-1] if upward else cands):
                if self._u_interval(i, x, x_next_min, x_next_max) is not None:
                    inside = x
                    break
            if inside is None:
                return np.full(2, np.nan)
            a, b = (inside, top) if upward else (lo, inside)   # the feasible end is inside
            for _ in range(200):
                if b - a <= 1e-13 * max(abs(a), abs(b), 1e-300):
                    break
                mid = 0.5 * (a + b)
                ok = self._u_interval(i, mid, x_next_min, x_next_max) is not None
                if ok == upward:
                    a = mid
                else:
                    b = mid
            x = a if upward else b
            return np.array([self._feasible_u(i, x, x_next_min, x_next_max, 0.0), x])

        def _solve_ecos(self, i, g, lo, hi, x_next_min, x_next_max, x_objective):
            """Stage ``i`` by ECOS: ``(u, x)``, or None if ECOS fails."""
            rows, rhs = [[0.0, -1.0]], [-lo]
            if np.isfinite(hi):
                rows.append([0.0, 1.0])
                rhs.append(hi)
            if i < self.N:
                d2 = 2.0 * self.deltas[i]
                if not np.isnan(x_next_min):
                    rows.append([-d2, -1.0])
                    rhs.append(-x_next_min)
                if not np.isnan(x_next_max):
                    rows.append([d2, 1.0])
                    rhs.append(x_next_max)
            keep = self._cone_keep[i]
            G = np.vstack([np.array(rows), self._lin_G[i], self._cone_G[i][keep].reshape(-1, 2)])
            h = np.concatenate([rhs, self._lin_h[i], self._cone_h[i][keep].ravel()])
            dims = {"l": len(rows) + self._lin_h.shape[1], "q": [4] * int(keep.sum())}
            g = g.copy()
            if x_objective:
                # toppra adds 1e-9 u to "max x" / "min x" only to break ties between equally
                # good u; the x it reads back is the same without it, and ECOS stalls on the
                # near-degenerate objective (where the path does not turn, u is free)
                g[0] = 0.0
            # variables y = (2 Delta u, x) / X with X = max(1, the next stage's largest x):
            # of order 1 where the path speed is far above the reference speed too (x of order
            # 1 is the reference; an interior-point solver stalls on a stage with x in
            # [0, 1e6] and its optimum near 0)
            X = 1.0
            if i < self.N and np.isfinite(x_next_max):
                X = max(X, x_next_max)
            kappa = self._kappa[i]
            G[:, 0] *= X / kappa
            G[:, 1] *= X
            g[0] *= X / kappa
            g[1] *= X
            g /= max(np.abs(g).max(), 1e-300)
            G, h = _rescale_stage(G, h, dims["l"])
            rows = len(h)
            columns = (G.T.ravel(), np.tile(np.arange(rows), 2), np.array([0, rows, 2 * rows]))
            csc = self._csc(columns, shape=(rows, 2))
            res = self._solve(g, csc, h, dims, verbose=False)
            if res["info"]["exitFlag"] not in (0, 10):  # optimal, or optimal to reduced accuracy
                return None
            z = np.array(res["x"], float) * X
            z[0] /= kappa
            z[1] = min(max(z[1], lo), hi)  # an interior-point solution may sit just outside
            return z

        def _setup_exact(self):
            """Coefficients of the exact stage solution with ``x`` given (:meth:`_u_interval`),
            for all stages at once. A linear row ``a u + b x <= h`` bounds ``u`` by
            ``(h - b x) / a``; a cone ``t >= ||y0 - y1 u||`` with ``y0 = q - p x`` holds between
            the roots of ``a2 u^2 - 2 (B0 - B1 x) u - (C0 + C1 x + C2 x^2)``. A constant cone
            that holds is left out (zero coefficients, ``C0 = 1``)."""
            a, b, h = self._lin_G[..., 0], self._lin_G[..., 1], self._lin_h
            self._ex_a = a
            with np.errstate(divide="ignore"):
                self._ex_inv_a = np.where(a != 0, 1.0 / np.where(a != 0, a, 1.0), 0.0)
            self._ex_b, self._ex_h = b, h
            self._ex_pos, self._ex_neg, self._ex_zero = a > 0, a < 0, a == 0
            keep = self._cone_keep
            t0 = self._cone_h[..., 0]
            q = self._cone_h[..., 1:]
            pp = self._cone_G[..., 1:, 1]
            y1 = self._cone_G[..., 1:, 0]
            dot = lambda m, n: np.einsum("...j,...j->...", m, n)  # noqa: E731
            self._ex_a2 = np.where(keep, dot(y1, y1), 0.0)
            self._ex_B0 = np.where(keep, dot(q, y1), 0.0)
            self._ex_B1 = np.where(keep, dot(pp, y1), 0.0)
            self._ex_C0 = np.where(keep, t0**2 - dot(q, q), 1.0)
            self._ex_C1 = np.where(keep, 2.0 * dot(q, pp), 0.0)
            self._ex_C2 = np.where(keep, -dot(pp, pp), 0.0)
            self._ex_t2 = np.where(keep, t0**2, 1.0)
            self._ex_flat = self._ex_a2 <= 1e-300
            self._ex_cones = bool(keep.any())

        def _u_interval(self, i, x, x_next_min, x_next_max):
            """The values of ``u`` that meet stage ``i``'s constraints with ``x`` given, as
            ``(u_lo, u_hi)``, or None: every linear row and every cone is an interval of ``u``
            (:meth:`_setup_exact`), intersected exactly. Rows are scaled to order 1; a
            violation up to :data:`_FEAS_TOL` counts as met."""
            r = self._ex_h[i] - self._ex_b[i] * x
            if r.size:
                if r.min() < 0.0:
                    if _MIN(r, where=self._ex_zero[i], initial=0.0) < -_FEAS_TOL:
                        return None
                    r = np.where(r > -_FEAS_TOL, np.maximum(r, 0.0), r)
                bound = r * self._ex_inv_a[i]
                u_lo = _MAX(bound, where=self._ex_neg[i], initial=-np.inf)
                u_hi = _MIN(bound, where=self._ex_pos[i], initial=np.inf)
            else:
                u_lo, u_hi = -np.inf, np.inf
            if i < self.N:
                d2 = 2.0 * self.deltas[i]
                if not np.isnan(x_next_min):
                    u_lo = max(u_lo, (x_next_min - x) / d2)
                if not np.isnan(x_next_max):
                    u_hi = min(u_hi, (x_next_max - x) / d2)
            if self._ex_cones:
                a2 = self._ex_a2[i]
                b = self._ex_B0[i] - self._ex_B1[i] * x
                c = self._ex_C0[i] + (self._ex_C1[i] + self._ex_C2[i] * x) * x
                disc = b * b + a2 * c
                if disc.min() < 0.0 or c.min() < 0.0:
                    flat = self._ex_flat[i]
                    if _MIN(c, where=flat, initial=0.0) < -_FEAS_TOL * _MAX(
                            self._ex_t2[i], where=flat, initial=1.0):
                        return None
                    if _MIN(disc + _FEAS_TOL * (b * b + a2 * self._ex_t2[i]), where=~flat,
                              initial=0.0) < 0.0:
                        return None
                    disc = np.maximum(disc, 0.0)
                root = np.sqrt(disc)
                far = np.where(b >= 0, b + root, b - root)   # the root without cancellation
                live = ~self._ex_flat[i]
                near = np.divide(-c, far, out=np.zeros_like(c), where=far != 0)  # -c/a2 / far
                far = np.divide(far, a2, out=np.zeros_like(c), where=live)
                u_lo = max(u_lo, _MAX(np.minimum(far, near), where=live, initial=-np.inf))
                u_hi = min(u_hi, _MIN(np.maximum(far, near), where=live, initial=np.inf))
            if u_lo > u_hi:
                if u_lo - u_hi > _FEAS_TOL * max(1.0, abs(u_lo), abs(u_hi)):
                    return None
                u_lo = u_hi = 0.5 * (u_lo + u_hi)
            return u_lo, u_hi

        def _feasible_u(self, i, x, x_next_min, x_next_max, g0):
            """A feasible ``u`` with ``x`` given (the one that minimises ``g0 u``), or None."""
            interval = self._u_interval(i, x, x_next_min, x_next_max)
            if interval is None:
                return None
            u_lo, u_hi = interval
            u = u_lo if g0 > 0 else u_hi
            if not np.isfinite(u):
                u = u_hi if np.isfinite(u_hi) else u_lo
            if not np.isfinite(u):
                u = 0.0 if u_lo <= 0.0 <= u_hi else None
            return u

    return _EcosWrapper


def _make_toppra_ecos(tp):
    wrapper = _make_ecos_wrapper(tp)

    class _ToppraEcos(tp["TOPPRA"]):
        """toppra's TOPPRA with our ECOS wrapper. TOPPRA's own constructor selects a wrapper by
        name, and toppra 0.6.10 reports ECOS unavailable; so the base constructor sets up the
        grid and the parametriser, and the wrapper is attached here. The algorithm (controllable
        sets, forward pass) is TOPPRA's, unchanged."""

        def __init__(self, constraint_list, path, gridpoints):
            tp["ParameterizationAlgorithm"].__init__(self, constraint_list, path,
                                                     gridpoints=gridpoints,
                                                     parametrizer="ParametrizeConstAccel")
            self.solver_wrapper = wrapper(constraint_list, path, gridpoints)

    return _ToppraEcos


# ------------------------------------------------------------------------------- motion ----

class Motion:
    r"""A timed traversal ``q(s(t))`` of a curve's path, ``t`` in ``[0, duration]`` seconds.

    Built by :func:`time_optimal`. Between the points of its grid the path acceleration
    :math:`\ddot s` is constant (toppra's constant-acceleration parametrisation, applied to
    the reparametrised path of :func:`time_optimal`, which is linear in ``s`` on every grid
    interval).

    Attributes
    ----------
    duration : float
        Seconds from the first key to the last.
    curve
        The curve whose path is traversed.
    grid : ndarray, shape (m,)
        Path parameters of the grid (they include the curve's knots).
    grid_times : ndarray, shape (m,)
        The times at which the motion passes them.
    grid_speed : ndarray, shape (m,)
        The path speed :math:`\dot s` there (per second). At a knot where the curve's rate
        :math:`|w_s|` jumps and its direction does not, :math:`\dot s` jumps by the inverse
        ratio (the angular velocity :math:`w_s \dot s` is continuous): this is the value just
        after the knot (of the grid interval that starts there; at the last point, just
        before). It is 0 where the motion stops.
    """

    def __init__(self, curve, grid, speed, scale=None):
        self.curve = curve
        self.grid = np.asarray(grid, float)
        speed = np.asarray(speed, float)
        ds = np.diff(self.grid)
        # speed: of the timed parameter sigma, with ds/dsigma = scale on every grid interval;
        # v0, v1: ds/dt at the start and at the end of every interval
        scale = np.ones(len(ds)) if scale is None else np.asarray(scale, float)
        self._scale, self._path_speed = scale, speed
        self._v0 = scale * speed[:-1]
        self._v1 = scale * speed[1:]
        self.grid_speed = np.append(self._v0, self._v1[-1])
        self._accel = (self._v1**2 - self._v0**2) / (2.0 * ds)
        self.grid_times = np.concatenate([[0.0], np.cumsum(2.0 * ds / (self._v0 + self._v1))])
        self.duration = float(self.grid_times[-1])

    def __repr__(self):
        return f"Motion(duration={self.duration:.6g} s, {len(self.grid)} grid points)"

    def _locate(self, t):
        t = check_parameter(t, "t", 0.0, self.duration)
        flat = t.ravel()
        i = np.searchsorted(self.grid_times, flat, side="right") - 1
        np.clip(i, 0, len(self.grid) - 2, out=i)
        dt = flat - np.take(self.grid_times, i)
        v0 = np.take(self._v0, i)
        acc = np.take(self._accel, i)
        s = np.take(self.grid, i) + dt * v0 + 0.5 * acc * dt**2
        s = np.clip(s, np.take(self.grid, i), np.take(self.grid, i + 1))
        sd = np.maximum(v0 + acc * dt, 0.0)
        return t.shape, i, s, sd, acc

    def path_parameter(self, t):
        r"""The path parameter and its time derivatives at times ``t``.

        Parameters
        ----------
        t : float or array-like
            Seconds in ``[0, duration]``.

        Returns
        -------
        s, s_dot, s_ddot : ndarray, each of shape t.shape
            :math:`s(t)` in ``curve.domain`` (the curve's own parameter), :math:`\dot s` (per
            second) and :math:`\ddot s` (per second squared); on a grid point, the values of
            the interval that starts there (:math:`\dot s` jumps at a knot where
            :math:`|w_s|` does, see :attr:`grid_speed`).
        """
        shape, _, s, sd, acc = self._locate(t)
        return s.reshape(shape), sd.reshape(shape), acc.reshape(shape)

    def __call__(self, t, order=0):
        r"""Evaluate the motion at times ``t``.

        Parameters
        ----------
        t : float or array-like
            Seconds in ``[0, duration]``.
        order : {0, 1, 2}
            0: unit quaternions ``(w, x, y, z)`` on the curve's path, shape t.shape + (4,);
            1: world-frame angular velocity :math:`w_s \dot s` (rad/s), shape t.shape + (3,);
            2: world-frame angular acceleration :math:`w_s \ddot s + a_s \dot s^2` (rad/s^2).

        Returns
        -------
        ndarray
        """
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
        shape, i, s, sd, acc = self._locate(t)
        if order == 0:
            q = np.asarray(self.curve(s), float)
            return q.reshape(shape + (4,))
        # a sample on the far end of its interval belongs to that interval's segment (left side)
        at_end = s >= np.take(self.grid, i + 1)
        out = np.empty(s.shape + (3,))
        for side, mask in (("right", ~at_end), ("left", at_end)):
            if not mask.any():
                continue
            w = np.asarray(self.curve(s[mask], 1, frame="world", side=side), float)
            if order == 1:
                out[mask] = w * sd[mask, None]
            else:
                a = np.asarray(self.curve(s[mask], 2, frame="world", side=side), float)
                out[mask] = w * acc[mask, None] + a * (sd[mask] ** 2)[:, None]
        return out.reshape(shape + (3,))


# ------------------------------------------------------------------------------ the API ----

def time_optimal(curve, omega_max, alpha_max, *, per_axis=False, grid=None) -> Motion:
    r"""The fastest rest-to-rest traversal of a curve's path within angular velocity and
    acceleration limits (TOPP-RA, by toppra).

    Parameters
    ----------
    curve : quatplan.Curve or compatible
        The path to time: a :class:`quatplan.Curve`, or anything with
        ``curve(u, order=0, frame="world", side="right")`` (quaternions (N, 4)
        for order 0, world angular velocity / acceleration per unit of ``u`` (N, 3) for orders
        1 / 2, one-sided at knots by ``side``), ``curve.domain`` ``(lo, hi)`` and
        ``curve.knots`` (n,).
    omega_max : float or array-like
        Angular velocity limit (rad/s): on the Euclidean norm of the world-frame angular
        velocity; with ``per_axis=True`` on each world component (a number, or 3 numbers).
    alpha_max : float or array-like
        Angular acceleration limit (rad/s^2), in the same way.
    per_axis : bool, default False
        Box limits on the three world components instead of limits on the norm.
    grid : int or array-like, optional
        The path-parameter grid of the discretisation. Default: ``max(400, 40 (n - 1))``
        intervals, at least 40 in each of the ``n - 1`` segments. An int: that many intervals
        spread over the segments by their length. An array: those parameters (from ``lo`` to
        ``hi``, increasing); the knots are added to any grid.

    Returns
    -------
    Motion
        ``motion.duration`` (s), ``motion(t, order)``, ``motion.path_parameter(t)`` (the
        curve's own parameter ``s`` in ``curve.domain`` and its time derivatives).

    Raises
    ------
    ValueError
        A bad argument (named in the message), a curve that does not turn at all, or a problem
        toppra could not solve.

    Notes
    -----
    With :math:`x = \dot s^2`, :math:`u = \ddot s`, the angular velocity is
    :math:`w_s \dot s` and the acceleration :math:`w_s u + a_s x`; see the module docstring
    for the constraints handed to toppra. Properties of the result:

    - What is timed is the curve's path, not its parametrisation: at a knot where
      :math:`|w_s|` jumps but its direction does not (SQUAD given uneven key times), the
      motion does not stop; :math:`\dot s` jumps there by the inverse ratio, so the angular
      velocity is continuous (the module docstring says how). ``Curve(keys, "squad",
      times=...)`` and ``Curve(keys, "squad")`` are the same path and get the same duration,
      up to the grid error.
    - At a knot where the direction of :math:`w_s` jumps (a SLERP kink: an angle above
      :data:`KINK_ANGLE`), or where one side has :math:`w_s = 0` (below :data:`KINK_RTOL`)
      and the other not, the motion comes to rest: a velocity jump at non-zero speed needs an
      infinite acceleration.
    - The limits are enforced on the grid: the acceleration at both ends and at 15 points inside
      each interval, the velocity at both sides of every grid point and at 15 points inside
      each interval. Between those points the motion has constant :math:`\ddot s`, and the
      limits hold up to the discretisation error. Measured by dense sampling (17 samples per
      grid interval) with the default grid, on every method of :data:`quatplan.METHODS` on
      the paper's keys, the 7-pose weld seam with and without its times and 20 random key sets
      of 2-8 keys (half with random times), and the seam with a held pose, norm and per-axis
      limits with ``omega_max`` / ``alpha_max`` of 0.1 / 10, 1 / 2, 3 / 1 and 10 / 0.1 (1152
      calls): at most 0.05% above the velocity limit and 0.012% above the acceleration limit
      (the worst: ``"c2"``, whose path is at rest at its ends, so the path speed there is
      high); through a hold with the limits 1 / 2, ``"c2"`` reaches 0.45%. With key intervals
      spread over four decades (0.01 to 100 s), up to 0.6%: pass a finer ``grid`` where that
      matters.
    - The duration is that of the optimum on the grid: above the continuous optimum by
      O(grid step), 0.2% on the paper's example with the default grid (0.4% for ``"c2"``;
      first-order convergence; pass a finer ``grid`` for less).
    - Where :math:`w_s = 0` over a stretch (a held pose), the path speed is capped
      (:data:`SPEED_CAP`), so that stretch takes a short, finite time.
    - Kinks are looked for at knots only: the curve's rates must be continuous inside its
      segments.

    Examples
    --------
    A rotation by 90 degrees about z, 1 rad/s and 2 rad/s^2: a trapezoidal speed profile of
    pi/2 / 1 + 1 / 2 = 2.0708 s.

    >>> import numpy as np, quatplan as qp
    >>> keys = np.array([[1.0, 0, 0, 0], qp.from_axis_angle((0, 0, 1), np.pi / 2)])
    >>> motion = qp.time_optimal(qp.Curve(keys, "slerp"), 1.0, 2.0)
    >>> round(motion.duration, 4)
    2.0708
    >>> float(np.linalg.norm(motion(motion.duration / 2, 1))).__round__(6)  # cruising at W
    1.0
    """
    lo, hi, knots = _check_curve(curve)
    _check_flag(per_axis, "per_axis")
    W = _check_limit(omega_max, "omega_max", per_axis)
    A = _check_limit(alpha_max, "alpha_max", per_axis)
    ss = _make_grid(lo, hi, knots, grid)
    return _time_optimal(curve, knots, ss, W, A, per_axis)


class _Problem:
    """The timing problem as handed to toppra (built by :func:`_setup`): ``tp`` (toppra's
    names), ``path`` (in ``sigma``), ``constraints``, ``sigma`` (the grid in ``sigma``),
    ``c`` (``ds/dsigma`` of every grid interval), ``kinks`` (grid points where the motion
    stops) and ``T`` (seconds per internal time unit)."""

    def __init__(self, **fields):
        self.__dict__.update(fields)


def _time_optimal(curve, knots, ss, W, A, per_axis, solver=None):
    """:func:`time_optimal` after validation. ``solver``: "seidel" (toppra's LP wrapper; linear
    limits only) or "ecos" (our conic wrapper); default: for per-axis limits seidel, and ecos
    if seidel fails; else ecos."""
    pb = _setup(curve, knots, ss, W, A, per_axis)
    tp = pb.tp
    # per-axis limits: toppra's seidel LP first (fast), our wrapper if it fails (seidel has
    # absolute tolerances, and fails on stages whose x is far above the reference)
    solvers = [solver] if solver else (["seidel", "ecos"] if per_axis else ["ecos"])
    for name in solvers:
        data = _run_toppra(tp, name, pb.constraints, pb.path, pb.sigma)
        if data.return_code == tp["ReturnCode"].Ok and data.sd_vec is not None \
                and np.all(np.isfinite(data.sd_vec)):
            break
    else:
        raise ValueError(f"toppra could not time the path ({data.return_code}) with the limits "
                         f"omega_max={_fmt(W)}, alpha_max={_fmt(A)}: the problem is infeasible "
                         "or badly conditioned for the solver (try another grid)")
    speed = np.asarray(data.sd_vec, float) / pb.T
    speed[pb.kinks] = 0.0  # was at most sqrt(_KINK_X) in internal units
    still = (speed[:-1] <= 0) & (speed[1:] <= 0)
    if still.any():
        j = int(np.argmax(still))
        raise ValueError(f"grid is too coarse: the motion is at rest at both ends of the grid "
                         f"interval [{ss[j]:g}, {ss[j + 1]:g}] (a stop at a kink or an end on "
                         "each side), so it cannot cross it; add grid points inside")
    return Motion(curve, ss, speed, pb.c)


def _setup(curve, knots, ss, W, A, per_axis) -> _Problem:
    """The reparametrised path and its constraints on the grid ``ss`` (no validation)."""
    rates = _GridRates(curve, ss)
    wmax = max(np.linalg.norm(rates.w_right, axis=-1).max(),
               np.linalg.norm(rates.w_left, axis=-1).max())
    if wmax * (ss[-1] - ss[0]) < STILL_ANGLE:
        raise ValueError(f"curve does not turn (it turns by less than {STILL_ANGLE:g} rad in "
                         "all): there is nothing to time")

    # the path is timed in sigma, with ds/dsigma = c on each segment so that |w_sigma| is
    # continuous wherever the direction of w_s is: only a change of direction is a kink
    c_seg, stop, peak = _reparametrisation(rates, ss, knots, wmax)
    seg = np.clip(np.searchsorted(knots, ss[:-1], side="right") - 1, 0, len(knots) - 2)
    c = c_seg[seg]                                   # ds/dsigma of every grid interval
    sigma = np.concatenate([[0.0], np.cumsum(np.diff(ss) / c)])
    rates.rescale(c, sigma)
    kinks = np.zeros(len(ss), bool)
    kinks[np.searchsorted(ss, knots[1:-1])[stop]] = True

    # scale of the path rates: the largest |w_sigma| relative to the limits
    def ratio(w, limit):
        return np.abs(w) / limit if per_axis else np.linalg.norm(w, axis=-1) / limit

    r_vel = max(ratio(rates.w_right, W).max(), ratio(rates.w_left, W).max())
    r_acc = max(ratio(rates.w_right, A).max(), ratio(rates.w_left, A).max())

    # internal time unit tau: the reference squared path speed x_ref (per s^2) becomes 1
    x_ref = min(1.0 / r_vel**2, sigma[-1] / r_acc)
    T = 1.0 / np.sqrt(x_ref)  # seconds per internal time unit
    W_int, A_int = W * T, A * T**2
    # the held-pose cap, relative to each segment's own rates: a segment that turns slowly
    # (per unit of sigma) is not held back by the fastest one
    peak_sigma = peak * c_seg
    top = peak_sigma.max()
    turns = peak_sigma > KINK_RTOL * top
    factor = np.where(turns, np.minimum((top / np.where(turns, peak_sigma, top)) ** 2,
                                        SPEED_CAP**2), 1.0)
    x_cap = SPEED_CAP**2 * factor[seg]

    tp = _toppra()
    path = _make_path_class(tp)(curve, ss, sigma, c, rates)
    SpeedLimit, BoxAcceleration, NormAcceleration = _make_constraint_classes(tp)
    speed = SpeedLimit(*_speed_bounds(rates, W_int, per_axis, kinks, x_cap))
    constraints = [speed, BoxAcceleration(A_int) if per_axis else NormAcceleration(A_int)]
    return _Problem(tp=tp, path=path, constraints=constraints, sigma=sigma, c=c, kinks=kinks,
                    T=T)


def _run_toppra(tp, solver, constraints, path, sigma):
    """Run TOPP-RA, rest to rest, with the named stage solver; return its problem data."""
    import logging

    if solver == "seidel":
        algorithm = tp["TOPPRA"](constraints, path, gridpoints=sigma, solver_wrapper="seidel",
                                 parametrizer="ParametrizeConstAccel")
    else:
        algorithm = _make_toppra_ecos(tp)(constraints, path, sigma)
    log = logging.getLogger("toppra")
    level = log.level
    log.setLevel(logging.ERROR)  # toppra warns before failing; the failure is raised after
    try:
        algorithm.compute_parameterization(0.0, 0.0)
    finally:
        log.setLevel(level)
    return algorithm.problem_data


def uniform_scaling_duration(curve, omega_max, alpha_max, *, per_axis=False, samples=None):
    r"""The shortest duration of a uniform time scaling ``t = k (s - s0)`` of a curve's own
    parametrisation within the limits (a baseline for :func:`time_optimal`).

    With :math:`\dot s = 1/k`, :math:`\omega = w_s / k` and :math:`\alpha = a_s / k^2`, so
    :math:`k = \max(\max|w_s| / W, \sqrt{\max|a_s| / A})` over dense samples, and the duration
    is ``k (hi - lo)``. This scales the curve's own parameter ``s``: for keys with times, the
    planned motion played uniformly faster or slower. It is not the reparametrised path that
    :func:`time_optimal` times (whose scale between two stops is arbitrary, so a uniform
    scaling of it would mean nothing): ``Curve(keys, "squad", times=...)`` and
    ``Curve(keys, "squad")`` are one path with one :func:`time_optimal` duration, but two
    parametrisations with two uniform-scaling durations. Such a motion is at rest at its ends
    only if the path is; velocity jumps at knots are not counted (only the one-sided rates are
    sampled), so where :math:`w_s` jumps at a knot (SLERP, SQUAD with uneven times) the
    scaled motion is not within the acceleration limit there.

    Parameters
    ----------
    curve, omega_max, alpha_max, per_axis
        As in :func:`time_optimal`.
    samples : int, optional
        Number of sample points, spread over the segments (default ``max(4001, 200 (n - 1))``),
        plus both sides of every knot.

    Returns
    -------
    float
        Seconds.
    """
    lo, hi, knots = _check_curve(curve)
    _check_flag(per_axis, "per_axis")
    W = _check_limit(omega_max, "omega_max", per_axis)
    A = _check_limit(alpha_max, "alpha_max", per_axis)
    if samples is not None and (isinstance(samples, bool) or not isinstance(
            samples, (int, np.integer)) or samples < 2):
        raise ValueError(f"Expected samples to be an integer >= 2, got {samples!r}")
    n_int = max(4000, 200 * (len(knots) - 1)) if samples is None else samples - 1
    ss = _make_grid(lo, hi, knots, int(n_int))
    k = 0.0
    for side in ("right", "left"):
        w = _evaluate(curve, ss, 1, side)
        a = _evaluate(curve, ss, 2, side)
        if per_axis:
            k = max(k, np.max(np.abs(w) / W), np.sqrt(np.max(np.abs(a) / A)))
        else:
            k = max(k, np.linalg.norm(w, axis=-1).max() / W,
                    np.sqrt(np.linalg.norm(a, axis=-1).max() / A))
    return float(k * (hi - lo))
