"""The check as text: what ``python -m quatplan check`` prints (:func:`format_check_text`), the
one-line verdict (:func:`recommendation`) and the knot tables (:func:`knot_table_text`), also
shown on the page."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ... import METHODS
from ...timing.motion import accuracy_text
from ...validation import ANGLE_UNITS
from . import bounds
from .results import CheckAnalysis, time_unit
from .tool import tool_text, untimed_positions_line


def short_verdict(report) -> str:
    """:attr:`SmoothnessReport.verdict` with at most :data:`~.bounds.LISTED` knots named."""
    if report.c2:
        return "C2"
    if report.c1:
        bad = [k.knot for k in report if not k.c2]
        return f"C1, not C2 at {len(bad):,} knot(s): {bounds.listed(bad)}"
    bad = [k.knot for k in report if not k.c1]
    return f"kinks (not C1) at {len(bad):,} knot(s): {bounds.listed(bad)}"


def worst_knots(report) -> list:
    """Indices (into the report) of the knots with the largest relative jumps (at most
    :data:`~.bounds.WORST_KNOTS`), in knot order."""
    count = bounds.WORST_KNOTS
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
    :data:`~.bounds.FULL_TABLE_KNOTS` knots (or with ``full=True``; ``short=True`` names at most
    :data:`~.bounds.LISTED` knots in its verdict); else the header, a summary line, the
    :data:`~.bounds.WORST_KNOTS` knots with the largest relative jumps, and the holds."""
    if full is None:
        full = len(report) <= bounds.FULL_TABLE_KNOTS
    per = time_unit(report.param)
    head = (
        f"Knot smoothness of {report.method} (rtol {report.rtol:g}; w in "
        f"{angle_unit}/{per}, a in {angle_unit}/{per}^2, Hopf tangent angle in deg): "
        f"{short_verdict(report)}"
    )
    if full:
        lines = report.table_lines(per=per, angle_unit=angle_unit)
        return "\n".join([head] + lines[1:]) if short else "\n".join(lines)
    worst = worst_knots(report)
    # only the lines shown are formatted
    lines = report.table_lines(worst, per=per, angle_unit=angle_unit)
    rows = lines[2 : 2 + len(worst)]
    holds = lines[2 + len(worst) :]
    shown = holds[: bounds.LISTED] + (
        [f"... and {len(holds) - bounds.LISTED:,} more holds"] if len(holds) > bounds.LISTED else []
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
    from ..tables import fastest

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
    out = [recommendation(analysis)[1]]
    for m, c in analysis.methods.items():
        out.append("")
        if c.refused is not None:
            out.append(f"{m}: refused for these keys: {c.refused}")
        else:
            out.append(knot_table_text(c.smoothness, angle_unit=analysis.angle_unit))
    out += _metrics_text(analysis)
    out += _timing_text(analysis)
    out += tool_text(analysis)
    line = untimed_positions_line(analysis)
    if line is not None:
        out += ["", line]
    warn = [(m, w) for m, c in analysis.methods.items() for w in c.warnings]
    out += ["", "Warnings:" if warn else "Warnings: none"]
    out += [f"- {m}: {w}" for m, w in warn]
    return "\n".join(out).lstrip("\n")


def _metrics_text(analysis: CheckAnalysis) -> list:
    """The path metrics of the usable methods (none without one)."""
    from ..tables import format_method_comparison

    usable = analysis.usable
    if not usable:
        return []
    return [
        "",
        f"Path metrics ({analysis.per_segment} samples per segment; the shortest "
        f"path through the keys, SLERP's, is {analysis.slerp_length:.4f} rad"
        + _spacing_words(analysis)
        + "):",
        format_method_comparison(
            {m: (c.smoothness, c.metrics) for m, c in usable.items()},
            per=time_unit(analysis.param),
            angle_unit=analysis.angle_unit,
        ),
    ]


def _timing_text(analysis: CheckAnalysis) -> list:
    """The time-optimal durations with limits (none without them)."""
    from ..tables import format_timings

    if analysis.limits is None:
        return []
    timed = {m: c.timing for m, c in analysis.usable.items() if c.timing is not None}
    f, r = ANGLE_UNITS[analysis.angle_unit], analysis.angle_unit
    out = [
        "",
        f"Time-optimal rest-to-rest motion within |w| <= "
        f"{f * analysis.limits[0]:g} {r}/s and |a| <= {f * analysis.limits[1]:g} "
        f"{r}/s^2 (time_optimal):",
    ]
    if not timed:
        return out + ["(no method could be timed)"]
    # format_timings lists every stop: at most LISTED here, the count below
    many = {m: x for m, x in timed.items() if len(x.stops) > bounds.LISTED}
    out.append(
        format_timings(
            {
                m: replace(x, stops=x.stops[: bounds.LISTED]) if m in many else x
                for m, x in timed.items()
            },
            angle_unit=analysis.angle_unit,
        )
    )
    out += [
        f"{m} stops at {len(x.stops):,} knots: {bounds.listed(x.stops)}" for m, x in many.items()
    ]
    out.append(timing_grid_note(analysis))
    return out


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
        f"optimum (at most {100 * worst:.3g}% here: twice the change of the duration when "
        "every interval of its grid is halved), and the motion is within the limits "
        "wherever it is sampled."
    )
