r"""The fastest rest-to-rest traversal of a path within its limits: :func:`time_optimal`.

The steps, each in its own module:

1. :mod:`~quatplan.timing.channels`: what is timed, a curve's orientation (and a tool path's
   position), as rates per unit of the curve's parameter;
2. :class:`~quatplan.timing.path.PathGeometry`: the path by its arc length, its stops (corners
   at knots, cusps), and a grid that follows its length and its turning;
3. :mod:`~quatplan.timing.constraints`: every limit as bounds on ``x`` and intervals of ``u``
   on that grid;
4. :mod:`~quatplan.timing.passes`: the backward and forward passes, in closed form;
5. :class:`~quatplan.timing.stages.Stages`: the problem on one grid, solved, its
   :class:`~quatplan.timing.motion.Motion` checked at 11 points of every grid interval (both
   ends included) against every limit; in :mod:`~quatplan.timing.local`'s rounds an interval
   that exceeds one by more than :data:`~quatplan.timing.local.LIMIT_TOL` (in time) is cut
   (graded towards a point where the motion meets an acceleration limit's speed; too short to
   cut, slowed inside itself), and what a few rounds leave is taken out by stretching the time;
6. refinement (here): the duration on the grid is compared with the duration on the same
   grid with every interval halved; twice their difference (the error is at most that where
   it is of the first order in the grid step, 4/3 of it where of the second), plus the
   difference between the motion's time law and the stages', bounds the error; while it is
   above ``rtol``, the intervals whose time changes most when halved are halved; the bound is
   the motion's :attr:`~quatplan.timing.motion.Motion.accuracy`.

The arguments are checked by :mod:`quatplan.validation`, before any of it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .._curve import Curve
    from ..toolpath import ToolPath

import numpy as np

from ..toolpath import ToolPath
from ..validation import LIMIT_RANGE as LIMIT_RANGE  # (its home is quatplan.validation)
from ..validation import check_bool, check_curve, check_limit, check_positive
from .channels import orientation_channel, position_channel
from .constraints import AccelerationLimit, VelocityLimit
from .grid import Grid, merged
from .local import _within
from .motion import Motion
from .path import PathGeometry
from .stages import Caps, Stages

#: A path that turns by less than this (rad) does not turn: its rates are rounding noise (the
#: logarithm of a near-identity quaternion is accurate to about 1e-8 rad), and there is
#: nothing to time.
STILL_ANGLE = 1e-6
#: The first grid of the refinement (intervals), and the finest it goes to (or 100 intervals a
#: segment, if more). (From 350, 48 motions on 3-11 random keys took 5-10% less time in all
#: and the seam's squad_timed a third less; but c2 through keys 1.7 us to 0.5 s apart, whose
#: excess beside a cusp grows as its intervals shrink, stalled there 12% over its limits and
#: was stretched, 0.44% over after it: kept at 250 until that is solved.)
START_INTERVALS, MAX_INTERVALS = 250, 64000
#: The local rounds stop growing the grid past this many times the refinement's own bound
#: (:data:`MAX_INTERVALS`, or 100 a segment); what is left is taken out by stretching.
LOCAL_GRID_FACTOR = 2
#: Default relative tolerance of the duration: the refinement stops when the bound on its
#: error (module docstring, step 6) is below this (the timing issue asks for 0.05% of the
#: converged optimum).
RTOL = 4e-4
#: The error of the duration on a grid, over its change when every interval is halved: 4/3
#: where the error is of the second order in the grid step, 2 where it is of the first.
REFINED_FACTOR = 2.0


def time_optimal(
    curve: Curve | ToolPath,
    omega_max: float | ArrayLike,
    alpha_max: float | ArrayLike,
    *,
    v_max: float | ArrayLike | None = None,
    a_max: float | ArrayLike | None = None,
    per_axis: bool = False,
    grid: int | None = None,
    rtol: float = RTOL,
) -> Motion:
    r"""The fastest rest-to-rest traversal of a curve's path (or a tool path's) within angular
    velocity and acceleration limits (and linear ones, for a tool path).

    Parameters
    ----------
    curve : quatplan.Curve, quatplan.ToolPath or compatible
        The path to time: a :class:`quatplan.Curve`, or anything with
        ``curve(u, order=0, frame="world", side="right")`` (quaternions (N, 4) for order 0,
        world angular velocity / acceleration per unit of ``u`` (N, 3) for orders 1 / 2,
        one-sided at knots by ``side``), ``curve.domain`` ``(lo, hi)`` and ``curve.knots`` (n,);
        or a :class:`quatplan.ToolPath`, whose positions and orientations are timed together.
    omega_max : float or array-like
        Angular velocity limit (rad/s): on the Euclidean norm of the world-frame angular
        velocity; with ``per_axis=True`` on each world component (a number, or 3 numbers).
    alpha_max : float or array-like
        Angular acceleration limit (rad/s^2), in the same way.
    v_max, a_max : float or array-like
        For a :class:`quatplan.ToolPath` (and required for one): the limits on the linear
        velocity and acceleration of its positions (their length unit per second, per second
        squared), on the norm or (``per_axis``) on each component, together with the angular
        ones: the motion is within all four.
    per_axis : bool, default False
        Box limits on the three world components instead of limits on the norm.
    grid : int, optional
        The resolution to start from: the first grid's number of intervals (default
        :data:`START_INTERVALS`). A finer start can only make the result more accurate.
    rtol : float, default :data:`RTOL`
        The grid is refined (halving the intervals where the duration on it and on every
        other point of it differ most) until those two durations differ by less than this,
        relative (up to :data:`MAX_INTERVALS` intervals, or 100 a segment).

    Returns
    -------
    Motion
        ``motion.duration`` (s), ``motion(t, order)``, ``motion.path_parameter(t)``,
        ``motion.stops`` (where it rests inside the path), ``motion.accuracy`` (the last
        change of the duration, relative).

    Raises
    ------
    ValueError
        A bad argument (named in the message), or a curve that does not turn at all.

    Notes
    -----
    What is timed is the curve's geometric path, along its rotation angle :math:`\theta`:
    with :math:`x = \dot\theta^2` and :math:`u = \ddot\theta`, :math:`|\omega| \le W` is
    :math:`x \le W^2` and :math:`|\alpha|^2 = u^2 + \kappa^2 x^2` (:math:`\kappa` the path's
    geodesic curvature), so the limits are intervals of ``u`` for each ``x``, and the
    reachability passes have closed forms (:mod:`quatplan.timing`). So:

    - The same path gets the same duration whatever its parametrisation: ``Curve(keys,
      "squad", times=...)`` and ``Curve(keys, "squad")`` (tested within 0.05%).
    - The motion rests exactly where the path's direction of travel jumps: at a knot whose two
      one-sided directions differ by more than :data:`~quatplan.timing.path.KINK_ANGLE` (each
      knot judged on its own rates, through a held pose), and at a cusp inside a segment. A
      jump of the curve's speed alone (SQUAD at uneven key times) is not a stop.
    - A held pose (a stretch that does not turn) takes no time.
    - The motion is within every limit wherever it is sampled, to 0.1% (tested; 0.05% in
      practice): it was checked at 11 points of every grid interval, intervals beyond
      :data:`~quatplan.timing.local.LIMIT_TOL` were halved, an interval too short to halve in
      its parameter's floating point (a turn within 1e-13 of the path's arc: ``squad_timed``
      with a 1 ms interval beside a 998 s one) was slowed inside itself by the factor it
      needed, and any excess left was taken out by stretching the time (the factor is
      :attr:`Motion.scale`).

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
    return solve_path(
        curve, *_problem(curve, omega_max, alpha_max, v_max, a_max, per_axis, grid, rtol)
    )


def _problem(curve, omega_max, alpha_max, v_max, a_max, per_axis, grid, rtol):
    """:func:`time_optimal`'s arguments checked (a ``ValueError`` naming the bad one), as
    :func:`solve_path` takes them: ``(channels, knots, limits, start, rtol)``."""
    tool = isinstance(curve, ToolPath)
    lo, hi, knots = check_curve(curve.orientation if tool else curve)
    check_bool(per_axis, "per_axis")
    W = check_limit(omega_max, "omega_max", per_axis)
    A = check_limit(alpha_max, "alpha_max", per_axis)
    start = (
        START_INTERVALS if grid is None else check_positive(grid, "grid", integer=True, minimum=2)
    )
    rtol = check_positive(rtol, "rtol")

    def pair(channel, vel, acc):
        return [
            VelocityLimit(channel, vel if per_axis else float(vel), per_axis),
            AccelerationLimit(channel, acc if per_axis else float(acc), per_axis),
        ]

    limits = pair("orientation", W, A)
    if not tool:
        if v_max is not None or a_max is not None:
            raise ValueError(
                "v_max and a_max limit a tool path's positions, and a Curve has "
                "none: time a quatplan.ToolPath(positions, keys, ...)"
            )
        return [orientation_channel(curve, knots)], knots, limits, start, rtol
    if v_max is None or a_max is None:
        raise ValueError(
            "a ToolPath is timed within limits on its positions too: pass v_max "
            "and a_max (its length unit per second, and per second squared)"
        )
    unit = "length units/s or /s^2"
    V = check_limit(v_max, "v_max", per_axis, unit)
    Acc = check_limit(a_max, "a_max", per_axis, unit)
    limits += pair("position", V, Acc)
    # the position's length per radian of the metric: a unit of path length takes as long
    # at either velocity limit
    scale = float(np.min(V) / np.min(W))
    channels = [
        orientation_channel(curve.orientation, knots),
        position_channel(curve, knots, scale),
    ]
    return channels, knots, limits, start, rtol


def solve_path(curve, channels, knots, limits, start: int, rtol: float) -> Motion:
    """:func:`time_optimal` for any channels and limits, after validation: the stages on a grid
    refined where a limit is exceeded (:func:`_within`), then halved where halving changes
    the duration most, until the bound on its error (module docstring, step 6) is within
    ``rtol``."""
    path = PathGeometry(channels, knots)
    if path.length < STILL_ANGLE:
        what = "tool path does not move" if len(channels) > 1 else "curve does not turn"
        raise ValueError(
            f"{what} (its path is {path.length:.3g} long in all, "
            f"less than {STILL_ANGLE:g}): there is nothing to time"
        )
    grid = Grid(path, *path.grid(int(start)))
    caps = Caps()
    most = max(MAX_INTERVALS, 100 * (len(knots) - 1))
    while True:
        st, motion, stretch = _within(curve, grid, limits, rtol, caps, LOCAL_GRID_FACTOR * most)
        # the same problem with every interval halved: the change of the duration, doubled,
        # bounds its error from above (the error is of the second order in the grid step
        # where the path is smooth (the change is then 3/4 of it), of the first at a switch
        # (1/2 of it)); plus how far the motion's time law is from the stages' on this grid,
        # and what the intervals into a stop may still hold (up to their own duration). (The
        # duration with every other point left out instead, as before, missed an interval
        # beside a knot that no pair held, and over-estimated 3-14 times elsewhere.)
        local, halved, owner = _local_change(st, limits, caps)
        change = (
            REFINED_FACTOR * abs(float(local.sum())) / st.duration()
            + abs(motion._t[-1] - st.duration()) / motion._t[-1]
            + float(motion._dt[st.transition].sum()) / motion._t[-1]
        )
        if change <= rtol or len(st.s) > most or st.grid_.room().mean() < 0.5:
            break
        # the halved grid where the halving is wanted (its points already evaluated)
        chosen = _where_to_halve(st, local, rtol) > 1
        inserted = ~np.isin(halved.s, st.grid_.s)
        grid = merged(halved, ~inserted | chosen[owner])
        if len(grid.s) == len(st.grid_.s):  # too short to cut anywhere it would
            break
    if stretch > 1.0:
        motion = motion.scaled(stretch)
    # (the stretch is above the grid's optimum by its own factor: an estimate says so)
    motion.accuracy = float(change) + (stretch - 1.0)
    motion.limits = tuple(limits)
    return motion


def _local_change(st, limits, caps) -> tuple[np.ndarray, Grid, np.ndarray]:
    """Per interval of the stages, how much shorter its time is on the grid with every
    interval halved (only the new collocation points are evaluated): the local part of the
    error estimate; with the halved grid, and for each of its points the interval of the
    stages' it lies in."""
    halved = st.grid_.split(np.full(len(st.delta), 2))
    fine = Stages(halved, limits, caps)
    owner = np.clip(np.searchsorted(st.s, fine.s[:-1], side="right") - 1, 0, len(st.delta) - 1)
    local = st.interval_times() - np.bincount(
        owner, weights=fine.interval_times(), minlength=len(st.delta)
    )
    # (and for each point of the halved grid, the interval of the stages' it lies in)
    where = np.clip(np.searchsorted(st.s, halved.s, side="right") - 1, 0, len(st.delta) - 1)
    return local, halved, where


def _where_to_halve(st, local, rtol):
    """Which intervals of the stages to halve: those whose time changes most when halved
    (``local``, :func:`_local_change`), until what is left unhalved is at most a quarter of
    ``rtol`` of the duration (with :data:`REFINED_FACTOR`). (Halving everywhere would spend
    the evaluations where the path is already resolved: on 50 random keys SQUAD's error sat
    in a few sharp turns.) Returns the pieces per interval (1 or 2)."""
    local = np.abs(local) * REFINED_FACTOR
    order = np.argsort(local)  # the smallest first: left as they are
    left = np.cumsum(local[order]) <= 0.25 * rtol * st.interval_times().sum()
    pieces = np.ones(len(local), int)
    pieces[order[~left]] = 2
    return pieces


def uniform_scaling_duration(
    curve: Curve | ToolPath,
    omega_max: float | ArrayLike,
    alpha_max: float | ArrayLike,
    *,
    per_axis: bool = False,
    samples: int | None = None,
) -> float:
    r"""The shortest duration of a uniform time scaling ``t = k (s - s0)`` of a curve's own
    parametrisation within the limits (a baseline for :func:`time_optimal`).

    With :math:`\dot s = 1/k`, :math:`\omega = w_s / k` and :math:`\alpha = a_s / k^2`, so
    :math:`k = \max(\max|w_s| / W, \sqrt{\max|a_s| / A})` over dense samples, and the duration
    is ``k (hi - lo)``. This scales the curve's own parameter ``s``: for keys with times, the
    planned motion played uniformly faster or slower, which :func:`time_optimal` does not time
    (it times the path). Such a motion is at rest at its ends only if the curve is; a jump of
    the angular velocity at a knot (SLERP, SQUAD at uneven times) is an impulse of acceleration
    that this scaling does not count (only the one-sided rates are sampled).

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
    lo, hi, knots = check_curve(curve)
    check_bool(per_axis, "per_axis")
    W = check_limit(omega_max, "omega_max", per_axis)
    A = check_limit(alpha_max, "alpha_max", per_axis)
    if samples is not None and (
        isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 2
    ):
        raise ValueError(f"Expected samples to be an integer >= 2, got {samples!r}")
    n_int = max(4000, 200 * (len(knots) - 1)) if samples is None else samples - 1
    lengths = np.diff(knots)
    counts = np.maximum(2, np.ceil(n_int * lengths / (hi - lo) - 1e-9)).astype(int)
    s = np.concatenate(
        [np.linspace(knots[j], knots[j + 1], counts[j] + 1)[:-1] for j in range(len(knots) - 1)]
        + [knots[-1:]]
    )
    channel = orientation_channel(curve, knots)
    k = 0.0
    nseg = len(knots) - 1
    for side in ("right", "left"):
        seg = np.clip(np.searchsorted(knots, s, side=side) - 1, 0, nseg - 1)
        w, a = channel.rates(s, seg, 1), channel.rates(s, seg, 2)
        if per_axis:
            k = max(k, np.max(np.abs(w) / W), np.sqrt(np.max(np.abs(a) / A)))
        else:
            k = max(
                k,
                np.linalg.norm(w, axis=-1).max() / W,
                np.sqrt(np.linalg.norm(a, axis=-1).max() / A),
            )
    return float(k * (hi - lo))
