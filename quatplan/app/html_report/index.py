"""The report's front page: the claims table, paper by paper, and the list of notebooks."""

from __future__ import annotations

import html
import re

from .. import html_page
from ..claims import CLAIMS, PAPERS
from .errors import ReportError
from .pages import markdown_heading_text, markdown_html
from .poses import PosesRun


def _verdict_class(verdict: str) -> str:
    return "qp-verdict qp-verdict-" + re.sub(r"[^a-z]+", "-", verdict.lower()).strip("-")


def _claims_table(rows) -> str:
    """One paper's claims as a table, in a box of its own that scrolls if a narrow window
    cannot hold it."""
    return (
        '<div class="qp-wide"><table class="qp-claims"><thead><tr><th>claim</th>'
        "<th>the paper says</th><th>we find</th><th>verdict</th><th>evidence</th>"
        "</tr></thead><tbody>\n" + "\n".join(rows) + "\n</tbody></table></div>"
    )


def index_html(entries, claims=CLAIMS, poses: PosesRun | None = None) -> str:
    """The report's front page: the claims table and the list of notebooks.

    Parameters
    ----------
    entries : list of dict
        One per page, in reading order, with keys ``page`` (file name), ``notebook`` (stem),
        ``title``, ``summary`` (markdown), ``download`` (file name) and ``headings``
        (:func:`~quatplan.app.html_report.pages.page_headings` of the page).
    claims : sequence of :class:`quatplan.app.claims.Claim`
        Claims whose notebook is not among ``entries`` are left out.
    poses : PosesRun, optional
        The report is on a reader's poses (``report --poses``): the index says whose, which
        notebooks ran on them, and that the claims table is about the paper's example; its
        evidence column names the sections without linking them (these pages show the
        reader's poses, the evidence is in the report on the paper's example).

    Raises
    ------
    ReportError
        A claim names a section its notebook does not have.
    """
    rows = _claim_rows(entries, claims, poses)
    parts = [_INTRO]
    toc = []
    if poses is not None:
        toc.append((2, "poses", "Whose poses"))
        parts.append('<h2 id="poses">Whose poses</h2>')
        parts.append(poses.describe_html(entries))
    lead = True  # the verdicts are explained above the first table
    for key, paper_rows in rows.items():
        if not paper_rows:
            continue
        heading, anchor, cites = PAPERS[key]
        toc.append((2, anchor, heading))
        parts.append(f'<h2 id="{anchor}">{html.escape(heading)}</h2>')
        if cites:
            parts.append(f"<p>{cites}</p>")
        if lead:
            parts += _verdicts_explained(poses)
            lead = False
        parts.append(_claims_table(paper_rows))
    toc.append((2, "notebooks", "The notebooks"))
    parts.append('<h2 id="notebooks">The notebooks</h2>\n<ol class="qp-notebooks">')
    for e in entries:
        parts.append(
            f'<li><a href="{html.escape(e["page"], quote=True)}">{html.escape(e["title"])}</a>'
            f' <span class="qp-muted">(<a href="{html.escape(e["download"], quote=True)}" '
            f"download>{html.escape(e['download'])}</a>)</span>"
            f"{markdown_html(e['summary'])}</li>"
        )
    parts.append("</ol>")
    first = (entries[0]["page"], entries[0]["title"]) if entries else None
    title = "quatplan: a reproduction of Pu et al. (2020)"
    if poses is not None:
        title += f", on the poses of {poses.name}"
    return html_page.page(title, "\n".join(parts), next=first, index=None, toc=toc)


#: The index's opening paragraph: the paper reproduced, and how its numbers are compared.
_INTRO = """<p>An executable, tested reproduction of PU Ya-song, ZHANG Wen-bin, LIN Xiao-jun,
GUO De-wei, MIN Jie, &ldquo;Application of Hopf mapping in quaternion orientation planning of
manipulator&rdquo;, <i>Journal of Mechanical &amp; Electrical Engineering</i> 37(11):1387-1392,
2020 (DOI 10.3969/j.issn.1001-4551.2020.11.023). Every number of the paper is recomputed from
the key poses as its text states them; printed values are rounded to 3 decimals, so a
difference up to 0.0005 is rounding. Every page opens offline.</p>"""


def _claim_rows(entries, claims, poses) -> dict:
    """Each paper's claims (a key of :data:`~quatplan.app.claims.PAPERS`) as table rows whose
    evidence links the section of its notebook's page (names it, on a reader's poses)."""
    by_stem = {e["notebook"]: e for e in entries}
    rows = {key: [] for key in PAPERS}
    for c in claims:
        entry = by_stem.get(c.notebook)
        if entry is None:
            continue
        want = markdown_heading_text(c.section)
        found = [h for h in entry["headings"] if h[3] == want]
        if not found:
            raise ReportError(
                "index",
                None,
                f"claim {c.claim!r}: {c.notebook} has no section headed {c.section!r}",
            )
        _, anchor, inner, _ = found[0]
        href = html.escape(f"{entry['page']}#{anchor}", quote=True)
        number = c.notebook.split("-", 1)[0]
        evidence = (
            f"{number} · {inner}"
            if poses is not None
            else f'<a href="{href}">{number} · {inner}</a>'
        )
        rows[c.paper].append(
            f"<tr><td>{markdown_html(c.claim)}</td><td>{markdown_html(c.paper_says)}</td>"
            f"<td>{markdown_html(c.we_find)}</td>"
            f'<td><span class="{_verdict_class(c.verdict)}">{html.escape(c.verdict)}</span></td>'
            f"<td>{evidence}</td></tr>"
        )
    return rows


def _verdicts_explained(poses) -> list[str]:
    """What stands above the first claims table: on a reader's poses, that the table is about
    the paper's example; the verdicts and what the last column does."""
    parts = []
    if poses is not None:
        parts.append(
            "<p><b>This table is about the paper&#39;s example</b> (its three key "
            "poses), not about the poses above: it is the same in every report. Its "
            "evidence is in the report on the paper&#39;s example "
            "(<code>python -m quatplan report</code>, build/report); the sections "
            "it names are on these pages too, but show the poses above.</p>"
        )
    parts.append(
        '<p class="qp-muted">Verdicts: <b>reproduced</b> (within rounding); '
        "<b>reproduced with errata</b> (after correcting misprints that the paper's "
        "own numbers expose); <b>not reproduced</b>; <b>refuted in general</b> "
        "(true of the example, false as a method). The last column "
        + ("names" if poses is not None else "links to")
        + " the evidence.</p>"
    )
    return parts
