"""A tool path timed three ways: its orientation alone, its position alone, and both together.

What notebook 11 and the check page compare: what each set of limits costs, and which limit
binds where (:func:`compare_tool_timings`, :func:`format_tool_timings`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .timing import Motion, time_optimal
from .timing.motion import accuracy_text
from .toolpath import ToolPath

#: A limit binds where the motion is within this fraction of it.
BINDS = 1e-3


@dataclass(frozen=True)
class ToolTiming:
    """One tool path, timed three ways.

    Attributes
    ----------
    path : ToolPath
    both : Motion
        Within all four limits.
    orientation : Motion or None
        The orientation's path alone, within the angular limits (the positions not timed);
        None where the orientation does not turn.
    position : Motion or None
        The positions' path alone, within the linear limits (the orientation held at its
        first key); None where the TCP does not move.
    shares : dict of name -> float
        The fraction of ``both``'s duration during which each limit binds.
    """

    path: ToolPath
    both: Motion
    orientation: Motion | None
    position: Motion | None
    shares: dict

    @property
    def cost_of_positions(self) -> float:
        """How much longer the tool takes than its orientation alone, relative (NaN where
        the orientation does not turn)."""
        return _cost(self.both, self.orientation)

    @property
    def cost_of_orientation(self) -> float:
        """How much longer the tool takes than its position alone, relative (NaN where the
        TCP does not move)."""
        return _cost(self.both, self.position)


def _cost(both, part) -> float:
    return float("nan") if part is None else both.duration / part.duration - 1.0


def _alone(path, *args, **kwargs):
    """``time_optimal`` of one part, or None where that part does not move at all (the only
    refusal left once the tool path itself was timed with the same limits)."""
    try:
        return time_optimal(path, *args, **kwargs)
    except ValueError as exc:
        if "does not turn" in str(exc) or "does not move" in str(exc):
            return None
        raise


def bound_intervals(t, ratios: dict, binds: float = BINDS) -> dict:
    """Where each limit binds: per name, the time intervals ``[(t0, t1), ...]`` over which its
    ratio is at least ``1 - binds``, from increasing samples ``t`` and ``ratios`` (name ->
    array like ``t``), as :meth:`quatplan.Motion.sampled_ratios` gives them (a run of samples
    that bind, from its first to its last: a lone sample is no interval)."""
    t = np.asarray(t, float)
    out = {}
    for name, r in ratios.items():
        on = np.asarray(r) >= 1.0 - binds
        edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
        out[name] = [
            (float(t[a]), float(t[b - 1]))
            for a, b in zip(edges[::2], edges[1::2], strict=True)
            if b - 1 > a
        ]
    return out


def binding_shares(t, ratios: dict, binds: float = BINDS) -> dict:
    """The fraction of the time from ``t[0]`` to ``t[-1]`` during which each limit binds: the
    intervals of :func:`bound_intervals`, summed."""
    span = float(t[-1] - t[0])
    return {
        name: sum(b - a for a, b in spans) / span
        for name, spans in bound_intervals(t, ratios, binds).items()
    }


def time_tool(
    path: ToolPath, omega_max, alpha_max, v_max, a_max, *, per_axis=False, grid=None
) -> ToolTiming:
    """``path`` timed within all four limits, and its orientation and position alone."""
    both = time_optimal(
        path, omega_max, alpha_max, v_max=v_max, a_max=a_max, per_axis=per_axis, grid=grid
    )
    alone = _alone(path.orientation, omega_max, alpha_max, per_axis=per_axis, grid=grid)
    moving = _alone(
        path.with_orientation_held(),
        omega_max,
        alpha_max,
        v_max=v_max,
        a_max=a_max,
        per_axis=per_axis,
        grid=grid,
    )
    t, ratios = both.sampled_ratios(8)
    return ToolTiming(path, both, alone, moving, binding_shares(t, ratios))


def compare_tool_timings(
    positions,
    keys,
    methods,
    omega_max,
    alpha_max,
    v_max,
    a_max,
    *,
    times=None,
    per_axis=False,
    grid=None,
) -> dict:
    """:func:`time_tool` for each method's :class:`ToolPath` through the same key poses:
    method -> :class:`ToolTiming`."""
    return {
        m: time_tool(
            ToolPath(positions, keys, m, times),
            omega_max,
            alpha_max,
            v_max,
            a_max,
            per_axis=per_axis,
            grid=grid,
        )
        for m in methods
    }


def format_tool_timings(timings: dict, length_unit: str = "mm") -> str:
    """A text table: per method the three durations (s), how far the first may be above the
    converged optimum, what the positions and the orientation cost, and the share of the time
    each limit binds."""
    head = (
        f"{'method':12s} {'both':>8s} {'within':>8s} {'orient.':>8s} {'position':>8s} "
        f"{'+pos.':>7s} {'+orient.':>8s}  binds (share of the time): w  alpha  v  a"
    )
    lines = [head, "-" * len(head)]

    def seconds(motion):
        return f"{'-':>8s}" if motion is None else f"{motion.duration:8.3f}"

    def percent(cost, width):
        return f"{'-':>{width + 1}s}" if np.isnan(cost) else f"{100 * cost:{width}.1f}%"

    for m, x in timings.items():
        s = x.shares
        lines.append(
            f"{m:12s} {x.both.duration:8.3f} {accuracy_text(x.both.accuracy):>8s} "
            f"{seconds(x.orientation)} "
            f"{seconds(x.position)} {percent(x.cost_of_positions, 6)} "
            f"{percent(x.cost_of_orientation, 7)}  {s['angular velocity']:5.0%} "
            f"{s['angular acceleration']:5.0%} {s['linear velocity']:5.0%} "
            f"{s['linear acceleration']:5.0%}"
        )
    lines.append(
        f"durations in s; within: how far both may be above the converged optimum; limits "
        f"on |omega|, |alpha| (rad/s, rad/s^2) and on |v|, |a| ({length_unit}/s, "
        f"{length_unit}/s^2); -: that part does not move"
    )
    return "\n".join(lines)
