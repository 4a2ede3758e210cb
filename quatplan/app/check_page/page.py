"""The offline page of ``python -m quatplan check`` (:func:`build_check_page`).

Per method it draws the Hopf image beside the traces of the three body axes (3-D, WebGL) and
the angular speed and acceleration against the parameter (2-D, SVG), with the tables. It is one
standalone file (:func:`quatplan.app.html_page.page` with ``standalone=True``): plotly.js and
the style are inlined, nothing is loaded from elsewhere; each figure is drawn when it comes
into view (:data:`~.figures.LAZY_SCRIPT`).
"""

from __future__ import annotations

import math

from ... import body_axes, hopf
from ...validation import ANGLE_UNITS
from .._files import atomic_file
from ..tables import UNIFORM_NOTE
from . import bounds
from .figures import LAZY_SCRIPT, Figures, sphere
from .page_tables import esc, knot_table_html, metrics_table, timing_table
from .results import CheckAnalysis
from .text import format_check_text, recommendation
from .tool import tool_section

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


def build_check_page(
    analysis: CheckAnalysis, title: str, source: str = "", description: str = ""
) -> str:
    """The standalone offline HTML page of ``python -m quatplan check``.

    Parameters
    ----------
    analysis : CheckAnalysis
        From :func:`~quatplan.app.check_page.analyse_poses`.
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
    from .. import html_page

    toc = []
    body = [
        _intro(analysis, source, description),
        f'<p class="qp-verdict">{esc(recommendation(analysis)[1])}</p>',
    ]
    for anchor, name, parts in _sections(analysis, title, Figures()):
        toc.append((2, anchor, name))
        body += parts
    body.append(LAZY_SCRIPT)
    return html_page.page(
        title,
        "\n".join(body),
        plotly=True,
        index=None,
        toc=toc,
        standalone=True,
        extra_css=CHECK_CSS,
    )


def _intro(analysis: CheckAnalysis, source: str, description: str) -> str:
    """What was read, what the parameter is, and what is drawn how."""
    p, n = analysis.param, analysis.n_keys
    r = analysis.angle_unit
    what = description or f"{n:,} key poses" + (f" from {source}" if source else "")
    if p == "t" and analysis.spacing == "keys":
        parameter = f"Parameter: the key times t (s), so rates are in {r}/s."
    elif p == "t":
        parameter = (
            f"Parameter: the key times t (s) of --spacing {analysis.spacing}, from the keys' "
            f"geometry, not the file's, so rates are in {r}/s of those times."
        )
    else:
        parameter = (
            "Parameter: u, one unit per segment (the file has no key times), so rates are per "
            "unit of u, not per second."
        )
    notes = [f"path metrics from {analysis.per_segment} samples per segment"]
    if n > bounds.LABELLED_KEYS:
        notes.append(
            "keys drawn as unlabelled markers"
            + (f" (every {math.ceil(n / bounds.DRAW_POINTS)}-th)" if n > bounds.DRAW_POINTS else "")
        )
    if n - 2 > bounds.FULL_TABLE_KNOTS:
        notes.append(
            f"knot tables over {bounds.FULL_TABLE_KNOTS} knots summarised, in full in collapsed "
            "sections"
        )
    if n - 2 > bounds.KNOT_LINES:
        notes.append(f"knots not marked in the rate plots (over {bounds.KNOT_LINES})")
    return (
        f"<p>{esc(what)}. {parameter}"
        " Knot j is key j, counted from 0 (line: its line in the file). A smooth-looking "
        "Hopf image is not proof of a smooth motion (notebook 06): the tables measure the "
        "jumps of angular velocity and acceleration at every knot.</p>"
        '<p class="qp-muted">Drawn: at most '
        f"{bounds.DRAW_POINTS:,} points per curve, evenly "
        f"in {p}; " + "; ".join(esc(x) for x in notes) + ".</p>"
    )


def _sections(analysis: CheckAnalysis, title: str, figs: Figures):
    """The page's sections in order, each ``(anchor, contents entry, HTML parts)``; the
    figures are numbered in this order."""
    yield "warnings", "Warnings", _warnings_section(analysis)
    yield "summary", "Every method", _summary_section(analysis)
    if analysis.limits is not None:
        yield "timing", "Time-optimal motion", _timing_section(analysis, figs)
    if analysis.positions is not None:
        yield "tool", "The tool path", [tool_section(analysis, figs)]
    hopf_keys = hopf(analysis.keys)
    if analysis.usable:
        yield "hopf", "Hopf images", _hopf_section(analysis, title, hopf_keys, figs)
    axes_keys = body_axes(analysis.keys)  # (n, 3, 3)
    for m, c in analysis.methods.items():
        parts = _method_section(analysis, m, c, hopf_keys, axes_keys, figs)
        yield f"method-{m}", esc(m), parts
    yield "text", "As text", _text_section(analysis)


def _warnings_section(analysis: CheckAnalysis) -> list:
    warn = [(m, w) for m, c in analysis.methods.items() for w in c.warnings]
    if not warn:
        listed = (
            '<p class="qp-fine">No warnings: no kink, no moving hold, no detour, '
            "every curve starts and ends at rest.</p>"
        )
    else:
        listed = (
            '<ul class="qp-warnings">'
            + "\n".join(f"<li><strong>{esc(m)}</strong>: {esc(w)}</li>" for m, w in warn)
            + "</ul>"
        )
    return ['<h2 id="warnings">Warnings</h2>', listed]


def _summary_section(analysis: CheckAnalysis) -> list:
    return [
        '<h2 id="summary">Every method</h2>',
        f"<p>Path length, peak rates and the rates at the first and last key "
        f"(quatplan.path_metrics); SLERP's path, {analysis.slerp_length:.4f} rad, is "
        "the shortest through the keys. Red rows have warnings.</p>",
        metrics_table(analysis),
    ]


def _timing_section(analysis: CheckAnalysis, figs: Figures) -> list:
    f, r = ANGLE_UNITS[analysis.angle_unit], analysis.angle_unit
    W, A = analysis.limits
    parts = [
        '<h2 id="timing">Time-optimal motion</h2>',
        f"<p>The fastest rest-to-rest traversal of each method's path within |&omega;| "
        f"&le; {f * W:g} {r}/s and |&alpha;| &le; {f * A:g} {r}/s&sup2; "
        "(quatplan.time_optimal, "
        "timed along its rotation angle; its grid is refined until the duration "
        "settles). Within: how far the duration may be above the converged optimum "
        "(twice its change when every interval of the grid is halved). The motion stops "
        "only where the direction of "
        "travel jumps (a corner) or reverses (a cusp). "
        "L/W: path length over the speed limit, a lower bound. "
        "Uniform scaling: the same path at one constant time scale (* "
        f"{esc(UNIFORM_NOTE)}).</p>",
        timing_table(analysis),
    ]
    timed = {m: c.timing for m, c in analysis.usable.items() if c.timing is not None}
    if timed:
        from ..plotting import timed_rates_figure

        figure = timed_rates_figure(
            timed,
            title="timed motions, one method a row (limits dashed)",
            samples=bounds.DRAW_POINTS,
            angle_unit=r,
        )
        parts.append(figs.html(figure))
    return parts


def _hopf_section(analysis: CheckAnalysis, title: str, hopf_keys, figs: Figures) -> list:
    images = {m: c.drawing["hopf"] for m, c in analysis.usable.items()}
    return [
        '<h2 id="hopf">Hopf images of every method</h2>',
        "<p>The paper's picture (eq. 10): the body y axis, relabelled. It forgets "
        "the rotation about that axis; the per-method sections add the traces of "
        "all three body axes.</p>",
        figs.html(sphere(images, hopf_keys, f"Hopf images: {title}")),
    ]


def _method_section(analysis: CheckAnalysis, m: str, c, hopf_keys, axes_keys, figs) -> list:
    """One method: its warnings, knot table, Hopf image and body axes, speed and
    acceleration."""
    from ..plotting import rates_figure

    parts = [f'<h2 id="method-{m}">{esc(m)}</h2>']
    if c.refused is not None:
        return parts + [
            f'<ul class="qp-warnings"><li>refused for these keys: {esc(c.refused)}</li></ul>'
        ]
    if c.warnings:
        parts.append(
            '<ul class="qp-warnings">'
            + "\n".join(f"<li>{esc(w)}</li>" for w in c.warnings)
            + "</ul>"
        )
    p, f, r = analysis.param, ANGLE_UNITS[analysis.angle_unit], analysis.angle_unit
    parts.append(knot_table_html(c.smoothness, analysis.lines, r))
    d = c.drawing
    axes = {f"body {a}": d["axes"][:, j, :] for j, a in enumerate("xyz")}
    hopf_fig = sphere({m: d["hopf"]}, hopf_keys, f"{m}: Hopf image", size=(480, 440))
    axes_fig = sphere(
        axes,
        axes_keys.reshape(-1, 3),
        f"{m}: body axes x, y, z",
        size=(480, 440),
        labels=False,
        marker_name="keys (x, y, z axes)",
    )
    parts.append('<div class="qp-pair">' + figs.html(hopf_fig) + figs.html(axes_fig) + "</div>")
    knots = c.curve.knots[1:-1] if analysis.n_keys - 2 <= bounds.KNOT_LINES else ()
    rates = rates_figure(
        {m: [(x, f * v) for x, v in d["omega"]]},
        {m: [(x, f * v) for x, v in d["alpha"]]},
        knots=knots,
        title=f"{m}: angular speed and acceleration (world frame)",
        xlabel="t (s)" if p == "t" else "u",
        speed_unit=f"{r}/s" if p == "t" else f"{r} per unit of u",
        acceleration_unit=(f"{r}/s\u00b2" if p == "t" else f"{r} per unit of u squared"),
    )
    parts.append(figs.html(rates))
    parts.append(f'<p class="qp-muted">Rates: {esc(d["rates_note"])}.</p>')
    return parts


def _text_section(analysis: CheckAnalysis) -> list:
    return [
        '<h2 id="text">The same, as text</h2>',
        f'<details><summary>what the command printed</summary><pre class="qp-text">'
        f"{esc(format_check_text(analysis))}</pre></details>",
    ]


def write_atomically(path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file, so no half-written file remains."""
    with atomic_file(path) as f:
        f.write(text)
