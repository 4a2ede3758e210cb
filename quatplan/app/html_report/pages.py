"""Exporting the report's pages: an executed notebook as an HTML page in JupyterLab's style,
with navigation, a contents list of its sections and its images as files; its headings."""

from __future__ import annotations

import copy
import html
import re
from pathlib import Path

import nbformat

from .. import html_page
from .errors import ReportError
from .outputs import compact_images, plotly_to_html, strip_remote_scripts

TEMPLATE_DIR = Path(__file__).resolve().parent.parent / "templates"
TEMPLATE_NAME = "quatplan_report"
_CONTENTS = "<!--quatplan:contents-->"

_REMOTE_TAG = re.compile(r"<(script|link|img)[^>]*\b(src|href)=\"https?://", re.I)
_HEADING = re.compile(r"<h([1-6])\s+id=\"([^\"]+)\"[^>]*>(.*?)</h\1>", re.S)
_ANCHOR_LINK = re.compile(r"<a class=\"anchor-link\"[^>]*>.*?</a>", re.S)
_TAG = re.compile(r"<[^>]+>")


def notebook_title(nb, fallback: str) -> str:
    """The text of the notebook's first ``# `` heading, or ``fallback``."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return fallback


def summary_markdown(nb) -> str:
    """The first paragraph after the title of the first markdown cell."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            paras = [p for p in cell.source.split("\n\n") if p.strip() and not p.startswith("#")]
            if paras:
                return paras[0].strip()
    return ""


def markdown_html(text: str) -> str:
    """Markdown as HTML, by nbconvert's renderer (mistune); ``$...$`` is left for MathJax."""
    from nbconvert.filters.markdown_mistune import markdown2html_mistune

    return markdown2html_mistune(text).strip()


def _plain(fragment: str) -> str:
    return " ".join(html.unescape(_TAG.sub("", fragment)).split())


def page_headings(page: str):
    """The headings of an exported page that carry an ``id``.

    Returns
    -------
    list of (level, id, html, text)
        ``html`` is the heading's content without its anchor link; ``text`` the same as plain,
        whitespace-normalised text (``$...$`` kept).
    """
    out = []
    for m in _HEADING.finditer(page):
        inner = _ANCHOR_LINK.sub("", m.group(3)).strip()
        out.append((int(m.group(1)), html.unescape(m.group(2)), inner, _plain(inner)))
    return out


def markdown_heading_text(line: str) -> str:
    """A markdown heading line as :func:`page_headings` reports its text."""
    return _plain(markdown_html(line))


def export_html(
    nb,
    title: str,
    prev=None,
    next=None,
    download: str | None = None,
    files_dir: str | None = None,
    banner: str = "",
):
    """One HTML page for an executed notebook.

    Parameters
    ----------
    nb : NotebookNode
        Not modified.
    title : str
    prev, next : (href, text) or None
        Neighbouring pages.
    download : str or None
        File name of the notebook's copy beside the page.
    files_dir : str or None
        Folder (relative to the page) for the page's images, which are then files rather than
        base64 inside the page (a quarter smaller). None: embed them.
    banner : str
        HTML shown under the top navigation (``report --poses``: whose poses these are).

    Returns
    -------
    body : str
        The page: the notebook in JupyterLab's style, navigation, a contents list of its
        sections, figures drawn by the shared plotly.js, maths by the shared MathJax.
    files : dict of str -> bytes
        The images, by path relative to the page (empty when ``files_dir`` is None).
    """
    from nbconvert import HTMLExporter
    from traitlets.config import Config

    nb = nbformat.from_dict(copy.deepcopy(nb))
    strip_remote_scripts(nb)
    figures = plotly_to_html(nb)
    resources = {
        "metadata": {"name": title},
        "quatplan": {
            "head": html_page.head(plotly=figures > 0, notebook=True),
            "top": html_page.nav(prev, next, download=download) + banner,
            "after_first_cell": _CONTENTS,
            "bottom": html_page.nav(prev, next, bottom=True),
        },
    }
    config = Config()
    if files_dir is not None:
        config.ExtractOutputPreprocessor.enabled = True
        resources.update(
            unique_key=Path(files_dir).name.removesuffix("_files"), output_files_dir=files_dir
        )
    exporter = HTMLExporter(
        template_name=TEMPLATE_NAME, config=config, extra_template_basedirs=[str(TEMPLATE_DIR)]
    )
    body, res = exporter.from_notebook_node(nb, resources=resources)
    toc = [(level, anchor, inner) for level, anchor, inner, _ in page_headings(body)]
    body = body.replace(_CONTENTS, html_page.contents(toc), 1)
    if _REMOTE_TAG.search(body):
        raise ReportError(title, None, "the HTML page still loads something remote")
    return body, dict(res.get("outputs", {}))


def export_page(j: int, path: Path, nb, titles, pages, banner: str = ""):
    """Page ``j`` of the report: its HTML, its images, and its entry for the index."""
    compact_images(nb)
    prev = ("index.html", "index") if j == 0 else (pages[j - 1], titles[j - 1])
    nxt = (pages[j + 1], titles[j + 1]) if j + 1 < len(pages) else None
    body, files = export_html(
        nb,
        titles[j],
        prev=prev,
        next=nxt,
        download=path.name,
        files_dir=f"{path.stem}_files",
        banner=banner,
    )
    entry = {
        "page": pages[j],
        "notebook": path.stem,
        "title": titles[j],
        "summary": summary_markdown(nb),
        "download": path.name,
        "headings": page_headings(body),
    }
    return body, files, entry
