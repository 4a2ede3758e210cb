"""Plain-text tables of the report: our numbers beside the paper's printed ones.

Used by the command line (``python -m quatplan example``) and by the notebooks.
"""

from __future__ import annotations

import textwrap

import numpy as np

from ..timing.motion import accuracy_text
from .paper import PRINT_HALF_ULP

#: Flagged as beyond the print's rounding: |d| above half a unit of its last decimal.
BEYOND = PRINT_HALF_ULP + 1e-12


def _beyond(diff: float) -> bool:
    return diff > BEYOND


def diff_text(diff: float) -> str:
    """``|d|`` with enough decimals (5 to 9) that its side of the rounding threshold (0.0005)
    shows: 0.00054 is flagged, 0.00050 is not, and 0.0005004 (flagged) is not shown as 0.00050."""
    for decimals in range(5, 10):
        text = f"{diff:.{decimals}f}"
        if float(text) != PRINT_HALF_ULP or abs(diff - PRINT_HALF_ULP) <= 1e-12:
            return text
    return text


def _nums(v, digits: int) -> str:
    return " ".join(f"{x:{digits + 3}.{digits}f}" for x in np.asarray(v, dtype=float))


class PrintedComparison:
    """Our numbers beside the paper's printed ones, as a narrow text table (``str``, at most
    about 90 characters a line: it does not wrap in a notebook at 800 px) and as an HTML table
    (``_repr_html_``: a notebook shows it, a cell beyond rounding in bold with a star).

    Built by :func:`format_vectors` and :func:`format_segment_table`; ``str(table)`` is the
    text.

    Parameters
    ----------
    title : str
    columns : list of (name, components)
        Groups of columns, e.g. ``("quaternion", "w x y z")``.
    labels : list of str
        Heading of the label columns, e.g. ``["seg", "t"]``.
    rows : list of (labels, groups)
        ``groups``: per group ``(ours, printed or None)``.
    """

    def __init__(self, title, columns, label_names, rows):
        self.title, self.columns, self.label_names, self.rows = title, columns, label_names, rows
        self.printed = any(printed is not None for _, groups in rows for _, printed in groups)

    def _blocks(self):
        """One text block per group of columns: narrower than all in one line."""
        widths = [
            max([len(n)] + [len(lab[k]) for lab, _ in self.rows])
            for k, n in enumerate(self.label_names)
        ]
        blocks = []
        for g, (name, components) in enumerate(self.columns):
            comps = components.split()
            ours_w = len(comps) * 8 - 1
            paper_w = len(comps) * 7 - 1
            head = "  " + "  ".join(
                f"{n:{w}s}" for n, w in zip(self.label_names, widths, strict=True)
            )
            head += f"  {'quatplan (' + ', '.join(comps) + ')':{ours_w}s}"
            if self.printed:
                head += f"  {'paper (printed)':{paper_w}s}  max|d|"
            lines = [f"{self.title}: {name}" if len(self.columns) > 1 else self.title, head]
            flagged = False
            for labels, groups in self.rows:
                ours, printed = groups[g]
                row = "  " + "  ".join(f"{lab:{w}s}" for lab, w in zip(labels, widths, strict=True))
                row += f"  {_nums(ours, 4)}"
                if printed is not None:
                    d = float(np.abs(np.asarray(ours, float) - printed).max())
                    row += f"  {_nums(printed, 3)}  {diff_text(d)}"
                    if _beyond(d):
                        row += " *"
                        flagged = True
                lines.append(row)
            if self.printed:
                lines.append(
                    f"  within the print's rounding: max|d| <= {PRINT_HALF_ULP}"
                    + ("; * beyond it" if flagged else "")
                )
            blocks.append("\n".join(lines))
        return blocks

    def __str__(self) -> str:
        return "\n\n".join(self._blocks())

    __repr__ = __str__

    def _repr_html_(self) -> str:
        import html

        esc = html.escape
        head1 = "".join(f'<th rowspan="2">{esc(n)}</th>' for n in self.label_names)
        head2 = ""
        for name, components in self.columns:
            comps = components.split()
            span = len(comps) + (1 if self.printed else 0)
            head1 += f'<th colspan="{span}" style="text-align: center">{esc(name)}</th>'
            head2 += "".join(f"<th>{esc(c)}</th>" for c in comps)
            if self.printed:
                head2 += "<th>max|d|</th>"
        body = []
        for labels, groups in self.rows:
            cells = "".join(f"<td>{esc(lab)}</td>" for lab in labels)
            for ours, printed in groups:
                ours = np.asarray(ours, float)
                if printed is None:
                    cells += "".join(f"<td>{x:.4f}</td>" for x in ours)
                    continue
                printed = np.asarray(printed, float)
                d = np.abs(ours - printed)
                for a, b, dk in zip(ours, printed, d, strict=True):
                    mark = "<b>{}</b>" if _beyond(float(dk)) else "{}"
                    cells += (
                        "<td>" + mark.format(f"{a:.4f}") + "<br><small>" + f"{b:.3f}</small></td>"
                    )
                worst = float(d.max())
                flag = "<b>{} *</b>" if _beyond(worst) else "{}"
                cells += "<td>" + flag.format(diff_text(worst)) + "</td>"
            body.append(f"<tr>{cells}</tr>")
        note = ""
        if self.printed:
            note = (
                "<p><small>Each cell: quatplan, and below it the paper's printed value. "
                f"<b>Bold, *</b>: beyond the print's rounding (|d| &gt; {PRINT_HALF_ULP})."
                "</small></p>"
            )
        return (
            f"<p><b>{esc(self.title)}</b></p>"
            f'<table class="quatplan-printed"><thead><tr>{head1}</tr><tr>{head2}</tr>'
            f"</thead><tbody>{''.join(body)}</tbody></table>{note}"
        )


def format_vectors(title: str, names, ours, printed=None) -> PrintedComparison:
    """Rows ``name  ours  [printed  max|diff|]`` of quaternions (4 components) or points (3).
    ``str()`` of the result is the text table."""
    ours = np.asarray(ours, dtype=float)
    printed = None if printed is None else np.asarray(printed, dtype=float)
    comps = "w x y z" if ours.shape[-1] == 4 else "X Y Z"
    rows = [
        ([str(n)], [(ours[j], None if printed is None else printed[j])])
        for j, n in enumerate(names)
    ]
    return PrintedComparison(
        title, [("quaternion" if ours.shape[-1] == 4 else "point", comps)], [""], rows
    )


def format_segment_table(
    title: str, q, p, t_values, printed_q=None, printed_p=None
) -> PrintedComparison:
    """The paper's Tables 1-2: per segment and local t, the quaternion and its Hopf image, with
    the printed values and their differences when given. ``str()`` of the result is the text:
    a block of quaternions, then a block of Hopf images."""
    q = np.asarray(q, dtype=float)
    p = np.asarray(p, dtype=float)
    rows = []
    for seg in range(q.shape[0]):
        for j, t in enumerate(t_values):
            rows.append(
                (
                    [str(seg + 1), f"{t:.2f}"],
                    [
                        (q[seg, j], None if printed_q is None else printed_q[seg, j]),
                        (p[seg, j], None if printed_p is None else printed_p[seg, j]),
                    ],
                )
            )
    return PrintedComparison(
        title, [("quaternions", "w x y z"), ("Hopf images", "X Y Z")], ["seg", "t"], rows
    )


def format_rows(title: str, label_names, labels, groups, ours, printed=None) -> PrintedComparison:
    """Rows of any layout beside the print: ``groups`` as ``(name, components)`` pairs that
    split each row's columns (e.g. ``("point", "x y z"), ("angle", "theta")``), ``labels`` one
    list of label strings per row, ``ours`` and ``printed`` (optional) of shape (rows, columns).
    ``str()`` of the result is the text: one block per group."""
    ours = np.asarray(ours, dtype=float)
    printed = None if printed is None else np.asarray(printed, dtype=float)
    widths = [len(components.split()) for _, components in groups]
    if ours.ndim != 2 or ours.shape[1] != sum(widths):
        raise ValueError(
            f"Expected ours with {sum(widths)} columns (the groups'), got shape {ours.shape}"
        )
    if printed is not None and printed.shape != ours.shape:
        raise ValueError(
            f"Expected printed with the shape of ours {ours.shape}, got {printed.shape}"
        )
    if len(labels) != len(ours):
        raise ValueError(f"Expected {len(ours)} rows of labels, got {len(labels)}")
    edges = np.cumsum([0] + widths)
    rows = [
        (
            [str(x) for x in labels[r]],
            [
                (ours[r, a:b], None if printed is None else printed[r, a:b])
                for a, b in zip(edges[:-1], edges[1:], strict=True)
            ],
        )
        for r in range(len(ours))
    ]
    return PrintedComparison(title, list(groups), list(label_names), rows)


def _g(x: float, digits: int = 4) -> str:
    """A number for a table: fixed decimals, with tiny rounding shown as 0."""
    return f"{0.0 if abs(x) < 10.0 ** -(digits + 2) else x:.{digits}f}"


def format_method_comparison(results: dict, per: str | None = None, angle_unit: str = "rad") -> str:
    """A table, one row per method: C1 and C2 at the knots, angular speed and acceleration at
    the two ends, path length, peak speed, acceleration and jerk, the largest velocity jump and
    relative acceleration jump at a knot, and how far the curve leaves a held pose.

    Parameters
    ----------
    results : dict
        As :func:`quatplan.compare_methods` returns (method -> (smoothness, metrics)).
    per : str, optional
        The unit of time in the rates' units (``"s"`` for key times in seconds); default the
        curves' parameter (``t`` or ``u``).
    angle_unit : {"rad", "deg"}
        The angle of the rates' units (the path length stays in rad, the hold in deg).
    """
    from ..validation import angle_unit_scale

    f = angle_unit_scale(angle_unit)
    r = angle_unit
    if not results:
        return "(no methods)"
    p = next(iter(results.values()))[1].param if per is None else per
    head = (
        f"{'method':12s} {'C1':>3s} {'C2':>3s} {'|w| ends':>15s} {'|a| ends':>15s} "
        f"{'path':>7s} {'peak |w|':>8s} {'peak |a|':>8s} {'peak jerk':>9s} "
        f"{'|w| jump':>8s} {'|a| jump':>8s} {'hold':>6s}"
    )
    units = (
        f"{'':12s} {'':>3s} {'':>3s} {r + '/' + p:>15s} {r + '/' + p + '^2':>15s} "
        f"{'rad':>7s} {r + '/' + p:>8s} {r + '/' + p + '^2':>8s} {r + '/' + p + '^3':>9s} "
        f"{r + '/' + p:>8s} {'rel.':>8s} {'deg':>6s}"
    )
    lines = [head, units]
    for m, (rep, met) in results.items():
        worst_a = max((k.alpha_jump_rel for k in rep if not k.c2), default=0.0)
        hold = f"{rep.max_hold_excursion * 180 / np.pi:6.2f}" if rep.holds else f"{'-':>6s}"
        lines.append(
            f"{m:12s} {'yes' if rep.c1 else 'no':>3s} {'yes' if rep.c2 else 'no':>3s} "
            f"{_g(f * met.start_speed, 3) + ' ' + _g(f * met.end_speed, 3):>15s} "
            f"{_g(f * met.start_acceleration, 3) + ' ' + _g(f * met.end_acceleration, 3):>15s} "
            f"{met.path_length:7.4f} {f * met.peak_speed:8.4f} "
            + (f"{f * met.peak_acceleration:8.4f} " if rep.c1 else f"{'impulse':>8s} ")
            + f"{f * met.peak_jerk:9.3f} {f * met.max_velocity_jump:8.4f} {worst_a:8.3f} {hold}"
        )
    if any(not rep.c1 for rep, _ in results.values()):
        lines.append(
            "impulse: the angular velocity jumps at a knot (|w| jump), so its "
            "acceleration there is an\nimpulse, however small it is inside segments"
        )
    return "\n".join(lines)


def cell(x: float, width: int, decimals: int) -> str:
    """``x`` right-aligned in ``width`` characters with ``decimals`` decimals, or in three
    significant digits where fixed-point would not fit or would show a value that is not zero
    as 0 (durations of a microsecond, peaks of a million)."""
    text = f"{x:{width}.{decimals}f}"
    if len(text) > width or (x != 0 and abs(x) < 0.5 * 10.0**-decimals):
        text = f"{x:{width}.3g}"
    return text


#: What the uniform-scaling column of a timing table is, and is not (the text table and the
#: check page say it in these words).
UNIFORM_NOTE = (
    "the path starts and ends at rest, so its uniform scaling is itself a "
    "rest-to-rest timing and bounds the optimum from above; without *, it is the "
    "curve's own timing played faster or slower: it need not start or end at rest, "
    "and it counts no impulse where the angular velocity jumps (SLERP's kinks), so "
    "it can be shorter than the optimum and is no rest-to-rest timing"
)


def format_timings(timings: dict, angle_unit: str = "rad") -> str:
    """A table, one row per method: the time-optimal duration of its path under the limits,
    how far it may be above the converged optimum, the bounds it must respect, the peaks of
    the timed motion and the knots where it stops.

    Parameters
    ----------
    timings : dict
        As :func:`quatplan.metrics.compare_timings` returns.
    angle_unit : {"rad", "deg"}
        The angle of the peaks' units (the path length stays in rad).
    """
    from ..validation import angle_unit_scale

    f = angle_unit_scale(angle_unit)
    head = (
        f"{'method':12s} {'duration':>9s} {'within':>8s} {'>= L/W':>7s} {'uniform':>8s}  "
        f"{'path':>7s} {'peak |w|':>8s} {'peak |a|':>8s}  stops"
    )
    units = (
        f"{'':12s} {'s':>9s} {'':>8s} {'s':>7s} {'s':>8s}  {'rad':>7s} "
        f"{angle_unit + '/s':>8s} {angle_unit + '/s^2':>8s}"
    )
    lines = [head, units]
    for m, x in timings.items():
        mark = "*" if x.path_at_rest else " "
        stops = ", ".join(str(k) for k in x.stops) if x.stops else "none"
        if x.cusps:
            stops += f"; {len(x.cusps)} cusp(s) inside segments"
        lines.append(
            f"{m:12s} {cell(x.duration, 9, 4)} {accuracy_text(x.accuracy):>8s} "
            f"{cell(x.lower_bound, 7, 3)} "
            f"{cell(x.uniform_duration, 8, 3)}{mark} {cell(x.path_length, 7, 4)} "
            f"{cell(f * x.peak_speed, 8, 4)} {cell(f * x.peak_acceleration, 8, 4)}  "
            f"{stops}"
        )
    lines.append(
        "within: how far the duration may be above the converged optimum (twice its "
        "change when\nevery interval of the timing's grid is halved); stops: the knots "
        "where the motion rests"
    )
    lines.append(textwrap.fill("* " + UNIFORM_NOTE, 90, break_on_hyphens=False))
    return "\n".join(lines)


def fastest(timings: dict):
    """The methods whose durations cannot be told apart from the fastest one's: ``(best,
    ties)``, ``ties`` the others within the sum of the two durations' accuracies (all of them,
    where an accuracy is unknown: nothing is ranked on a number of unknown error)."""
    if not timings:
        return None, []
    best = min(timings, key=lambda m: timings[m].duration)
    b = timings[best]
    ties = [
        m
        for m, x in timings.items()
        if m != best
        and not x.duration - b.duration > x.duration * x.accuracy + b.duration * b.accuracy
    ]
    return best, ties
