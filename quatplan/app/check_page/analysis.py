"""What ``python -m quatplan check`` measures for each method (:func:`analyse_poses`), as notebooks
06-09 conclude rather than showing only the Hopf image:

- the knot table (:func:`quatplan.knot_smoothness`: jumps of angular velocity and acceleration,
  absolute and relative, the Hopf tangent angle) and its verdict (C2, C1, kinks);
- path length, peak angular speed and acceleration, and the rates at both ends
  (:func:`quatplan.path_metrics`);
- with limits, the time-optimal rest-to-rest duration (:func:`quatplan.time_optimal`), and with
  linear limits too the tool path's (:mod:`~quatplan.app.check_page.tool`);
- warnings (:mod:`~quatplan.app.check_page.warnings`).
"""

from __future__ import annotations

import numpy as np

from ... import METHODS, Curve, knot_smoothness, path_metrics, rotation_angle, segment_swings
from ...validation import ANGLE_UNITS, angle_unit_scale, check_choice
from . import bounds
from .drawing import drawing
from .results import CheckAnalysis, MethodCheck
from .warnings import detours, method_warnings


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
        Where ``times`` come from (``check --spacing``; :func:`quatplan.app.spacing.spaced_times`
        made them), named in the text and on the page. Unless "centripetal", a method whose path
        is more than :data:`~.warnings.LONG_PATH_RATIO` times SLERP's is also built on
        centripetal times, and its warning says whether those give a path close to SLERP's.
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
        method's tool path is then timed within all four (:func:`.tool.time_tools`).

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
    methods = _checked_methods(methods)
    limits, linear = _checked_limits(
        omega_max, alpha_max, v_max, a_max, positions is not None, spacing, angle_unit
    )
    # SLERP: the shortest path through the keys, and the check of the keys and times
    reference = Curve(keys, "slerp", times)
    analysis = _new_analysis(
        reference, lines, limits, linear, spacing, positions, length_unit, angle_unit
    )
    for m in methods:
        curve = reference if m == "slerp" else None
        analysis.methods[m] = _method_check(analysis, m, keys, times, hold_tol, curve)
    _time_paths(analysis, progress)
    return analysis


def _new_analysis(
    reference, lines, limits, linear, spacing, positions, length_unit, angle_unit
) -> CheckAnalysis:
    """The analysis of the keys of the SLERP curve ``reference``, its methods still to come
    (the positions are checked here)."""
    positions, length_unit = _checked_positions(positions, length_unit, reference.n_keys)
    k = reference.keys
    return CheckAnalysis(
        keys=k,
        times=reference.times,
        lines=None if lines is None else np.asarray(lines),
        methods={},
        slerp_length=float(rotation_angle(k[:-1], k[1:]).sum()),
        per_segment=bounds.metric_samples_per_segment(reference.n_keys),
        limits=limits,
        spacing=spacing,
        positions=positions,
        length_unit=length_unit,
        angle_unit=angle_unit,
        linear_limits=linear,
    )


def _checked_methods(methods) -> list:
    """The method names, all of :data:`quatplan.METHODS` by default; ValueError otherwise."""
    methods = list(METHODS) if methods is None else list(methods)
    if not methods:
        raise ValueError("Expected at least one method")
    for m in methods:
        check_choice(m, "method", METHODS)
    return methods


def _checked_limits(omega_max, alpha_max, v_max, a_max, has_positions, spacing, angle_unit):
    """``(limits, linear_limits)``, each a pair of floats or None, once the options that go
    together, the spacing and the angle unit are checked; ValueError otherwise."""
    from ...validation import check_limit
    from ..spacing import SPACINGS

    if (omega_max is None) != (alpha_max is None):
        raise ValueError("Expected omega_max and alpha_max together (both or neither)")
    if (v_max is None) != (a_max is None):
        raise ValueError("Expected v_max and a_max together (both or neither)")
    if v_max is not None and (omega_max is None or not has_positions):
        raise ValueError(
            "v_max and a_max time a tool path: they need positions and omega_max, alpha_max"
        )
    check_choice(spacing, "spacing", ("keys", *SPACINGS))
    angle_unit_scale(angle_unit)
    limits = linear = None
    if omega_max is not None:
        limits = (
            float(check_limit(omega_max, "omega_max", False)),
            float(check_limit(alpha_max, "alpha_max", False)),
        )
    if v_max is not None:
        unit = "length units/s or /s^2"
        linear = (
            float(check_limit(v_max, "v_max", False, unit)),
            float(check_limit(a_max, "a_max", False, unit)),
        )
    return limits, linear


def _checked_positions(positions, length_unit, n):
    """(positions (n, 3) read-only float64, unit), or (None, None); ValueError otherwise."""
    from ...poses_io import LENGTH_UNITS
    from ...validation import as_float_array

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


def _method_check(analysis: CheckAnalysis, m: str, keys, times, hold_tol, curve=None):
    """One method's :class:`MethodCheck` on the keys (its ``curve`` if already built): kept
    with ``refused`` where the method cannot be used for them."""
    check = MethodCheck(method=m)
    try:
        if curve is None:
            options = {"hold_tol": hold_tol} if m == "c2" and hold_tol is not None else {}
            curve = Curve(keys, m, times, **options)
        check.curve = curve
        check.smoothness = knot_smoothness(curve, hold_tol=hold_tol)
        check.swings = segment_swings(curve, hold_tol=hold_tol)
        check.metrics = path_metrics(curve, per_segment=analysis.per_segment)
        check.drawing = drawing(curve)
    except ValueError as exc:
        return MethodCheck(method=m, refused=str(exc), warnings=[f"refused for these keys: {exc}"])
    geometric = (
        _centripetal_length(curve, analysis.per_segment)
        if detours(check.metrics.path_length, analysis.slerp_length)
        and analysis.spacing != "centripetal"
        else None
    )
    check.warnings.extend(
        method_warnings(
            check, analysis.lines, analysis.slerp_length, geometric, analysis.angle_unit
        )
    )
    return check


def _centripetal_length(curve, per: int):
    """The path length of ``curve``'s method on the keys' centripetal times over the same span
    (:func:`quatplan.app.spacing.spaced_times`), or None where the method refuses them."""
    from ..spacing import spaced_times

    times, _ = spaced_times(curve.keys, curve.times, "centripetal")
    try:
        return path_metrics(Curve(curve.keys, curve.method, times), per_segment=per).path_length
    except ValueError:
        return None


def _time_paths(analysis: CheckAnalysis, progress) -> None:
    """With limits, time every usable method's path (:func:`_time_path`), and with linear limits
    its tool path too (:func:`.tool.time_tools`)."""
    if analysis.limits is not None:
        f, unit = angle_unit_scale(analysis.angle_unit), analysis.angle_unit
        for m, check in analysis.usable.items():
            if progress is not None:
                progress(
                    f"timing {m} within |w| <= {f * analysis.limits[0]:g} {unit}/s, |a| <= "
                    f"{f * analysis.limits[1]:g} {unit}/s^2 ..."
                )
            _time_path(check, *analysis.limits, unit)
    if analysis.linear_limits is not None:
        from .tool import time_tools

        time_tools(analysis, *analysis.linear_limits, progress)


def _time_path(check: MethodCheck, omega_max: float, alpha_max: float, angle_unit: str) -> None:
    """Time the method's path (as :func:`quatplan.metrics.compare_timings` does, with the
    sample counts bounded); sets ``check.timing``, or ``timing_error``."""
    from ...metrics import time_path

    curve, met = check.curve, check.metrics
    segments = curve.n_keys - 1
    try:
        timing = time_path(
            curve,
            omega_max,
            alpha_max,
            samples=int(min(bounds.TIMED_SAMPLES, max(4001, 4 * segments + 1))),
            uniform_samples=int(min(max(4001, 200 * segments + 1), 4 * bounds.METRIC_SAMPLES)),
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
