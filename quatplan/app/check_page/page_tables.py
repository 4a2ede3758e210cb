"""The check page's HTML tables: the knot table of a method (:func:`knot_table_html`), the
metrics of every method (:func:`metrics_table`) and their time-optimal motions
(:func:`timing_table`)."""

from __future__ import annotations

import html

import numpy as np

from ...smoothness import jump_text
from ...timing.motion import accuracy_text
from ...validation import ANGLE_UNITS
from ..tables import cell
from . import bounds
from .results import CheckAnalysis, time_unit
from .text import knot_summary, knot_table_text, short_verdict, worst_knots


def esc(text) -> str:
    """``text`` as HTML text or an attribute value."""
    return html.escape(str(text), quote=True)


def table(head, rows, bad=None) -> str:
    """An HTML table; ``rows`` of cell strings (already escaped); ``bad`` marks rows."""
    out = [
        '<div class="qp-scroll"><table class="qp-table"><thead><tr>'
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
            jump_text(f * k.omega_jump, k.omega_jump_rel, 0, 3),
            jump_text(k.omega_jump_rel, k.omega_jump_rel, 0, 2, True),
            jump_text(f * k.alpha_jump, k.alpha_jump_rel, 0, 3),
            jump_text(k.alpha_jump_rel, k.alpha_jump_rel, 0, 2, True),
            angle,
            "yes" if k.c1 else "no",
            "yes" if k.c2 else "no",
        ]
        rows.append([esc(c) for c in row])
        bad.append(not k.c1)
    return rows, bad


def knot_table_html(report, lines=None, angle_unit: str = "rad") -> str:
    """The knot table of one method as HTML (see :func:`.text.knot_table_text` for large
    tables), its jumps in ``angle_unit`` ("rad" or "deg") per unit of the parameter."""
    p = time_unit(report.param)
    r = esc(angle_unit)
    head = (
        ["knot"]
        + (["line"] if lines is not None else [])
        + [
            esc(report.param) + (" (s)" if p == "s" else ""),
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
        f"<p><strong>Verdict: {esc(short_verdict(report))}</strong> "
        f"(relative tolerance {report.rtol:g}).</p>"
    )
    if n == 0:
        return verdict + "<p>Two keys: no interior knot.</p>"
    if n <= bounds.FULL_TABLE_KNOTS:
        rows, bad = _knot_rows(report, lines, range(n), angle_unit)
        return verdict + table(head, rows, bad)
    idx = worst_knots(report)
    rows, bad = _knot_rows(report, lines, idx, angle_unit)
    full = knot_table_text(report, full=True, short=True, angle_unit=angle_unit)
    return (
        verdict + f"<p>{esc(knot_summary(report))}. The table shows the {len(idx)} knots "
        f"with the largest relative jumps; all {n:,} rows are in the collapsed section "
        "below (plain text).</p>"
        + table(head, rows, bad)
        + f'<details class="qp-full"><summary>all {n:,} knots of {esc(report.method)}'
        f"</summary><pre>{esc(full)}</pre>"
        "</details>"
    )


def metrics_table(analysis: CheckAnalysis) -> str:
    """Every method's verdict, path length, peak rates, rates at the ends, largest jump and hold
    excursion (a refused method with its reason); rows with warnings marked."""
    p = time_unit(analysis.param)
    u = esc(analysis.angle_unit)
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
            rows.append([esc(m), f'<td class="qp-text" colspan="9">refused: {esc(c.refused)}</td>'])
            bad.append(True)
            continue
        rows.append(_metrics_row(analysis, m, c))
        bad.append(bool(c.warnings))
    return table(head, rows, bad)


def _metrics_row(analysis: CheckAnalysis, m: str, c) -> list:
    f = ANGLE_UNITS[analysis.angle_unit]
    r, t = c.smoothness, c.metrics
    tol_w = 1e-9 * max(t.peak_speed, 1e-300)
    tol_a = 1e-9 * max(t.peak_acceleration, 1e-300)

    def end(x, tol):
        return "0" if x <= tol else f"{f * x:.4g}"

    ratio = t.path_length / analysis.slerp_length if analysis.slerp_length > 0 else 1.0
    hold = f"{np.degrees(r.max_hold_excursion):.3g}" if r.holds else "-"
    return [
        esc(m),
        f'<td class="qp-text">{esc(short_verdict(r))}</td>',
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


def timing_table(analysis: CheckAnalysis) -> str:
    """The time-optimal motion of every usable method: duration, its accuracy, the lower bound,
    uniform scaling, peak rates and stops (or why it was not timed)."""
    f, u = ANGLE_UNITS[analysis.angle_unit], esc(analysis.angle_unit)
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
                [esc(m), f'<td class="qp-text" colspan="7">not timed: {esc(c.timing_error)}</td>']
            )
            continue

        def num(v, decimals):
            return cell(v, 9, decimals).strip()  # as in the text table

        stops = bounds.listed(x.stops) if x.stops else "none"
        if x.cusps:
            stops += f"; at {len(x.cusps)} cusp(s) inside segments"
        rows.append(
            [
                esc(m),
                f"<strong>{num(x.duration, 3)}</strong>",
                esc(accuracy_text(x.accuracy)),
                num(x.lower_bound, 3),
                num(x.uniform_duration, 3) + ("*" if x.path_at_rest else ""),
                num(f * x.peak_speed, 4),
                num(f * x.peak_acceleration, 4),
                f'<td class="qp-text">{esc(stops)}</td>',
            ]
        )
    return table(head, rows)
