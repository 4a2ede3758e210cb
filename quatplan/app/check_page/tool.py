"""The tool path in ``python -m quatplan check``: positions and orientations timed together.

With positions in the file and ``--v-max``/``--a-max`` beside ``--omega-max``/``--alpha-max``,
each method's :class:`quatplan.ToolPath` (the method's position counterpart through the key
positions) is timed within all four limits (:func:`time_tools`); the text says how long each
takes, how much the positions add to the orientation's own timing, and which limit binds for
how much of the time (:func:`tool_text`); the page draws the TCP path in 3-D with its keys and
every rate over its limit against time (:func:`tool_section`). Without linear limits, one line
says that positions were read and not timed (:func:`untimed_positions_line`).
"""

from __future__ import annotations

import html
from dataclasses import dataclass

import numpy as np

from ...timing.motion import accuracy_text
from ...tool_timing import binding_shares
from ...validation import ANGLE_UNITS

#: The names of the four limits, in the order the text and the page give them.
LIMIT_NAMES = ("angular velocity", "angular acceleration", "linear velocity", "linear acceleration")
#: A tool motion stretched by more than this (relative) is warned about.
STRETCH_WARN = 1e-3
#: Samples of a motion for its peaks (and every grid point).
PEAK_SAMPLES = 20_001


@dataclass(frozen=True)
class ToolCheck:
    """One method's tool path timed within the four limits.

    Attributes
    ----------
    path : quatplan.ToolPath
    motion : quatplan.Motion
    duration : float
        Seconds, rest to rest.
    shares : dict of name -> float
        The fraction of the time each limit binds.
    """

    path: object
    motion: object
    duration: float
    shares: dict

    @property
    def accuracy(self) -> float:
        return float(self.motion.accuracy)


def tool_path(analysis, check):
    """The method's :class:`quatplan.ToolPath` through the analysis' key positions (the curve's
    keys, times and, for ``c2``, its hold tolerance)."""
    from ...toolpath import ToolPath

    curve = check.curve
    return ToolPath(
        analysis.positions,
        curve.keys,
        curve.method,
        curve.times,
        **({"hold_tol": curve.hold_tol} if curve.method == "c2" else {}),
    )


def time_tools(analysis, v_max: float, a_max: float, progress=None) -> None:
    """Time every usable method's tool path within the analysis' angular limits and ``v_max``,
    ``a_max`` (its length unit per second, per second squared): sets ``check.tool`` (a
    :class:`ToolCheck`), or ``check.tool_error`` with a warning."""
    from ...timing import time_optimal

    W, A = analysis.limits
    for m, check in analysis.usable.items():
        if progress is not None:
            progress(
                f"timing {m}'s tool path within |v| <= {v_max:g} {analysis.length_unit}/s, "
                f"|a| <= {a_max:g} {analysis.length_unit}/s^2 too ..."
            )
        try:
            path = tool_path(analysis, check)
            motion = time_optimal(path, W, A, v_max=v_max, a_max=a_max)
        except ValueError as exc:
            check.tool_error = str(exc)
            check.warnings.append(f"its tool path could not be timed: {exc}")
            continue
        ts, ratios = motion.sampled_ratios(8)
        check.tool = ToolCheck(path, motion, motion.duration, binding_shares(ts, ratios))
        check.warnings.extend(_motion_warnings(motion))


def _motion_warnings(motion) -> list:
    """A tool motion stretched to keep its limits, or over a limit when sampled densely."""
    out = []
    if motion.scale > 1.0 + STRETCH_WARN:
        out.append(
            f"its tool motion is stretched by {100 * (motion.scale - 1):.3g}% to keep its "
            "limits: the timing's grid could not be refined where it needed (intervals too "
            "short to halve in the key times' floating point), so its duration may be that "
            "much above the optimum."
        )
    t = np.union1d(
        np.linspace(0.0, motion.duration, PEAK_SAMPLES),
        np.clip(motion.grid_times, 0.0, motion.duration),
    )
    peaks = {k: float(v.max()) for k, v in motion.limit_ratios(t).items()}
    for name, ratio in peaks.items():
        if ratio > 1.001:  # time_optimal promises 0.1%: a safety net
            out.append(
                f"the timed tool motion's {name} is {100 * (ratio - 1):.2f}% "
                "over its limit when sampled densely, beyond the 0.1% "
                "quatplan.time_optimal promises."
            )
    return out


def untimed_positions_line(analysis) -> str | None:
    """The one line that says positions were read and not timed, or None."""
    if analysis.positions is None or analysis.linear_limits is not None:
        return None
    return (
        f"Positions read ({analysis.n_keys:,} keys, {analysis.length_unit}) and not timed: "
        "pass --v-max and --a-max (with --omega-max and --alpha-max) to time the tool path, "
        "positions and orientations together."
    )


def _rows(analysis):
    for m, c in analysis.usable.items():
        if c.tool is not None:
            yield m, c, c.tool


def tool_text(analysis) -> list:
    """The lines ``check`` prints about the tool paths (empty without linear limits)."""
    if analysis.linear_limits is None:
        return []
    V, Acc = analysis.linear_limits
    W, A = analysis.limits
    f, r, L = ANGLE_UNITS[analysis.angle_unit], analysis.angle_unit, analysis.length_unit
    out = [
        "",
        f"The tool path, positions and orientations timed together within |w| <= "
        f"{f * W:g} {r}/s, |a| <= {f * A:g} {r}/s^2, |v| <= {V:g} {L}/s and |a| <= "
        f"{Acc:g} {L}/s^2:",
        f"{'method':12s} {'duration':>9s} {'within':>8s} {'orient.':>8s} {'+pos.':>7s}  "
        "binds (share of the time): w  alpha  v  a",
    ]
    for m, c, x in _rows(analysis):
        alone, more = _alone(c, x)
        s = x.shares
        out.append(
            f"{m:12s} {x.duration:9.4f} {accuracy_text(x.accuracy):>8s} {alone:>8s} "
            f"{more:>7s}  " + "  ".join(f"{s[n]:4.0%}" for n in LIMIT_NAMES)
        )
    for m, c in analysis.usable.items():
        if c.tool_error:
            out.append(f"{m:12s} not timed: {c.tool_error}")
    out.append(
        "within: how far the duration may be above the converged optimum (a motion "
        "stretched to keep its limits says so here); orient.: the orientation alone "
        "(above; -: not timed, see its warning); +pos.: what the positions add; a limit "
        "binds where the motion is within 0.1% of it"
    )
    return out


def _alone(check, tool, decimals=4):
    """The orientation's own duration and what the positions add, as text ("-" where the
    orientation alone was not timed: it does not turn, say)."""
    if check.timing is None:
        return "-", "-"
    alone = check.timing.duration
    more = f"{100 * (tool.duration / alone - 1):.1f}%"
    # (positions that add less than the two accuracies print as nothing added, not "-0.0%")
    return f"{alone:.{decimals}f}", "0.0%" if more == "-0.0%" else more


def tool_section(analysis, figures) -> str:
    """The page's section on the tool paths (HTML), drawing through ``figures`` (the page's
    numbered plotly figures); empty without positions."""
    if analysis.positions is None:
        return ""
    L = html.escape(analysis.length_unit)
    parts = [
        '<h2 id="tool">The tool path</h2>',
        f"<p>The TCP's path through the key positions ({L}), each method's position "
        "counterpart (quatplan.ToolPath: straight lines for SLERP, SQUAD's eq. 9 "
        "with straight lines, cubic splines for spline and log_bspline, c2's quintics "
        "at rest at both ends).</p>",
    ]
    parts += _tcp_figure(analysis, figures)
    line = untimed_positions_line(analysis)
    if line is not None:
        parts.append(f'<p class="qp-muted">{html.escape(line)}</p>')
        return "\n".join(parts)
    V, Acc = analysis.linear_limits
    rows = list(_rows(analysis))
    parts.append(
        f"<p>Each method's tool path timed within all four limits (|v| &le; {V:g} "
        f"{L}/s, |a| &le; {Acc:g} {L}/s&sup2; beside the angular ones): the duration, "
        "the orientation's alone (the section above), what the positions add, and the "
        "share of the time each limit binds (within 0.1% of it).</p>"
    )
    parts.append(_timing_table(rows))
    if rows:
        from ..tool_plots import limit_ratios_figure

        parts.append(
            figures.html(
                limit_ratios_figure(
                    {m: x.motion for m, _, x in rows}, "each rate over its limit (1: it binds)"
                )
            )
        )
    return "\n".join(parts)


def _tcp_figure(analysis, figures) -> list:
    """The TCP's path of every method that has one, as one figure (or none)."""
    from ..tool_plots import tcp_path_figure, tcp_samples

    paths = {}
    for m, c in analysis.usable.items():
        try:
            paths[m] = c.tool.path if c.tool is not None else tool_path(analysis, c)
        except ValueError:
            continue
    if not paths:
        return []
    return [
        figures.html(
            tcp_path_figure(
                {m: tcp_samples(p) for m, p in paths.items()},
                analysis.positions,
                "the TCP's path",
                unit=analysis.length_unit,
            )
        )
    ]


def _timing_table(rows) -> str:
    """The table of the timed tool paths: duration, the orientation's alone, the shares."""
    esc = html.escape
    head = [
        "method",
        "duration (s)",
        "within (of the optimum)",
        "orientation alone (s)",
        "+ positions",
    ] + [f"binds: {n}" for n in LIMIT_NAMES]
    body = []
    for m, c, x in rows:
        alone, more = _alone(c, x, 3)
        cells = (
            esc(m),
            f"<strong>{x.duration:.3f}</strong>",
            esc(accuracy_text(x.accuracy)),
            alone,
            more,
            *(f"{x.shares[n]:.0%}" for n in LIMIT_NAMES),
        )
        body.append("<tr>" + "".join(f"<td>{v}</td>" for v in cells) + "</tr>")
    return (
        '<table class="qp-table"><thead><tr>'
        + "".join(f"<th>{h}</th>" for h in head)
        + "</tr></thead><tbody>"
        + "".join(body)
        + "</tbody></table>"
    )
