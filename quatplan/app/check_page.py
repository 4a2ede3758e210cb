r"""What ``python -m quatplan check`` finds for one's own key poses: the analysis, its text on
stdout, the offline page, and the sampled trajectory.

For each method (:data:`quatplan.METHODS`) the analysis (:func:`analyse_poses`) measures what
notebooks 06-09 conclude, rather than showing only the Hopf image:

- the knot table (:func:`quatplan.knot_smoothness`: jumps of angular velocity and acceleration,
  absolute and relative, the Hopf tangent angle) and its verdict (C2, C1, kinks);
- path length, peak angular speed and acceleration, and the rates at both ends
  (:func:`quatplan.path_metrics`);
- with limits, the time-optimal rest-to-rest duration (:func:`quatplan.time_optimal`);
- warnings: a path much longer than SLERP's (the shortest through the keys), a hold the curve
  leaves, kinks, a method refused for these keys (with its reason), a curve that does not start
  or end at rest, a timed motion that exceeds the limits between grid points.

The page (:func:`build_check_page`) draws, per method, the Hopf image beside the traces of the
three body axes (3-D, WebGL) and the angular speed and acceleration against the parameter (2-D,
SVG), with the tables. It is one standalone file: plotly.js and the style are inlined, nothing
is loaded from elsewhere; each figure is drawn when it comes into view (:data:`LAZY_SCRIPT`).

Bounded on large files
----------------------
- Drawing: at most :data:`DRAW_POINTS` points per curve, evenly in the parameter; the keys are
  labelled up to :data:`LABELLED_KEYS`, drawn up to :data:`DRAW_POINTS` (else every k-th).
- Knot tables: in full up to :data:`FULL_TABLE_KNOTS` interior knots; beyond, stdout and the
  page show a summary and the :data:`WORST_KNOTS` knots with the largest relative jumps, and the
  page holds the full table as text in a collapsed section.
- Path metrics: :data:`METRIC_SAMPLES` samples per method in all (between 3 and 201 per
  segment).
- Timing: :func:`quatplan.time_optimal` as it is (its grid follows the path's length and
  turning and is refined until the duration settles to its ``rtol``, 0.04%; every key is a
  grid point).
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass, field, replace

import numpy as np

from .. import METHODS
from ..validation import ANGLE_UNITS
from ._files import atomic_file
from .tables import UNIFORM_NOTE, _cell, accuracy_text

#: A path longer than this times SLERP's (the shortest path through the keys) is warned about.
LONG_PATH_RATIO = 1.5
#: A hold (two equal consecutive keys) the curve leaves by more than this (degrees) is warned
#: about: the tool would wander while it should dwell.
HOLD_WARN_DEG = 0.1
#: At most this many points per curve drawn (on the sphere and in the rate plots).
DRAW_POINTS = 3000
#: Keys labelled on the sphere (by their index, the knot numbers of the tables) up to this many.
LABELLED_KEYS = 30
#: Interior knots marked as lines in the rate plots up to this many.
KNOT_LINES = 100
#: Knot tables in full (stdout and page) up to this many interior knots.
FULL_TABLE_KNOTS = 200
#: Beyond :data:`FULL_TABLE_KNOTS`, the knots with the largest relative jumps shown.
WORST_KNOTS = 20
#: Samples of :func:`quatplan.path_metrics` per method, in all.
METRIC_SAMPLES = 60_000
#: Samples of each timed motion for its peaks (at least 4001, about 4 per segment, at most this).
TIMED_SAMPLES = 60_000
#: A sampled trajectory has at most this many rows unless asked for more (``check
#: --max-samples``): about 170 bytes a row on disk (340 MB), and 21 bytes a row in memory
#: (the times) beyond the analysis; measured for issue 15.
MAX_SAMPLE_ROWS = 2_000_000
#: ``check`` and ``report --poses`` read at most this many poses unless asked for more
#: (``--max-poses``): all methods took 630 MB on 20,000 poses and 1.39 GB on 50,000 (peak
#: RSS, issue 15), about 25 MB per 1,000 poses, so 1.15 GB here, within 1.5 GB.
MAX_CHECK_POSES = 40_000
#: An end rate is rounding, not motion, below this fraction of the path's own scale (its
#: length, at least 1 rad, per parameter span; per span squared for accelerations): far above
#: double rounding (1e-16) and far below any motion worth a warning.
ROUNDING = 1e-12
#: Listed items (knots, holds) in one warning, at most.
LISTED = 10

SAMPLE_COLUMNS = (
    "t_s",
    "w",
    "x",
    "y",
    "z",
    "wx_rad_s",
    "wy_rad_s",
    "wz_rad_s",
    "ax_rad_s2",
    "ay_rad_s2",
    "az_rad_s2",
)


@dataclass
class MethodCheck:
    """One method's results in :class:`CheckAnalysis` (see :func:`analyse_poses`).

    Attributes
    ----------
    method : str
    curve : quatplan.Curve or None
    refused : str or None
        The ``ValueError`` message when the method cannot be used for these keys (then
        ``curve``, ``smoothness``, ``metrics`` are None).
    smoothness : quatplan.SmoothnessReport
    swings : list of quatplan.HoldExcursion
        The segments along which the curve goes farther from both its keys than they are
        apart (:func:`quatplan.smoothness.segment_swings`).
    metrics : quatplan.PathMetrics
    timing : quatplan.metrics.TimedPath or None
        With limits: the time-optimal motion and its facts.
    timing_error : str or None
        The message when the path could not be timed.
    tool : quatplan.app.check_tool.ToolCheck or None
        With linear limits: the tool path (positions and orientations) timed within all four.
    tool_error : str or None
        The message when the tool path could not be timed.
    warnings : list of str
    drawing : dict
        Decimated samples for the page: ``hopf`` (N, 3), ``axes`` (N, 3, 3), ``omega`` and
        ``alpha`` (lists of (x, values) pieces), ``rates_note``.
    """

    method: str
    curve: object = None
    refused: str | None = None
    smoothness: object = None  # SmoothnessReport
    swings: list = field(default_factory=list)
    metrics: object = None  # PathMetrics
    timing: object = None  # metrics.TimedPath
    timing_error: str | None = None
    warnings: list = field(default_factory=list)
    drawing: dict = field(default_factory=dict)
    tool: object = None  # check_tool.ToolCheck
    tool_error: str | None = None


@dataclass
class CheckAnalysis:
    """What :func:`analyse_poses` found; :func:`format_check_text` and
    :func:`build_check_page` show it.

    Attributes
    ----------
    keys : ndarray, shape (n, 4)
        The keys as the curves use them (unit, hemisphere-consistent).
    times : ndarray, shape (n,), or None
        Key times (s); None: the parameter is u.
    lines : ndarray of int, shape (n,), or None
        The file line of each key.
    methods : dict of str -> MethodCheck
    slerp_length : float
        SLERP's path length (rad), the shortest path through the keys.
    per_segment : int
        Samples per segment of the path metrics.
    limits : (float, float) or None
        ``(omega_max, alpha_max)`` (rad/s, rad/s^2) when the paths were timed.
    spacing : str
        Where the key times come from: "keys" (the file's own, or none), "uniform", "chord" or
        "centripetal" (``check --spacing``).
    positions : ndarray, shape (n, 3), or None
        The key positions (:attr:`quatplan.Poses.positions`, read-only) in ``length_unit``, or
        None without them. They are carried, not timed: the timing is the orientation's.
    length_unit : str or None
        ``"mm"`` or ``"m"`` with positions, else None.
    angle_unit : str
        The unit the text and the page show angular rates in: ``"rad"`` or ``"deg"``
        (``check --angle-unit``); every rate and limit here stays in radians.
    linear_limits : (float, float) or None
        ``(v_max, a_max)`` (``length_unit`` per second, per second squared) when the tool
        paths were timed (:mod:`quatplan.app.check_tool`).
    """

    keys: np.ndarray
    times: np.ndarray | None
    lines: np.ndarray | None
    methods: dict
    slerp_length: float
    per_segment: int
    limits: tuple | None = None
    spacing: str = "keys"
    positions: np.ndarray | None = None
    length_unit: str | None = None
    angle_unit: str = "rad"
    linear_limits: tuple | None = None

    @property
    def param(self) -> str:
        return "u" if self.times is None else "t"

    @property
    def n_keys(self) -> int:
        return len(self.keys)

    @property
    def usable(self) -> dict:
        """The methods that were not refused."""
        return {m: c for m, c in self.methods.items() if c.refused is None}


# ------------------------------------------------------------------------------ analysis ----


def metric_samples_per_segment(n_keys: int) -> int:
    """Samples per segment for :func:`quatplan.path_metrics`: 201, fewer for many keys so that a
    method costs about :data:`METRIC_SAMPLES` samples, at least 3."""
    return int(min(201, max(3, METRIC_SAMPLES // max(n_keys - 1, 1))))


def _knot_line(analysis_lines, knot: int) -> str:
    return "" if analysis_lines is None else f" (line {int(analysis_lines[knot])})"


def _listed(items, limit: int = LISTED) -> str:
    items = [str(i) for i in items]
    if len(items) <= limit:
        return ", ".join(items)
    return ", ".join(items[:limit]) + f" and {len(items) - limit:,} more"


def _drawing(curve) -> dict:
    """Decimated samples to draw: the Hopf image, the body axes, speed and acceleration."""
    from .._geometry import body_axes
    from .._hopf import hopf

    lo, hi = curve.domain
    nseg = curve.n_keys - 1
    u = np.linspace(lo, hi, DRAW_POINTS)
    if curve.n_keys <= DRAW_POINTS // 4:
        u = np.union1d(u, curve.knots)
    q = curve(u)
    out = {"hopf": hopf(q), "axes": body_axes(q)}
    if 3 * nseg <= DRAW_POINTS:
        per = min(201, DRAW_POINTS // nseg)
        out["omega"] = curve.segment_samples(per, 1)
        out["alpha"] = curve.segment_samples(per, 2)
        out["rates_note"] = f"{per} samples per segment, one-sided at the knots"
    else:
        u = np.linspace(lo, hi, DRAW_POINTS)
        out["omega"] = [(u, curve(u, 1))]
        out["alpha"] = [(u, curve(u, 2))]
        out["rates_note"] = (
            f"decimated: {DRAW_POINTS:,} samples evenly in {curve.param} over "
            f"{nseg:,} segments, so jumps at knots are not resolved (the knot "
            "table measures them)"
        )
    return out


def kink_kinds(report):
    """The knots of a report that are not C1, in two lists: ``(corners, speed_jumps)``.

    A corner is a knot where the direction of the angular velocity jumps (by more than
    :data:`quatplan.timing.KINK_ANGLE`), or where it is zero on one side only (below 1e-6 of
    the knot's own larger one-sided speed): the arm must stop there. At
    a speed jump only the magnitude jumps (the path turns on smoothly), so a motion timed along
    the path passes it. The same criterion as :func:`quatplan.time_optimal`'s stops.
    """
    from .._geometry import vector_angle
    from ..timing import KINK_ANGLE

    bad = [k for k in report if not k.c1]
    if not bad:
        return [], []
    wl = np.array([k.omega_left for k in bad])
    wr = np.array([k.omega_right for k in bad])
    # zero relative to the knot's own rates, not the path's peak
    nl, nr = np.linalg.norm(wl, axis=-1), np.linalg.norm(wr, axis=-1)
    zero = 1e-6 * np.maximum(nl, nr)
    zl = nl <= zero
    zr = nr <= zero
    angle = np.nan_to_num(vector_angle(wl, wr), nan=0.0)
    corner = (zl != zr) | (~zl & ~zr & (angle > KINK_ANGLE))
    return (
        [k for k, c in zip(bad, corner, strict=True) if c],
        [k for k, c in zip(bad, corner, strict=True) if not c],
    )


def _per(param: str) -> str:
    """The unit of time of a curve parameter: "s" for key times, else "u"."""
    return "s" if param == "t" else "u"


def _warnings(
    check: MethodCheck,
    analysis_lines,
    slerp_length: float,
    centripetal_length: float | None = None,
    angle_unit: str = "rad",
) -> list:
    from ..validation import angle_unit_scale

    f, r = angle_unit_scale(angle_unit), angle_unit
    rep, met = check.smoothness, check.metrics
    p, t = check.curve.param, _per(check.curve.param)
    out = []
    corners, speed = kink_kinds(rep)

    def jumps(what, kinks, consequence):
        worst = max(kinks, key=lambda k: k.omega_jump)
        out.append(
            f"{what} at {len(kinks):,} knot(s): {_listed(k.knot for k in kinks)}; the "
            f"largest, {f * worst.omega_jump:.4g} {r}/{t} at knot {worst.knot}"
            f"{_knot_line(analysis_lines, worst.knot)}. {consequence}"
        )

    if corners:
        jumps(
            "kinks (angular velocity jumps)",
            corners,
            "The direction of the angular velocity jumps there: the arm must stop there, or "
            "its angular velocity jumps (an impulse of acceleration).",
        )
    if speed:
        jumps(
            "the angular speed jumps",
            speed,
            "The direction of the angular velocity is continuous there: the path turns on "
            "smoothly and the key times make the jump, so a motion timed along the path "
            "(--omega-max and --alpha-max) passes these knots without stopping.",
        )

    def lines_of(h, before):
        return (
            ""
            if analysis_lines is None
            else f"{before}lines {int(analysis_lines[h.segment])} and "
            f"{int(analysis_lines[h.segment + 1])}"
        )

    moving = [h for h in rep.holds if h.max_angle_deg > HOLD_WARN_DEG]
    for h in moving[:LISTED]:
        out.append(
            f"the hold on segment {h.segment} (keys {h.segment} and {h.segment + 1}"
            f"{lines_of(h, ', ')}, {p} {h.u_start:g} to {h.u_end:g}"
            + (f"; {np.degrees(h.step):.2g} deg apart" if h.step > 0 else "")
            + f") moves: the curve leaves the held pose by up to {h.max_angle_deg:.3g} "
            f"deg (at {p} = {h.at:.4g}); the tool would wander while it should dwell."
        )
    if len(moving) > LISTED:
        out.append(
            f"... and {len(moving) - LISTED:,} more holds that move (over {HOLD_WARN_DEG:g} deg)."
        )
    swings = [h for h in check.swings if h.max_angle_deg > HOLD_WARN_DEG]
    for h in swings[:LISTED]:
        where = lines_of(h, " (") + (")" if analysis_lines is not None else "")
        out.append(
            f"between keys {h.segment} and {h.segment + 1}{where}, "
            f"{np.degrees(h.step):.3g} deg apart, the curve swings up to "
            f"{h.max_angle_deg:.3g} deg away from both (at {p} = {h.at:.4g}): it "
            "detours between them (SLERP does not)."
        )
    if len(swings) > LISTED:
        out.append(
            f"... and {len(swings) - LISTED:,} more segments where the curve swings "
            "farther from both keys than they are apart."
        )
    if slerp_length > 0 and met.path_length > LONG_PATH_RATIO * slerp_length:
        out.append(
            f"the path is {met.path_length / slerp_length:.2f} times as long as SLERP's "
            f"({met.path_length:.4g} rad against {slerp_length:.4g} rad, the shortest "
            "through the keys): it detours between the keys."
            + _spacing_hint(check.method, slerp_length, centripetal_length)
        )
    if not met.starts_and_ends_at_rest:
        # rounding is no speed: below 1e-9 of the peak, or ROUNDING of the path's own scale
        # (its length, at least 1 rad, over its span): 1.7e-17 rad/u between equal keys
        lo, hi = check.curve.domain
        span = hi - lo
        scale = max(met.path_length, 1.0)
        tol_w = max(1e-9 * met.peak_speed, ROUNDING * scale / span)
        tol_a = max(1e-9 * met.peak_acceleration, ROUNDING * scale / span**2)
        ends = []
        for where, w, a in (
            ("starts", met.start_speed, met.start_acceleration),
            ("ends", met.end_speed, met.end_acceleration),
        ):
            if w > tol_w:
                ends.append(f"{where} at |w| = {f * w:.4g} {r}/{t}")
            elif a > tol_a:
                ends.append(f"{where} at rest but with |a| = {f * a:.4g} {r}/{t}^2")
        if ends:
            out.append(
                " and ".join(ends) + ": not at rest; an arm at rest must jump to that "
                "speed (or acceleration) at the end keys."
            )
    return out


def _spacing_hint(method: str, slerp_length: float, centripetal_length) -> str:
    """For a detour the key times make: the path on centripetal times, if that is within
    :data:`LONG_PATH_RATIO` of SLERP's ('' otherwise, or without it)."""
    if centripetal_length is None or not centripetal_length <= LONG_PATH_RATIO * slerp_length:
        return ""
    return (
        f" The key times make the detour: on times from the keys' geometry (--spacing "
        f"centripetal) {method}'s path is {centripetal_length:.4g} rad "
        f"({centripetal_length / slerp_length:.2f} times SLERP's), and --omega-max with "
        "--alpha-max give that path its time-optimal timing."
    )


def _centripetal_length(curve, per: int):
    """The path length of ``curve``'s method on the keys' centripetal times over the same span
    (:func:`quatplan._spacing.spaced_times`), or None where the method refuses them."""
    from .._curve import Curve
    from .._spacing import spaced_times
    from ..metrics import path_metrics

    times, _ = spaced_times(curve.keys, curve.times, "centripetal")
    try:
        return path_metrics(Curve(curve.keys, curve.method, times), per_segment=per).path_length
    except ValueError:
        return None


def _timed(check: MethodCheck, omega_max: float, alpha_max: float, angle_unit: str = "rad") -> None:
    """Time the method's path (as :func:`quatplan.metrics.compare_timings` does, with the
    sample counts bounded); sets ``check.timing``, or ``timing_error``."""
    from ..metrics import time_path

    curve, met = check.curve, check.metrics
    try:
        timing = time_path(
            curve,
            omega_max,
            alpha_max,
            samples=int(min(TIMED_SAMPLES, max(4001, 4 * (curve.n_keys - 1) + 1))),
            uniform_samples=int(min(max(4001, 200 * (curve.n_keys - 1) + 1), 4 * METRIC_SAMPLES)),
            metrics=met,
        )
    except ValueError as exc:
        check.timing_error = str(exc)
        check.warnings.append(f"its path could not be timed: {exc}")
        return
    check.timing = timing
    f = ANGLE_UNITS[angle_unit]
    for name, peak, limit, unit in (
        ("angular speed", timing.peak_speed, omega_max, f"{angle_unit}/s"),
        ("angular acceleration", timing.peak_acceleration, alpha_max, f"{angle_unit}/s^2"),
    ):
        if peak > 1.001 * limit:  # time_optimal promises 0.1%: a safety net
            check.warnings.append(
                f"the timed motion's {name} reaches {f * peak:.4g} {unit}, "
                f"{100 * (peak / limit - 1):.2f}% over the limit {f * limit:g} when sampled "
                "densely, beyond the 0.1% quatplan.time_optimal promises."
            )


def _checked_positions(positions, length_unit, n):
    """(positions (n, 3) read-only float64, unit), or (None, None); ValueError otherwise."""
    from ..poses_io import LENGTH_UNITS
    from ..validation import as_float_array

    if positions is None:
        if length_unit is not None:
            raise ValueError(f"Expected no length_unit without positions, got {length_unit!r}")
        return None, None
    if not isinstance(length_unit, str) or length_unit not in LENGTH_UNITS:
        raise ValueError(
            f"Expected length_unit to be one of {', '.join(LENGTH_UNITS)} with "
            f"positions, got {length_unit!r}"
        )
    arr = as_float_array(positions, "positions", last=3)
    if arr.shape != (n, 3):
        raise ValueError(f"Expected positions of shape ({n}, 3), one per key, got {arr.shape}")
    arr = arr.copy()
    arr.setflags(write=False)
    return arr, length_unit


def analyse_poses(
    keys,
    methods=None,
    *,
    times=None,
    lines=None,
    omega_max=None,
    alpha_max=None,
    progress=None,
    spacing="keys",
    hold_tol=None,
    positions=None,
    length_unit=None,
    angle_unit="rad",
    v_max=None,
    a_max=None,
) -> CheckAnalysis:
    """Everything ``python -m quatplan check`` reports, for each method.

    Parameters
    ----------
    keys : array-like, shape (n, 4)
        Unit key quaternions ``(w, x, y, z)``, n >= 2.
    methods : list of str, optional
        Names in :data:`quatplan.METHODS` (default all of them).
    times : array-like, shape (n,), optional
        Key times (s); without them the parameter is u, one unit per segment.
    lines : array-like of int, shape (n,), optional
        The file line of each key (:attr:`quatplan.Poses.lines`), named in the warnings.
    omega_max, alpha_max : float, optional
        Limits (rad/s, rad/s^2), both or neither: each method's path is then timed.
    progress : callable, optional
        Called with a line of text before each slow step (the timing).
    spacing : {"keys", "uniform", "chord", "centripetal"}
        Where ``times`` come from (``check --spacing``; :func:`quatplan._spacing.spaced_times`
        made them), named in the text and on the page. Unless "centripetal", a method whose path
        is more than :data:`LONG_PATH_RATIO` times SLERP's is also built on centripetal times,
        and its warning says whether those give a path close to SLERP's.
    hold_tol : float, optional
        Consecutive keys closer than this rotation angle (rad) are a hold (default
        :data:`quatplan.HOLD_TOL`, 0.001 deg): ``c2`` stops at both, and every method's
        excursion there is measured and warned about (``check --hold-tol``, in degrees).
    positions : array-like, shape (n, 3), optional
        The key positions (:attr:`quatplan.Poses.positions`), finite; with ``length_unit``.
        Timed with the orientations when ``v_max`` and ``a_max`` are given, else carried.
    length_unit : {"mm", "m"}, optional
        The unit of ``positions``; required with them, refused without.
    angle_unit : {"rad", "deg"}
        The unit the warnings, the text and the page show angular rates in (``check
        --angle-unit``); ``omega_max`` and ``alpha_max`` are in radians whatever it is.
    v_max, a_max : float, optional
        Limits on the TCP's linear velocity and acceleration (``length_unit`` per second, per
        second squared), both or neither, with positions and the angular limits: each
        method's tool path is then timed within all four
        (:func:`quatplan.app.check_tool.time_tools`).

    Returns
    -------
    CheckAnalysis
        A method that cannot be used for these keys (a ``ValueError`` from its curve, e.g.
        scipy's spline refused, SQUAD undefined) is kept with ``refused`` set to the message.

    Raises
    ------
    ValueError
        For bad keys, times, methods or limits: problems of the input itself, shared by every
        method.
    """
    from .._algebra import _rotation_angle
    from .._curve import Curve
    from ..metrics import path_metrics
    from ..smoothness import knot_smoothness, segment_swings

    methods = list(METHODS) if methods is None else list(methods)
    if not methods:
        raise ValueError("Expected at least one method")
    for m in methods:
        if m not in METHODS:
            raise ValueError(f"Expected methods in {', '.join(METHODS)}, got {m!r}")
    if (omega_max is None) != (alpha_max is None):
        raise ValueError("Expected omega_max and alpha_max together (both or neither)")
    if (v_max is None) != (a_max is None):
        raise ValueError("Expected v_max and a_max together (both or neither)")
    if v_max is not None and (omega_max is None or positions is None):
        raise ValueError(
            "v_max and a_max time a tool path: they need positions and omega_max, alpha_max"
        )
    from .._spacing import SPACINGS
    from ..validation import angle_unit_scale, check_choice

    check_choice(spacing, "spacing", ("keys", *SPACINGS))
    f = angle_unit_scale(angle_unit)
    limits = None
    if omega_max is not None:
        from ..timing.solve import check_limit

        limits = (
            float(check_limit(omega_max, "omega_max", False)),
            float(check_limit(alpha_max, "alpha_max", False)),
        )
    linear = None
    if v_max is not None:
        unit = "length units/s or /s^2"
        linear = (
            float(check_limit(v_max, "v_max", False, unit)),
            float(check_limit(a_max, "a_max", False, unit)),
        )
    # SLERP: the shortest path through the keys, and the check of the keys and times
    reference = Curve(keys, "slerp", times)
    positions, length_unit = _checked_positions(positions, length_unit, reference.n_keys)
    k = reference.keys
    slerp_length = float(_rotation_angle(k[:-1], k[1:]).sum())
    lines = None if lines is None else np.asarray(lines)
    per = metric_samples_per_segment(reference.n_keys)
    out = {}
    for m in methods:
        check = MethodCheck(method=m)
        out[m] = check
        try:
            curve = (
                reference
                if m == "slerp"
                else Curve(
                    keys,
                    m,
                    times,
                    **({"hold_tol": hold_tol} if m == "c2" and hold_tol is not None else {}),
                )
            )
            check.curve = curve
            check.smoothness = knot_smoothness(curve, hold_tol=hold_tol)
            check.swings = segment_swings(curve, hold_tol=hold_tol)
            check.metrics = path_metrics(curve, per_segment=per)
            check.drawing = _drawing(curve)
        except ValueError as exc:
            out[m] = MethodCheck(
                method=m, refused=str(exc), warnings=[f"refused for these keys: {exc}"]
            )
            continue
        detour = slerp_length > 0 and check.metrics.path_length > LONG_PATH_RATIO * slerp_length
        geometric = _centripetal_length(curve, per) if detour and spacing != "centripetal" else None
        check.warnings.extend(_warnings(check, lines, slerp_length, geometric, angle_unit))
    analysis = CheckAnalysis(
        keys=k,
        times=reference.times,
        lines=lines,
        methods=out,
        slerp_length=slerp_length,
        per_segment=per,
        limits=limits,
        spacing=spacing,
        positions=positions,
        length_unit=length_unit,
        angle_unit=angle_unit,
        linear_limits=linear,
    )
    if limits is not None:
        for m, check in analysis.usable.items():
            if progress is not None:
                progress(
                    f"timing {m} within |w| <= {f * limits[0]:g} {angle_unit}/s, |a| <= "
                    f"{f * limits[1]:g} {angle_unit}/s^2 ..."
                )
            _timed(check, *limits, angle_unit)
    if linear is not None:
        from .check_tool import time_tools

        time_tools(analysis, *linear, progress)
    return analysis


# ---------------------------------------------------------------------------------- text ----


def short_verdict(report) -> str:
    """:attr:`SmoothnessReport.verdict` with at most :data:`LISTED` knots named."""
    if report.c2:
        return "C2"
    if report.c1:
        bad = [k.knot for k in report if not k.c2]
        return f"C1, not C2 at {len(bad):,} knot(s): {_listed(bad)}"
    bad = [k.knot for k in report if not k.c1]
    return f"kinks (not C1) at {len(bad):,} knot(s): {_listed(bad)}"


def _worst_knots(report, count: int | None = None) -> list:
    """Indices (into the report) of the knots with the largest relative jumps (at most
    ``count``, default :data:`WORST_KNOTS`), in knot order."""
    count = WORST_KNOTS if count is None else count
    score = np.array([max(k.omega_jump_rel * 1e6, k.alpha_jump_rel) for k in report])
    if score.size <= count:
        return list(range(score.size))
    return sorted(np.argsort(-score, kind="stable")[:count].tolist())


def knot_summary(report) -> str:
    """One line: how many interior knots are C2, C1 only, kinks."""
    n = len(report)
    c2 = sum(k.c2 for k in report)
    c1 = sum(k.c1 and not k.c2 for k in report)
    return f"{n:,} interior knots: {c2:,} C2, {c1:,} C1 but not C2, {n - c2 - c1:,} kinks (not C1)"


def knot_table_text(
    report, full: bool | None = None, short: bool = False, angle_unit: str = "rad"
) -> str:
    """The knot table of one method as text: ``repr(report)`` in full up to
    :data:`FULL_TABLE_KNOTS` knots (or with ``full=True``; ``short=True`` names at most
    :data:`LISTED` knots in its verdict); else the header, a summary line, the
    :data:`WORST_KNOTS` knots with the largest relative jumps, and the holds."""
    if full is None:
        full = len(report) <= FULL_TABLE_KNOTS
    per = _per(report.param)
    head = (
        f"Knot smoothness of {report.method} (rtol {report.rtol:g}; w in "
        f"{angle_unit}/{per}, a in {angle_unit}/{per}^2, Hopf tangent angle in deg): "
        f"{short_verdict(report)}"
    )
    if full:
        lines = report.table_lines(per=per, angle_unit=angle_unit)
        return "\n".join([head] + lines[1:]) if short else "\n".join(lines)
    worst = _worst_knots(report)
    # only the lines shown are formatted
    lines = report.table_lines(worst, per=per, angle_unit=angle_unit)
    rows = lines[2 : 2 + len(worst)]
    holds = lines[2 + len(worst) :]
    shown = holds[:LISTED] + (
        [f"... and {len(holds) - LISTED:,} more holds"] if len(holds) > LISTED else []
    )
    return "\n".join(
        [
            head,
            knot_summary(report) + f"; the {len(rows)} with the largest "
            "relative jumps (all of them on the page):",
            lines[1],
        ]
        + rows
        + shown
    )


def recommendation(analysis: CheckAnalysis):
    """The method to hand the robot: ``(method or None, the one-line verdict)``.

    Among the methods that are C2 at every knot and have no warning (at rest at both ends, no
    kink, no moving hold or swing, no detour), the fastest within the limits where the paths
    were timed (``c2`` where it ties, within the durations' accuracies), else ``c2`` if it
    is one of them, else the first in :data:`quatplan.METHODS`. Without one, none: the line
    names the warnings to read.
    """
    from .tables import fastest

    usable = analysis.usable
    clean = [m for m, c in usable.items() if not c.warnings and c.smoothness.c2]
    warned = {m: len(c.warnings) for m, c in analysis.methods.items() if c.warnings}
    others = (
        f" {sum(warned.values()):,} warning(s) on "
        + ", ".join(f"{m} ({k})" for m, k in warned.items())
        + "."
        if warned
        else " No warnings."
    )
    if not clean:
        return None, (
            "Verdict: no method is C2 without warnings for these poses; read the warnings." + others
        )
    timed = {m: usable[m].timing for m in clean if usable[m].timing is not None}
    if timed:
        best, ties = fastest(timed)
        pick = "c2" if "c2" in timed and (best == "c2" or "c2" in ties) else best
        t = timed[pick]
        timing = (
            f", {t.duration:.4g} s within the limits ("
            f"{accuracy_text(t.accuracy)} from the optimum"
            + (
                ", as fast as " + ", ".join(m for m in [best, *ties] if m != pick)
                if len(ties)
                else ""
            )
            + ")"
        )
    else:
        pick = "c2" if "c2" in clean else next(m for m in METHODS if m in clean)
        timing = "" if analysis.limits is not None else "; --omega-max and --alpha-max time it"
    return pick, (
        f"Verdict: {pick} (C2 at every knot, at rest at both ends, no warnings{timing})." + others
    )


def format_check_text(analysis: CheckAnalysis) -> str:
    """What ``python -m quatplan check`` prints: the knot table of each method, the metrics
    table, the timing table with limits, and the warnings."""
    from .tables import format_method_comparison, format_timings

    out = [recommendation(analysis)[1]]
    for m, c in analysis.methods.items():
        out.append("")
        if c.refused is not None:
            out.append(f"{m}: refused for these keys: {c.refused}")
        else:
            out.append(knot_table_text(c.smoothness, angle_unit=analysis.angle_unit))
    usable = analysis.usable
    if usable:
        out += [
            "",
            f"Path metrics ({analysis.per_segment} samples per segment; the shortest "
            f"path through the keys, SLERP's, is {analysis.slerp_length:.4f} rad"
            + _spacing_words(analysis)
            + "):",
            format_method_comparison(
                {m: (c.smoothness, c.metrics) for m, c in usable.items()},
                per=_per(analysis.param),
                angle_unit=analysis.angle_unit,
            ),
        ]
    if analysis.limits is not None:
        timed = {m: c.timing for m, c in usable.items() if c.timing is not None}
        f, r = ANGLE_UNITS[analysis.angle_unit], analysis.angle_unit
        out += [
            "",
            f"Time-optimal rest-to-rest motion within |w| <= "
            f"{f * analysis.limits[0]:g} {r}/s and |a| <= {f * analysis.limits[1]:g} "
            f"{r}/s^2 (time_optimal):",
        ]
        if timed:
            # format_timings lists every stop: at most LISTED here, the count below
            many = {m: x for m, x in timed.items() if len(x.stops) > LISTED}
            out.append(
                format_timings(
                    {
                        m: replace(x, stops=x.stops[:LISTED]) if m in many else x
                        for m, x in timed.items()
                    },
                    angle_unit=analysis.angle_unit,
                )
            )
            out += [
                f"{m} stops at {len(x.stops):,} knots: {_listed(x.stops)}" for m, x in many.items()
            ]
            out.append(timing_grid_note(analysis))
        else:
            out.append("(no method could be timed)")
    from .check_tool import tool_text, untimed_positions_line

    out += tool_text(analysis)
    line = untimed_positions_line(analysis)
    if line is not None:
        out += ["", line]
    warn = [(m, w) for m, c in analysis.methods.items() for w in c.warnings]
    out += ["", "Warnings:" if warn else "Warnings: none"]
    out += [f"- {m}: {w}" for m, w in warn]
    return "\n".join(out).lstrip("\n")


def _spacing_words(analysis: CheckAnalysis) -> str:
    """'; key times from --spacing X' when the curves are not on the file's own times."""
    return "" if analysis.spacing == "keys" else f"; key times from --spacing {analysis.spacing}"


def timing_grid_note(analysis: CheckAnalysis) -> str:
    """How close each duration is to the converged optimum (time_optimal's accuracy)."""
    worst = max(
        (c.timing.accuracy for c in analysis.usable.values() if c.timing is not None),
        default=float("nan"),
    )
    return (
        "Each duration is within the time-optimal motion's accuracy of the converged "
        f"optimum (at most {100 * worst:.3g}% here: the change of the duration when its "
        "grid is halved), and the motion is within the limits wherever it is sampled."
    )


# ---------------------------------------------------------------------------------- page ----

CHECK_CSS = """\
table.qp-table { border-collapse: collapse; font-size: 13px; margin: 0.4em 0 1em; }
table.qp-table th, table.qp-table td { border: 1px solid var(--qp-rule); padding: 0.25em 0.5em;
  text-align: right; white-space: nowrap; }
table.qp-table th { background: #f0f0f0; text-align: center; white-space: normal;
  vertical-align: bottom; }
table.qp-table td.qp-text { text-align: left; white-space: normal; min-width: 9em; }
div.qp-scroll { overflow-x: auto; }
table.qp-table tr.qp-bad td { color: #b3261e; }
ul.qp-warnings { background: #fff4e5; border-left: 4px solid #D55E00;
  padding: 0.5em 0.5em 0.5em 2em; margin: 0.5em 0 1em; }
ul.qp-warnings li { margin: 0.2em 0; }
p.qp-fine { background: #eef7ee; border-left: 4px solid #1b7a1b; padding: 0.4em 0.8em; }
p.qp-verdict { font-weight: bold; border-left: 4px solid #1f4e9c; padding: 0.4em 0.8em; }
.qp-pair { display: flex; flex-wrap: wrap; gap: 0.5em; }
details.qp-full pre { font-size: 12px; max-height: 40em; overflow: auto; }
pre.qp-text { font-size: 12px; overflow-x: auto; }
"""

_TABLE_RE = "qp-table"


def _esc(text) -> str:
    return html.escape(str(text), quote=True)


def _table(head, rows, bad=None) -> str:
    """An HTML table; ``rows`` of cell strings (already escaped); ``bad`` marks rows."""
    out = [
        f'<div class="qp-scroll"><table class="{_TABLE_RE}"><thead><tr>'
        + "".join(f"<th>{h}</th>" for h in head)
        + "</tr></thead><tbody>"
    ]
    for j, row in enumerate(rows):
        cls = ' class="qp-bad"' if bad is not None and bad[j] else ""
        out.append(
            f"<tr{cls}>"
            + "".join(c if c.startswith("<td") else f"<td>{c}</td>" for c in row)
            + "</tr>"
        )
    out.append("</tbody></table></div>")
    return "\n".join(out)


def _knot_rows(report, lines, indices, angle_unit="rad"):
    from ..smoothness import _shown

    f = ANGLE_UNITS[angle_unit]
    rows, bad = [], []
    for j in indices:
        k = report[j]
        angle = "undefined" if np.isnan(k.hopf_tangent_angle) else f"{k.hopf_tangent_angle_deg:.3f}"
        row = [str(k.knot)]
        if lines is not None:
            row.append(str(int(lines[k.knot])))
        row += [
            f"{k.u:.6g}",
            _shown(f * k.omega_jump, k.omega_jump_rel, 0, 3),
            _shown(k.omega_jump_rel, k.omega_jump_rel, 0, 2, True),
            _shown(f * k.alpha_jump, k.alpha_jump_rel, 0, 3),
            _shown(k.alpha_jump_rel, k.alpha_jump_rel, 0, 2, True),
            angle,
            "yes" if k.c1 else "no",
            "yes" if k.c2 else "no",
        ]
        rows.append([_esc(c) for c in row])
        bad.append(not k.c1)
    return rows, bad


def knot_table_html(report, lines=None, angle_unit: str = "rad") -> str:
    """The knot table of one method as HTML (see :func:`knot_table_text` for large tables),
    its jumps in ``angle_unit`` ("rad" or "deg") per unit of the parameter."""
    p = _per(report.param)
    r = _esc(angle_unit)
    head = (
        ["knot"]
        + (["line"] if lines is not None else [])
        + [
            _esc(report.param) + (" (s)" if p == "s" else ""),
            f"|&omega; jump| ({r}/{p})",
            "rel",
            f"|&alpha; jump| ({r}/{p}&sup2;)",
            "rel",
            "Hopf tangent angle (deg)",
            "C1",
            "C2",
        ]
    )
    n = len(report)
    verdict = (
        f"<p><strong>Verdict: {_esc(short_verdict(report))}</strong> "
        f"(relative tolerance {report.rtol:g}).</p>"
    )
    if n == 0:
        return verdict + "<p>Two keys: no interior knot.</p>"
    if n <= FULL_TABLE_KNOTS:
        rows, bad = _knot_rows(report, lines, range(n), angle_unit)
        return verdict + _table(head, rows, bad)
    idx = _worst_knots(report)
    rows, bad = _knot_rows(report, lines, idx, angle_unit)
    full = knot_table_text(report, full=True, short=True, angle_unit=angle_unit)
    return (
        verdict + f"<p>{_esc(knot_summary(report))}. The table shows the {len(idx)} knots "
        f"with the largest relative jumps; all {n:,} rows are in the collapsed section "
        "below (plain text).</p>"
        + _table(head, rows, bad)
        + f'<details class="qp-full"><summary>all {n:,} knots of {_esc(report.method)}'
        f"</summary><pre>{_esc(full)}</pre>"
        "</details>"
    )


def _metrics_table(analysis: CheckAnalysis) -> str:
    p = _per(analysis.param)
    f, u = ANGLE_UNITS[analysis.angle_unit], _esc(analysis.angle_unit)
    head = [
        "method",
        "verdict",
        "path (rad)",
        "&times; SLERP's",
        f"peak |&omega;| ({u}/{p})",
        f"peak |&alpha;| ({u}/{p}&sup2;)",
        f"|&omega;| at the ends ({u}/{p})",
        f"|&alpha;| at the ends ({u}/{p}&sup2;)",
        f"largest |&omega;| jump ({u}/{p})",
        "hold excursion (deg)",
    ]
    rows, bad = [], []
    for m, c in analysis.methods.items():
        if c.refused is not None:
            rows.append(
                [_esc(m), f'<td class="qp-text" colspan="9">refused: {_esc(c.refused)}</td>']
            )
            bad.append(True)
            continue
        r, t = c.smoothness, c.metrics
        tol_w = 1e-9 * max(t.peak_speed, 1e-300)
        tol_a = 1e-9 * max(t.peak_acceleration, 1e-300)

        def end(x, tol):
            return "0" if x <= tol else f"{f * x:.4g}"

        ratio = t.path_length / analysis.slerp_length if analysis.slerp_length > 0 else 1.0
        hold = f"{np.degrees(r.max_hold_excursion):.3g}" if r.holds else "-"
        rows.append(
            [
                _esc(m),
                f'<td class="qp-text">{_esc(short_verdict(r))}</td>',
                f"{t.path_length:.4f}",
                f"{ratio:.3f}",
                f"{f * t.peak_speed:.4f}",
                # where the angular velocity jumps, its acceleration is an impulse
                f"{f * t.peak_acceleration:.4f}" if r.c1 else "impulse",
                f"{end(t.start_speed, tol_w)}, {end(t.end_speed, tol_w)}",
                f"{end(t.start_acceleration, tol_a)}, {end(t.end_acceleration, tol_a)}",
                f"{f * t.max_velocity_jump:.4g}",
                hold,
            ]
        )
        bad.append(bool(c.warnings))
    return _table(head, rows, bad)


def _timing_table(analysis: CheckAnalysis) -> str:
    f, u = ANGLE_UNITS[analysis.angle_unit], _esc(analysis.angle_unit)
    head = [
        "method",
        "duration (s)",
        "within (of the optimum)",
        "&ge; L/W (s)",
        "uniform scaling (s)",
        f"peak |&omega;| ({u}/s)",
        f"peak |&alpha;| ({u}/s&sup2;)",
        "stops at knots",
    ]
    rows = []
    for m, c in analysis.usable.items():
        x = c.timing
        if x is None:
            rows.append(
                [_esc(m), f'<td class="qp-text" colspan="7">not timed: {_esc(c.timing_error)}</td>']
            )
            continue

        def num(v, decimals):
            return _cell(v, 9, decimals).strip()  # as in the text table

        stops = _listed(x.stops) if x.stops else "none"
        if x.cusps:
            stops += f"; at {len(x.cusps)} cusp(s) inside segments"
        rows.append(
            [
                _esc(m),
                f"<strong>{num(x.duration, 3)}</strong>",
                _esc(accuracy_text(x.accuracy)),
                num(x.lower_bound, 3),
                num(x.uniform_duration, 3) + ("*" if x.path_at_rest else ""),
                num(f * x.peak_speed, 4),
                num(f * x.peak_acceleration, 4),
                f'<td class="qp-text">{_esc(stops)}</td>',
            ]
        )
    return _table(head, rows)


def _key_markers(points: np.ndarray, name: str):
    """A marker trace for many key points (every k-th, at most DRAW_POINTS), no labels."""
    import plotly.graph_objects as go

    idx = np.unique(
        np.linspace(0, len(points) - 1, min(len(points), DRAW_POINTS)).round().astype(int)
    )
    p = points[idx].astype(np.float32)
    return go.Scatter3d(
        x=p[:, 0],
        y=p[:, 1],
        z=p[:, 2],
        mode="markers",
        name=name,
        marker={"size": 2.5, "color": "#000000"},
        hoverinfo="skip",
    )


def _sphere(
    curves: dict,
    key_points: np.ndarray,
    title: str,
    size=(700, 600),
    labels: bool = True,
    marker_name: str = "keys",
):
    """plotting.sphere_figure with the camera on the key points (plotting.viewpoint), the keys
    labelled by their index (the knot numbers of the tables) if few and ``labels``, else drawn
    as unlabelled markers (every k-th of many)."""
    from .plotting import camera_eye_towards, sphere_figure, viewpoint

    n = len(key_points)
    labelled = (
        {str(i): p for i, p in enumerate(key_points)} if labels and n <= LABELLED_KEYS else None
    )
    fig = sphere_figure(
        curves, labelled, title=title, camera_eye=camera_eye_towards(viewpoint(key_points))
    )
    if labelled is None:
        fig.add_trace(_key_markers(key_points, marker_name))
    fig.update_layout(width=size[0], height=size[1])
    return fig


#: Draws each figure of the page when it comes near the viewport (3-D scenes cost a WebGL
#: context and, in software rendering, about 2 s each: a page of 19 figures would take 30 s
#: to open). Without IntersectionObserver every figure is drawn at once.
LAZY_SCRIPT = """<script>
(function () {
  function draw(div) {
    if (div.dataset.drawn) return;
    div.dataset.drawn = "1";
    var fig = JSON.parse(document.getElementById(div.id + "-json").textContent);
    // narrower than the figure (a small window): drawn at the column's width
    var room = div.parentElement.clientWidth;
    if (fig.layout.width && room && fig.layout.width > room) {
      fig.layout.width = room;
      div.style.width = room + "px";
    }
    Plotly.newPlot(div, fig.data, fig.layout, {displaylogo: false});
  }
  var divs = document.querySelectorAll("div.qp-figure");
  if (!("IntersectionObserver" in window)) { divs.forEach(draw); return; }
  var near = new IntersectionObserver(function (entries) {
    entries.forEach(function (e) {
      if (e.isIntersecting) { near.unobserve(e.target); draw(e.target); }
    });
  }, {rootMargin: "400px 0px"});
  divs.forEach(function (d) { near.observe(d); });
})();
</script>"""


class _Figures:
    """Numbered plotly figures of one page (ids in order, the same on every run), each a
    ``<div class="qp-figure">`` of the figure's size and its JSON (:func:`plotly_json`) in a
    ``<script type="application/json">``, drawn by :data:`LAZY_SCRIPT`."""

    def __init__(self):
        self.count = 0

    def html(self, fig) -> str:
        import json

        from .plotting import plotly_json

        self.count += 1
        data = plotly_json(fig)
        layout = data.get("layout", {})
        name = f"quatplan-check-{self.count}"
        # no "<" in a script element's data: nothing in it can close it (or open a comment)
        text = json.dumps(data, separators=(",", ":")).replace("<", "\\u003c")
        return (
            f'<div id="{name}" class="qp-figure" style="width:{int(layout["width"])}px;'
            f'max-width:100%;height:{int(layout["height"])}px"></div>\n'
            f'<script type="application/json" id="{name}-json">{text}</script>'
        )


def _inline_head(page: str) -> str:
    """The page of :func:`quatplan.app.html_page.page` made standalone: its style, and plotly.js,
    inlined; MathJax (the page has no maths) and the report's navigation bars removed."""
    from . import html_page

    replaced = page
    link_css = f'<link rel="stylesheet" href="{html_page.STATIC}/quatplan.css">'
    swaps = [
        (
            html_page.head(html_page.STATIC, plotly=True),
            "<style>\n"
            + html_page.CSS
            + CHECK_CSS
            + "</style>\n"
            + '<script>window.PlotlyConfig = {MathJaxConfig: "local"};</script>\n<script>'
            + html_page.plotly_js_file().read_text(encoding="utf-8")
            + "</script>",
        ),
        (html_page.nav(None, None, index=None), ""),
        (html_page.nav(None, None, index=None, bottom=True), ""),
    ]
    for old, new in swaps:
        if replaced.count(old) != 1:
            raise RuntimeError(
                "quatplan.app.html_page.page() changed: the check page cannot "
                f"inline its head ({old[:60]!r} not found once)"
            )
        replaced = replaced.replace(old, new)
    if link_css in replaced or "<script src=" in replaced:
        raise RuntimeError("the check page would load a file from elsewhere")
    return replaced


def build_check_page(
    analysis: CheckAnalysis, title: str, source: str = "", description: str = ""
) -> str:
    """The standalone offline HTML page of ``python -m quatplan check``.

    Parameters
    ----------
    analysis : CheckAnalysis
        From :func:`analyse_poses`.
    title : str
        Plain text: the page's title.
    source : str
        The poses file, named on the page.
    description : str
        Plain text: what was read (format, number of poses, time base).

    Returns
    -------
    str
        One HTML document: the shared page shell (:func:`quatplan.app.html_page.page`) with its
        style and plotly.js inlined; no request to any other file.
    """
    from .._geometry import body_axes
    from .._hopf import hopf
    from . import html_page
    from .plotting import rates_figure

    figs = _Figures()
    p = analysis.param
    n = analysis.n_keys
    keys = analysis.keys
    hopf_keys = hopf(keys)
    axes_keys = body_axes(keys)  # (n, 3, 3)
    toc, body = [], []
    f, r = ANGLE_UNITS[analysis.angle_unit], analysis.angle_unit
    unit = f"{r}/s" if p == "t" else f"{r} per unit of u"
    intro = (
        f"<p>{_esc(description or f'{n:,} key poses' + (f' from {source}' if source else ''))}. "
        + (
            f"Parameter: the key times t (s), so rates are in {r}/s."
            if p == "t" and analysis.spacing == "keys"
            else f"Parameter: the key times t (s) of --spacing {analysis.spacing}, from the keys' "
            f"geometry, not the file's, so rates are in {r}/s of those times."
            if p == "t"
            else "Parameter: u, one unit per segment (the file has no key times), so rates are per "
            "unit of u, not per second."
        )
        + " Knot j is key j, counted from 0 (line: its line in the file). A smooth-looking "
        "Hopf image is not proof of a smooth motion (notebook 06): the tables measure the "
        "jumps of angular velocity and acceleration at every knot.</p>"
    )
    notes = [f"path metrics from {analysis.per_segment} samples per segment"]
    if n > LABELLED_KEYS:
        notes.append(
            "keys drawn as unlabelled markers"
            + (f" (every {math.ceil(n / DRAW_POINTS)}-th)" if n > DRAW_POINTS else "")
        )
    if n - 2 > FULL_TABLE_KNOTS:
        notes.append(
            f"knot tables over {FULL_TABLE_KNOTS} knots summarised, in full in collapsed sections"
        )
    if n - 2 > KNOT_LINES:
        notes.append(f"knots not marked in the rate plots (over {KNOT_LINES})")
    intro += (
        '<p class="qp-muted">Drawn: at most '
        f"{DRAW_POINTS:,} points per curve, evenly "
        f"in {p}; " + "; ".join(_esc(x) for x in notes) + ".</p>"
    )
    body.append(intro)

    body.append(f'<p class="qp-verdict">{_esc(recommendation(analysis)[1])}</p>')

    # warnings
    toc.append((2, "warnings", "Warnings"))
    warn = [(m, w) for m, c in analysis.methods.items() for w in c.warnings]
    body.append('<h2 id="warnings">Warnings</h2>')
    if warn:
        body.append(
            '<ul class="qp-warnings">'
            + "\n".join(f"<li><strong>{_esc(m)}</strong>: {_esc(w)}</li>" for m, w in warn)
            + "</ul>"
        )
    else:
        body.append(
            '<p class="qp-fine">No warnings: no kink, no moving hold, no detour, '
            "every curve starts and ends at rest.</p>"
        )

    # the metrics of every method
    toc.append((2, "summary", "Every method"))
    body.append('<h2 id="summary">Every method</h2>')
    body.append(
        f"<p>Path length, peak rates and the rates at the first and last key "
        f"(quatplan.path_metrics); SLERP's path, {analysis.slerp_length:.4f} rad, is "
        "the shortest through the keys. Red rows have warnings.</p>"
    )
    body.append(_metrics_table(analysis))

    if analysis.limits is not None:
        W, A = analysis.limits
        toc.append((2, "timing", "Time-optimal motion"))
        body.append('<h2 id="timing">Time-optimal motion</h2>')
        body.append(
            f"<p>The fastest rest-to-rest traversal of each method's path within |&omega;| "
            f"&le; {f * W:g} {r}/s and |&alpha;| &le; {f * A:g} {r}/s&sup2; "
            "(quatplan.time_optimal, "
            "timed along its rotation angle; its grid is refined until the duration "
            "settles). Within: how far the duration may be above the converged optimum (its "
            "change when the grid is halved). The motion stops only where the direction of "
            "travel jumps (a corner) or reverses (a cusp). "
            "L/W: path length over the speed limit, a lower bound. "
            "Uniform scaling: the same path at one constant time scale (* "
            f"{_esc(UNIFORM_NOTE)}).</p>"
        )
        body.append(_timing_table(analysis))
        timed = {m: c.timing for m, c in analysis.usable.items() if c.timing is not None}
        if timed:
            from .plotting import timed_rates_figure

            body.append(
                figs.html(
                    timed_rates_figure(
                        timed,
                        title="timed motions, one method a row (limits dashed)",
                        samples=DRAW_POINTS,
                        angle_unit=r,
                    )
                )
            )

    if analysis.positions is not None:
        from .check_tool import tool_section

        toc.append((2, "tool", "The tool path"))
        body.append(tool_section(analysis, figs))

    # all Hopf images together
    usable = analysis.usable
    if usable:
        toc.append((2, "hopf", "Hopf images"))
        body.append('<h2 id="hopf">Hopf images of every method</h2>')
        body.append(
            "<p>The paper's picture (eq. 10): the body y axis, relabelled. It forgets "
            "the rotation about that axis; the per-method sections add the traces of "
            "all three body axes.</p>"
        )
        body.append(
            figs.html(
                _sphere(
                    {m: c.drawing["hopf"] for m, c in usable.items()},
                    hopf_keys,
                    f"Hopf images: {title}",
                )
            )
        )

    for m, c in analysis.methods.items():
        anchor = f"method-{m}"
        toc.append((2, anchor, _esc(m)))
        body.append(f'<h2 id="{anchor}">{_esc(m)}</h2>')
        if c.refused is not None:
            body.append(
                f'<ul class="qp-warnings"><li>refused for these keys: {_esc(c.refused)}</li></ul>'
            )
            continue
        if c.warnings:
            body.append(
                '<ul class="qp-warnings">'
                + "\n".join(f"<li>{_esc(w)}</li>" for w in c.warnings)
                + "</ul>"
            )
        body.append(knot_table_html(c.smoothness, analysis.lines, r))
        d = c.drawing
        axes = {f"body {a}": d["axes"][:, j, :] for j, a in enumerate("xyz")}
        hopf_fig = _sphere({m: d["hopf"]}, hopf_keys, f"{m}: Hopf image", size=(480, 440))
        axes_fig = _sphere(
            axes,
            axes_keys.reshape(-1, 3),
            f"{m}: body axes x, y, z",
            size=(480, 440),
            labels=False,
            marker_name="keys (x, y, z axes)",
        )
        body.append('<div class="qp-pair">' + figs.html(hopf_fig) + figs.html(axes_fig) + "</div>")
        knots = c.curve.knots[1:-1] if n - 2 <= KNOT_LINES else ()
        rates = rates_figure(
            {m: [(x, f * v) for x, v in d["omega"]]},
            {m: [(x, f * v) for x, v in d["alpha"]]},
            knots=knots,
            title=f"{m}: angular speed and acceleration (world frame)",
            xlabel="t (s)" if p == "t" else "u",
            speed_unit=unit,
            acceleration_unit=(f"{r}/s\u00b2" if p == "t" else f"{r} per unit of u squared"),
        )
        body.append(figs.html(rates))
        body.append(f'<p class="qp-muted">Rates: {_esc(d["rates_note"])}.</p>')

    body.append('<h2 id="text">The same, as text</h2>')
    toc.append((2, "text", "As text"))
    body.append(
        f'<details><summary>what the command printed</summary><pre class="qp-text">'
        f"{_esc(format_check_text(analysis))}</pre></details>"
    )
    body.append(LAZY_SCRIPT)
    page = html_page.page(title, "\n".join(body), plotly=True, index=None, toc=toc)
    return _inline_head(page)


# ------------------------------------------------------------------------------- samples ----


@dataclass(frozen=True)
class TimeBase:
    """Where the sampled trajectory's time comes from (see :func:`time_base`)."""

    kind: str  # "motion" (time-optimal), "times" (the key times)
    start: float
    end: float
    what: str  # for messages and the page


def time_base(analysis: CheckAnalysis, method: str) -> TimeBase:
    """The time base of a sampled trajectory: the time-optimal motion with limits, else the key
    times; ``ValueError`` without either (u is not time)."""
    c = analysis.methods[method]
    if c.refused is not None:
        raise ValueError(f"method {method} is refused for these keys: {c.refused}")
    if analysis.limits is not None:
        if analysis.linear_limits is not None:
            if c.tool is None:
                raise ValueError(f"method {method}'s tool path could not be timed: {c.tool_error}")
            return TimeBase(
                "motion",
                0.0,
                c.tool.duration,
                f"the time-optimal tool motion ({c.tool.duration:.6g} s)",
            )
        if c.timing is None:
            raise ValueError(f"method {method}'s path could not be timed: {c.timing_error}")
        return TimeBase(
            "motion", 0.0, c.timing.duration, f"the time-optimal motion ({c.timing.duration:.6g} s)"
        )
    if analysis.times is not None:
        return TimeBase(
            "times",
            float(analysis.times[0]),
            float(analysis.times[-1]),
            "the key times"
            if analysis.spacing == "keys"
            else f"the key times of --spacing {analysis.spacing}",
        )
    raise ValueError(
        "the keys have no times: u (one unit per segment) is not time; pass "
        "--omega-max and --alpha-max (the time-optimal motion), "
        "--seconds-per-segment S, or a time column"
    )


def sample_times(start: float, end: float, rate: float, rows=None) -> np.ndarray:
    """``start, start + 1/rate, ...``: every time on the rate's grid, the last the first at
    or after ``end`` (where the samples hold the end pose); or those of the row indices
    ``rows`` (a range: a block of them)."""
    # k / rate from start * rate: 0.1 + 2 / 10 is 0.30000000000000004, (1 + 2) / 10 is 0.3
    k = np.arange(sample_row_count(start, end, rate)) if rows is None else np.asarray(rows)
    t = (start * rate + k) / rate
    t[k == 0] = start
    return t


def sample_row_count(start: float, end: float, rate: float) -> int:
    """The number of rows :func:`sample_times` gives (without building them)."""
    steps = (end - start) * rate
    return int(math.ceil(steps * (1 - 1e-12))) + 1


def _shortest(values: np.ndarray) -> np.ndarray:
    """Each number in the fewest digits that read back to it (15, else 17): 0.04, not
    0.040000000000000001."""
    out = np.char.mod("%.15g", values)
    long = out.astype(float) != values
    if long.any():
        out = out.astype("<U25")
        out[long] = np.char.mod("%.17g", values[long])
    return out


#: ``check --samples-format``: a pose format of :data:`quatplan.POSE_FORMATS` (the input's by
#: default), or this: :data:`SAMPLE_COLUMNS`, the rates beside the quaternion.
RATES = "rates"
#: Formats whose header is written in capitals, as their controllers write it.
_UPPER_CASE = ("kuka", "fanuc")


def sample_formats() -> tuple:
    """What ``check --samples-format`` takes: every pose format, then :data:`RATES`."""
    from ..poses_io import POSE_FORMATS

    return (*POSE_FORMATS, RATES)


def sample_columns(
    format: str = RATES,
    positions: bool = False,
    angle_unit: str = "rad",
    length_unit: str | None = None,
) -> tuple:
    """The header of a samples file (:func:`write_samples`).

    Parameters
    ----------
    format : str
        A pose format: ``t_s``, then ``x, y, z`` with ``positions``, then the format's
        documented columns (``t_s,X,Y,Z,A,B,C`` for ``"kuka"``, ``t_s,x,y,z,q1,q2,q3,q4`` for
        ``"abb"``; ``"quaternion"`` is ``w,x,y,z``, or ``qw,qx,qy,qz`` beside a position, so
        that the file reads back). :data:`RATES`: :data:`SAMPLE_COLUMNS`, their rates named in
        ``angle_unit`` (``wx_deg_s``, ``ax_deg_s2``), then with ``positions``
        ``x_<unit>, y_<unit>, z_<unit>`` and the TCP's linear velocity and acceleration
        ``vx_<unit>_s .. az_<unit>_s2`` (after the others, so that the rate columns keep
        their places).
    positions : bool
        Whether the samples carry positions.
    angle_unit : {"rad", "deg"}
        The unit of the rate columns of :data:`RATES` (the pose formats keep their own units).
    length_unit : {"mm", "m"}, optional
        The unit of the positions, named in the :data:`RATES` header.
    """
    from ..poses_io import _FORMATS, POSITION_COLUMNS

    if format == RATES:
        rates = tuple(c.replace("_rad_", f"_{angle_unit}_") for c in SAMPLE_COLUMNS)
        if not positions:
            return rates
        return (
            rates
            + tuple(f"{c}_{length_unit}" for c in POSITION_COLUMNS)
            + tuple(
                f"{k}{c}_{length_unit}_{per}"
                for k, per in (("v", "s"), ("a", "s2"))
                for c in POSITION_COLUMNS
            )
        )
    spec = _FORMATS[format]
    cols = spec.alternatives[0] if positions and not spec.position else spec.columns
    cols = (POSITION_COLUMNS if positions else ()) + tuple(cols)
    if format in _UPPER_CASE:
        cols = tuple(c.upper() for c in cols)
    return ("t_s",) + cols


@dataclass(frozen=True)
class SampleSource:
    """What a samples file is sampled from: ``orientation(t, order)`` (quaternions ``(..., 4)``
    for order 0, world angular velocity and acceleration ``(..., 3)`` for orders 1 and 2) and
    ``position(t, order)`` (``(..., 3)``) or None; ``t`` on the time base of
    :func:`time_base`. ``note`` says why positions are missing where the keys have them."""

    orientation: object
    position: object = None
    note: str = ""

    def __call__(self, t, order: int = 0):
        """``(orientation, position or None)`` of ``order`` at the times ``t``."""
        return (
            self.orientation(t, order),
            None if self.position is None else self.position(t, order),
        )


def sample_source(analysis: CheckAnalysis, method: str) -> SampleSource:
    """The :class:`SampleSource` of one method: its time-optimal motion with limits (with
    linear limits, the tool motion: positions and orientations timed together), else its curve
    on the key times (:func:`time_base`). Positions (where the keys have them): on the key
    times, the method's position counterpart through the key positions
    (:class:`quatplan.ToolPath`, its ``position(t)`` on the curve's own parameter); of a timed
    motion, its ``position(t)`` where it times a tool path. A motion timed without linear
    limits times the orientation alone and has no positions: ``note`` says so."""
    from .check_tool import tool_path

    base = time_base(analysis, method)
    c = analysis.methods[method]
    if base.kind == "motion":
        motion = c.tool.motion if c.tool is not None else c.timing.motion
        if getattr(motion, "tool", None) is not None:
            return SampleSource(motion.orientation, motion.position)
        return SampleSource(
            motion,
            None,
            ""
            if analysis.positions is None
            else "the time-optimal motion times the orientation alone (no --v-max "
            "and --a-max), so it has no positions",
        )
    curve = c.curve

    def orientation(t, order):
        return curve(t, order)

    if analysis.positions is None:
        return SampleSource(orientation)
    try:
        path = tool_path(analysis, c)
    except ValueError as exc:
        return SampleSource(orientation, None, f"no position curve for {method}: {exc}")
    return SampleSource(orientation, lambda t, order: path.position(t, order))


def sample_values(q, format: str, positions=None, rates=None, angle_unit: str = "rad"):
    """The cells (n, k) of samples in ``format`` (:func:`sample_columns`, without ``t_s``):
    ``positions`` (n, 3) or None as they are; ``q`` (n, 4) through
    :func:`quatplan.poses_io.format_from_keys` for a pose format; for :data:`RATES` the
    quaternion, ``rates`` = (angular velocity, acceleration (rad), linear velocity,
    acceleration) with the angular ones in ``angle_unit``, then the positions and the linear
    rates."""
    from ..poses_io import format_from_keys

    if format == RATES:
        scale = ANGLE_UNITS[angle_unit]
        parts = [q, scale * rates[0], scale * rates[1]]
        linear = [] if positions is None else [positions, rates[2], rates[3]]
        return np.column_stack(parts + linear)
    return np.column_stack(
        ([] if positions is None else [positions]) + [format_from_keys(q, format)]
    )


def write_samples(
    path,
    analysis: CheckAnalysis,
    method: str,
    rate: float,
    block: int = 65536,
    max_rows: int | None = None,
    format: str = RATES,
    angle_unit: str = "rad",
    source: SampleSource | None = None,
) -> int:
    """Write the sampled trajectory of one method as CSV; return the number of rows.

    Columns :func:`sample_columns`: time ``t_s`` (s), then in ``format``. A pose format of
    :data:`quatplan.POSE_FORMATS`: the positions (where the source has them), then the
    orientation in the format's columns and units (:func:`quatplan.format_from_keys`: Euler
    angles in scipy's canonical range, quaternions with the motion's own continuous sign), so
    that :func:`quatplan.read_poses` reads the file back (``rx,ry,rz`` with ``format=``).
    :data:`RATES` (:data:`SAMPLE_COLUMNS`): the unit quaternion ``w, x, y, z``, the
    world-frame angular velocity and acceleration in ``angle_unit`` (rad/s, rad/s^2 or deg/s,
    deg/s^2), then the positions. Rows at ``rate`` Hz from the first key to the last, every
    row on the rate's grid, the last the first at or after the end, holding the end pose
    (:func:`sample_times`). Time base: :func:`time_base`; values from ``source`` (default
    :func:`sample_source`). Written through a temporary file beside ``path`` (replaced at the
    end), block by block. More than ``max_rows`` rows (default :data:`MAX_SAMPLE_ROWS`) are
    refused with a ``ValueError``. The header is ``sample_columns(format, source.position is
    not None, angle_unit, analysis.length_unit)``.
    """
    from ..validation import angle_unit_scale, check_choice, check_positive

    base = time_base(analysis, method)
    rate = check_positive(rate, "rate")
    check_choice(format, "format", sample_formats())
    angle_unit_scale(angle_unit)
    source = sample_source(analysis, method) if source is None else source
    max_rows = MAX_SAMPLE_ROWS if max_rows is None else max_rows
    rows = sample_row_count(base.start, base.end, rate)
    if rows > max_rows:  # counted before the times are built
        raise ValueError(
            f"{rows:,} rows at {rate:g} Hz over {base.end - base.start:g} s: "
            f"more than {max_rows:,}; lower the rate"
        )
    has_positions = source.position is not None
    columns = sample_columns(format, has_positions, angle_unit, analysis.length_unit)
    with atomic_file(path) as f:
        f.write(",".join(columns) + "\n")
        # block by block, the times too: memory does not grow with the rows
        for s in range(0, rows, block):
            ts = sample_times(base.start, base.end, rate, range(s, min(s + block, rows)))
            # past the last key (the last row, on the rate's grid) the end pose is held
            at = np.minimum(ts, base.end)
            if s + block >= rows:
                at[-1] = base.end  # the end pose, whatever the last bits
            q, p = source(at, 0)
            rates = (*source(at, 1), *source(at, 2)) if format == RATES else None
            if rates is not None:  # (angular velocity, acceleration, linear v, a)
                rates = (rates[0], rates[2], rates[1], rates[3])
            values = sample_values(q, format, p, rates, angle_unit)
            # times to the last bit in the fewest digits (key times may be clock readings,
            # 1.7e9 s, where 12 digits would repeat samples 4 ms apart); values to 12 digits,
            # never "-0"
            cells = np.char.mod("%.12g", values + 0.0)
            line = _shortest(ts)
            for j in range(cells.shape[1]):
                line = np.char.add(np.char.add(line, ","), cells[:, j])
            f.write("\n".join(line.tolist()) + "\n")
    return int(rows)


def write_atomically(path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file, so no half-written file remains."""
    with atomic_file(path) as f:
        f.write(text)
