"""The warnings of the check, one method at a time (:func:`method_warnings`): kinks and speed
jumps at knots (the report's corners and speed jumps, by the core's one rule for knots), holds
the curve leaves, swings between keys, a path much longer than SLERP's, a curve that does not
start or end at rest."""

from __future__ import annotations

import numpy as np

from ...validation import angle_unit_scale
from . import bounds
from .results import time_unit

#: A path longer than this times SLERP's (the shortest path through the keys) is warned about.
LONG_PATH_RATIO = 1.5
#: A hold (two equal consecutive keys) the curve leaves by more than this (degrees) is warned
#: about: the tool would wander while it should dwell.
HOLD_WARN_DEG = 0.1
#: An end rate is rounding, not motion, below this fraction of the path's own scale (its
#: length, at least 1 rad, per parameter span; per span squared for accelerations): far above
#: double rounding (1e-16) and far below any motion worth a warning.
ROUNDING = 1e-12


def detours(path_length: float, slerp_length: float) -> bool:
    """Whether a path is more than :data:`LONG_PATH_RATIO` times as long as SLERP's."""
    return slerp_length > 0 and path_length > LONG_PATH_RATIO * slerp_length


def method_warnings(
    check,
    lines,
    slerp_length: float,
    centripetal_length: float | None = None,
    angle_unit: str = "rad",
) -> list:
    """The warnings of one method's :class:`~quatplan.app.check_page.MethodCheck` (its curve,
    smoothness, swings and metrics), naming the file ``lines`` of the keys where given, its
    rates in ``angle_unit``; ``centripetal_length``: its path on centripetal key times, for
    the hint of a long path (:func:`_spacing_hint`)."""
    return (
        _kink_warnings(check, lines, angle_unit)
        + _hold_warnings(check, lines)
        + _swing_warnings(check, lines)
        + _long_path_warnings(check, slerp_length, centripetal_length)
        + _rest_warnings(check, angle_unit)
    )


def _knot_line(lines, knot: int) -> str:
    return "" if lines is None else f" (line {int(lines[knot])})"


def _segment_lines(lines, h, before: str) -> str:
    """The file lines of the keys at both ends of ``h``'s segment, after ``before``."""
    if lines is None:
        return ""
    return f"{before}lines {int(lines[h.segment])} and {int(lines[h.segment + 1])}"


def _kink_warnings(check, lines, angle_unit: str) -> list:
    """Kinks (the direction of the angular velocity jumps) and speed jumps at knots."""
    f, r = angle_unit_scale(angle_unit), angle_unit
    t = time_unit(check.curve.param)
    # the core's one rule for knots (quatplan.knot_kinds), as the timing stops by it
    corners, speed = check.smoothness.corners, check.smoothness.speed_jumps
    out = []

    def jumps(what, kinks, consequence):
        worst = max(kinks, key=lambda k: k.omega_jump)
        out.append(
            f"{what} at {len(kinks):,} knot(s): {bounds.listed(k.knot for k in kinks)}; the "
            f"largest, {f * worst.omega_jump:.4g} {r}/{t} at knot {worst.knot}"
            f"{_knot_line(lines, worst.knot)}. {consequence}"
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
    return out


def _hold_warnings(check, lines) -> list:
    """Holds (equal consecutive keys) the curve leaves by more than :data:`HOLD_WARN_DEG`."""
    p = check.curve.param
    moving = [h for h in check.smoothness.holds if h.max_angle_deg > HOLD_WARN_DEG]
    out = [
        f"the hold on segment {h.segment} (keys {h.segment} and {h.segment + 1}"
        f"{_segment_lines(lines, h, ', ')}, {p} {h.u_start:g} to {h.u_end:g}"
        + (f"; {np.degrees(h.step):.2g} deg apart" if h.step > 0 else "")
        + f") moves: the curve leaves the held pose by up to {h.max_angle_deg:.3g} "
        f"deg (at {p} = {h.at:.4g}); the tool would wander while it should dwell."
        for h in moving[: bounds.LISTED]
    ]
    if len(moving) > bounds.LISTED:
        out.append(
            f"... and {len(moving) - bounds.LISTED:,} more holds that move (over "
            f"{HOLD_WARN_DEG:g} deg)."
        )
    return out


def _swing_warnings(check, lines) -> list:
    """Segments along which the curve goes farther from both keys than they are apart."""
    p = check.curve.param
    swings = [h for h in check.swings if h.max_angle_deg > HOLD_WARN_DEG]
    out = []
    for h in swings[: bounds.LISTED]:
        where = _segment_lines(lines, h, " (") + (")" if lines is not None else "")
        out.append(
            f"between keys {h.segment} and {h.segment + 1}{where}, "
            f"{np.degrees(h.step):.3g} deg apart, the curve swings up to "
            f"{h.max_angle_deg:.3g} deg away from both (at {p} = {h.at:.4g}): it "
            "detours between them (SLERP does not)."
        )
    if len(swings) > bounds.LISTED:
        out.append(
            f"... and {len(swings) - bounds.LISTED:,} more segments where the curve swings "
            "farther from both keys than they are apart."
        )
    return out


def _long_path_warnings(check, slerp_length: float, centripetal_length) -> list:
    """A path more than :data:`LONG_PATH_RATIO` times as long as SLERP's."""
    met = check.metrics
    if not detours(met.path_length, slerp_length):
        return []
    return [
        f"the path is {met.path_length / slerp_length:.2f} times as long as SLERP's "
        f"({met.path_length:.4g} rad against {slerp_length:.4g} rad, the shortest "
        "through the keys): it detours between the keys."
        + _spacing_hint(check.method, slerp_length, centripetal_length)
    ]


def _rest_warnings(check, angle_unit: str) -> list:
    """A curve that does not start or end at rest (rounding is no speed)."""
    met = check.metrics
    if met.starts_and_ends_at_rest:
        return []
    f, r = angle_unit_scale(angle_unit), angle_unit
    t = time_unit(check.curve.param)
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
    if not ends:
        return []
    return [
        " and ".join(ends) + ": not at rest; an arm at rest must jump to that "
        "speed (or acceleration) at the end keys."
    ]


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
