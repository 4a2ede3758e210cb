r"""What a robot's limits care about: path length, peak speed, acceleration and jerk, the ends;
and the comparison of several methods on the same keys (each curve built once).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ._curve import Curve

from ._algebra import _multiply, _rotation_angle
from ._curve import METHODS, as_curve, blocks
from .smoothness import SmoothnessReport, knot_smoothness
from .timing import time_optimal, uniform_scaling_duration
from .validation import check_choice, check_positive, check_quaternion


@dataclass(frozen=True)
class PathMetrics:
    """What a robot's limits care about, for one planned motion (see :func:`path_metrics`)."""

    method: str
    path_length: float  # rad: the integral of |omega|
    peak_speed: float  # rad per unit of the parameter
    peak_acceleration: float  # rad per unit of the parameter squared, inside segments
    max_velocity_jump: float  # rad per unit of the parameter, largest |omega| jump at a knot
    peak_jerk: float = float("nan")  # rad per unit of the parameter cubed, inside segments
    start_speed: float = float("nan")
    end_speed: float = float("nan")
    start_acceleration: float = float("nan")
    end_acceleration: float = float("nan")
    param: str = "u"

    @property
    def starts_and_ends_at_rest(self) -> bool:
        """Angular velocity and acceleration (numerically) zero at both ends."""
        tol = 1e-9 * max(self.peak_speed, 1e-300)
        return max(self.start_speed, self.end_speed) <= tol and max(
            self.start_acceleration, self.end_acceleration
        ) <= 1e-9 * max(self.peak_acceleration, 1e-300)

    def __repr__(self) -> str:
        p = self.param

        def end(x):  # rounding-level values shown as 0: their digits are machine noise
            return "0" if x <= 1e-9 * max(self.peak_speed, 1e-300) else f"{x:.3g}"

        return (
            f"PathMetrics({self.method}: path length {self.path_length:.4f} rad, "
            f"peak |w| {self.peak_speed:.4f} rad/{p}, "
            f"peak |a| {self.peak_acceleration:.4f} rad/{p}^2 inside segments, "
            f"peak jerk {self.peak_jerk:.4g} rad/{p}^3, "
            f"largest |w| jump {self.max_velocity_jump:.4f} rad/{p}, "
            f"|w| at the ends {end(self.start_speed)} and {end(self.end_speed)})"
        )


#: Step in the local parameter of the differences of the angular acceleration (jerk).
JERK_STEP = 4e-3


def _jerk(curve, i: np.ndarray, h: np.ndarray) -> np.ndarray:
    """|d alpha / du| on segments ``i`` at ``h``: a second-order difference of the angular
    acceleration (world frame) inside each segment, central where it fits and one-sided at the
    segment's ends (three evaluations of alpha per sample). No validation."""
    e = JERK_STEP
    lo = np.clip(h - e, 0.0, 1.0)
    hi = np.clip(h + e, 0.0, 1.0)
    central = (h - e >= 0.0) & (h + e <= 1.0)
    a_lo = curve.on_segments(i, lo, 2)
    a_hi = curve.on_segments(i, hi, 2)
    a_mid = curve.on_segments(i, h, 2)
    d = np.where(central[:, None], (a_hi - a_lo) / (2 * e), 0.0)
    # one-sided, second order: (-3 a(h) + 4 a(h + s e) - a(h + 2 s e)) / (2 e) with s = +-1
    s = np.where(h < 0.5, 1.0, -1.0)
    far = curve.on_segments(i, np.clip(h + 2 * s * e, 0.0, 1.0), 2)
    near = np.where((s > 0)[:, None], a_hi, a_lo)
    one_sided = s[:, None] * (-3.0 * a_mid + 4.0 * near - far) / (2 * e)
    d = np.where(central[:, None], d, one_sided)
    return np.linalg.norm(d, axis=-1) * np.take(1.0 / curve.dt, i)


def path_metrics(
    keys: ArrayLike | Curve,
    method: str | None = None,
    per_segment: int = 401,
    *,
    times: ArrayLike | None = None,
    **options,
) -> PathMetrics:
    r"""Path length, peak angular speed, acceleration and jerk, and the rates at the ends.

    Each segment is sampled at ``per_segment`` points with its own one-sided end values; the
    length is the trapezoidal integral of :math:`|\omega|`; the peaks are the largest sampled
    magnitudes, one-sided values at knots included. Where the angular velocity jumps at a knot
    (SLERP), the acceleration there is an impulse, not a number: ``peak_acceleration`` is then
    the peak inside the segments, and ``max_velocity_jump`` says how large the impulse is. The
    jerk is a one-sided difference of the acceleration inside each segment.

    Parameters
    ----------
    keys, method, times, **options
        As in :func:`quatplan.interpolate` (``keys`` may be a :class:`quatplan.Curve`).
    per_segment : int

    Returns
    -------
    PathMetrics
    """
    curve = as_curve(keys, method, times, **options)
    per = check_positive(per_segment, "per_segment", integer=True, minimum=2)
    nseg = curve.n_keys - 1
    h = np.linspace(0.0, 1.0, per)
    i = np.repeat(np.arange(nseg), per)
    hh = np.tile(h, nseg)
    speed = np.empty(i.size)
    acc = np.empty(i.size)
    jerk = np.empty(i.size)
    for sl in blocks(i.size):
        speed[sl] = np.linalg.norm(curve.on_segments(i[sl], hh[sl], 1), axis=-1)
        acc[sl] = np.linalg.norm(curve.on_segments(i[sl], hh[sl], 2), axis=-1)
        jerk[sl] = _jerk(curve, i[sl], hh[sl])
    s = speed.reshape(nseg, per)
    du = (h[1] - h[0]) * curve.dt[:, None]
    length = float(np.sum(0.5 * (s[:, 1:] + s[:, :-1]) * du))
    wl = curve.on_segments(np.arange(nseg - 1), np.ones(nseg - 1), 1)
    wr = curve.on_segments(np.arange(1, nseg), np.zeros(nseg - 1), 1)
    jumps = np.linalg.norm(wr - wl, axis=-1)
    return PathMetrics(
        method=curve.method,
        path_length=length,
        peak_speed=float(speed.max()),
        peak_acceleration=float(acc.max()),
        peak_jerk=float(jerk.max()),
        max_velocity_jump=float(jumps.max(initial=0.0)),
        start_speed=float(speed[0]),
        end_speed=float(speed[-1]),
        start_acceleration=float(acc[0]),
        end_acceleration=float(acc[-1]),
        param=curve.param,
    )


class MethodComparison(NamedTuple):
    """One method's results in :func:`compare_methods`: ``(smoothness, metrics)``."""

    smoothness: SmoothnessReport
    metrics: PathMetrics


def _check_methods(methods, method_options):
    """``(methods, method_options)`` as a list and a dict, checked against each other."""
    if isinstance(methods, str):
        raise ValueError(f"Expected methods to be a list of method names, got {methods!r}")
    methods = list(methods)
    method_options = method_options or {}
    unknown = sorted(set(method_options) - set(methods))
    if unknown:
        raise ValueError(f"method_options names method(s) not compared: {', '.join(unknown)}")
    return methods, method_options


def _curves(keys, methods, times, method_options, options):
    methods, method_options = _check_methods(methods, method_options)
    return {m: as_curve(keys, m, times, **options, **method_options.get(m, {})) for m in methods}


def build_curves(
    keys: ArrayLike | Curve,
    methods: Sequence[str] | None,
    *,
    times: ArrayLike | None = None,
    method_options: Mapping[str, Mapping[str, Any]] | None = None,
    **options,
) -> tuple[dict[str, Curve], dict[str, str]]:
    """Each method's curve through ``keys``, and the methods that refuse these keys.

    A method may refuse valid keys for a reason of its own: scipy's spline where its solver
    misses a key, the log-quaternion B-spline where the keys turn through -1 (a full turn).
    The others can still be compared: pass ``list(curves)`` to :func:`compare_methods` or
    :func:`sample_rates`, and say why the rest are missing. An input that every method
    refuses (keys that are not unit quaternions, times that do not increase) raises the first
    method's error, and an unknown method name is refused with the list of names.

    Returns
    -------
    curves : dict of method -> Curve
        In the order of ``methods``.
    refused : dict of method -> str
        The message of each refusal.

    >>> import numpy as np, quatplan as qp
    >>> keys = qp.from_axis_angle([0, 0, 1], np.radians([0, 120, 240, 360]))   # a full turn
    >>> curves, refused = build_curves(keys, ["slerp", "c2", "log_bspline"])
    >>> list(curves), list(refused)
    (['slerp', 'c2'], ['log_bspline'])
    """
    methods, method_options = _check_methods(methods, method_options)
    if not methods:
        raise ValueError("Expected methods to name at least one method, got none")
    for m in methods:
        check_choice(m, "method", METHODS)
    curves, refused, first = {}, {}, None
    for m in methods:
        try:
            curves[m] = as_curve(keys, m, times, **options, **method_options.get(m, {}))
        except ValueError as exc:
            refused[m] = str(exc)
            first = first or exc
    if not curves:
        assert first is not None  # every method refused: the first refusal is re-raised
        raise first
    return curves, refused


def compare_methods(
    keys: ArrayLike | Curve,
    methods: Sequence[str] | None,
    per_segment: int = 201,
    *,
    times: ArrayLike | None = None,
    method_options: Mapping[str, Mapping[str, Any]] | None = None,
    **options,
) -> dict:
    """Knot smoothness and path metrics of several methods on the same keys.

    Each method's curve is built once and asked everything.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
    methods : list of str
    per_segment : int
        Samples per segment for :func:`path_metrics`.
    times, **options
        Passed to every method (``shortest_path``, ``normalize``).
    method_options : dict of method -> dict, optional
        Options of one method only, e.g. ``{"c2": {"ends": "natural"}}``.

    Returns
    -------
    dict of method -> MethodComparison
        ``(smoothness, metrics)``; index 0 and 1 work as for a tuple.
    """
    curves = _curves(keys, methods, times, method_options, options)
    return {
        m: MethodComparison(knot_smoothness(c), path_metrics(c, per_segment=per_segment))
        for m, c in curves.items()
    }


def sample_rates(
    keys: ArrayLike | Curve,
    methods: Sequence[str] | None,
    per_segment: int = 201,
    *,
    times: ArrayLike | None = None,
    method_options: Mapping[str, Mapping[str, Any]] | None = None,
    **options,
) -> dict:
    """Angular velocity and acceleration of several methods, sampled segment by segment.

    Returns
    -------
    dict
        ``{"omega": {method: segments}, "alpha": {method: segments}}`` with ``segments`` as
        :meth:`quatplan.Curve.segment_samples` returns them (one-sided values at knots).
    """
    curves = _curves(keys, methods, times, method_options, options)
    return {
        q: {m: c.segment_samples(per_segment, order) for m, c in curves.items()}
        for q, order in (("omega", 1), ("alpha", 2))
    }


@dataclass(frozen=True)
class TimedPath:
    """One method's path timed by :func:`quatplan.time_optimal` (see :func:`compare_timings`)."""

    method: str
    motion: object  # quatplan.Motion
    duration: float  # s, rest to rest
    path_length: float  # rad
    lower_bound: float  # s: path_length / omega_max (no path can be faster)
    uniform_duration: float  # s: the curve's own parametrisation, uniformly scaled to the limits
    peak_speed: float  # rad/s, sampled from the motion
    peak_acceleration: float  # rad/s^2, sampled from the motion
    stops: tuple  # interior knots where the motion comes to rest (corners)
    path_at_rest: bool  # the path itself starts and ends at rest: then the uniform
    #                           scaling is a rest-to-rest timing too, and bounds the optimum
    omega_max: float = float("nan")  # the norm limits used (NaN for per-axis limits)
    alpha_max: float = float("nan")
    accuracy: float = float("nan")  # how far the duration may be above the optimum, relative
    cusps: tuple = ()  # curve parameters of cusps inside segments (stops too)


def stop_knots(curve, motion) -> tuple:
    """The interior knots (1 to n - 2) where ``motion``, a timing of ``curve``, comes to rest,
    and the cusps inside segments where it does (curve parameters)."""
    knots = np.asarray(curve.knots, float)
    at = np.searchsorted(knots, motion.stops)
    on = knots[np.minimum(at, len(knots) - 1)] == motion.stops  # a stop at a knot is on it
    return (
        tuple(int(j) for j in at[on] if 0 < j < len(knots) - 1),
        tuple(float(v) for v in motion.stops[~on]),
    )


def time_path(
    curve,
    omega_max,
    alpha_max,
    *,
    per_axis=False,
    grid=None,
    samples: int = 4001,
    uniform_samples=None,
    metrics=None,
) -> TimedPath:
    """One curve's path timed by :func:`quatplan.time_optimal`, with what
    :func:`compare_timings` reports of it: the motion sampled at ``samples`` points (and at
    every grid point) for its peaks, the knots where it stops, the bounds (path length /
    omega_max, the uniform scaling of the curve's own parameter over ``uniform_samples``,
    default the function's own). ``metrics``: the curve's :func:`path_metrics`, if already
    computed (else at 201 samples per segment)."""
    motion = time_optimal(curve, omega_max, alpha_max, per_axis=per_axis, grid=grid)
    t = np.union1d(
        np.linspace(0.0, motion.duration, samples), np.clip(motion.grid_times, 0.0, motion.duration)
    )
    w = np.linalg.norm(motion(t, 1), axis=-1)
    a = np.linalg.norm(motion(t, 2), axis=-1)
    metrics = path_metrics(curve, per_segment=201) if metrics is None else metrics
    # the largest angular speed the limits allow: W, or |(W_x, W_y, W_z)| per axis
    w_top = float(
        np.linalg.norm(np.broadcast_to(np.asarray(omega_max, float), 3)) if per_axis else omega_max
    )
    uniform = uniform_scaling_duration(
        curve, omega_max, alpha_max, per_axis=per_axis, samples=uniform_samples
    )
    stops, cusps = stop_knots(curve, motion)
    return TimedPath(
        method=curve.method,
        motion=motion,
        duration=motion.duration,
        path_length=metrics.path_length,
        lower_bound=metrics.path_length / w_top,
        uniform_duration=float(uniform),
        peak_speed=float(w.max()),
        peak_acceleration=float(a.max()),
        stops=stops,
        path_at_rest=metrics.starts_and_ends_at_rest,
        omega_max=float("nan") if per_axis else float(omega_max),
        alpha_max=float("nan") if per_axis else float(alpha_max),
        accuracy=float(motion.accuracy),
        cusps=cusps,
    )


def compare_timings(
    keys,
    methods,
    omega_max,
    alpha_max,
    *,
    times=None,
    per_axis=False,
    grid=None,
    samples: int = 4001,
    method_options=None,
    **options,
) -> dict:
    """The fastest rest-to-rest timing of each method's path under the same limits.

    Each method's curve is built once and handed to :func:`quatplan.time_optimal`; the motion
    is then sampled (``samples`` points) to report its peaks, and the knots where it stops.

    Returns
    -------
    dict of method -> TimedPath
    """
    n = check_positive(samples, "samples", integer=True, minimum=3)
    curves = _curves(keys, methods, times, method_options, options)
    return {
        m: time_path(c, omega_max, alpha_max, per_axis=per_axis, grid=grid, samples=n)
        for m, c in curves.items()
    }


def frame_dependence(
    keys,
    method=None,
    rotation=None,
    *,
    frame: str = "world",
    per_segment: int = 65,
    times=None,
    **options,
) -> float:
    """How much a method's curve depends on the choice of frame: the largest rotation angle (rad)
    between the curve through the rotated keys and the rotated curve.

    ``frame="world"`` rotates the fixed frame (keys ``R q``, curve compared with ``R q(u)``);
    ``frame="body"`` the tool frame (keys ``q R``, compared with ``q(u) R``). A method that is
    invariant (SLERP, SQUAD, ``"c2"``) gives 0 to rounding for any ``R``.

    Parameters
    ----------
    keys, method, times, **options
        As in :func:`quatplan.interpolate` (not a Curve: the keys are rotated).
    rotation : array-like, shape (4,)
        The unit quaternion ``R``.
    """
    check_choice(frame, "frame", ("world", "body"))
    r = check_quaternion(rotation, "rotation")
    if r.shape != (4,):
        raise ValueError(f"Expected rotation with shape (4,), got {r.shape}")
    base = as_curve(keys, method, times, **options)
    moved_keys = _multiply(r, base.keys) if frame == "world" else _multiply(base.keys, r)
    moved = as_curve(moved_keys, base.method, times, **options)
    per = check_positive(per_segment, "per_segment", integer=True, minimum=2)
    nseg = base.n_keys - 1
    i = np.repeat(np.arange(nseg), per)
    h = np.tile(np.linspace(0.0, 1.0, per), nseg)
    a = base.on_segments(i, h, 0)
    expected = _multiply(r, a) if frame == "world" else _multiply(a, r)
    return float(_rotation_angle(moved.on_segments(i, h, 0), expected).max())
