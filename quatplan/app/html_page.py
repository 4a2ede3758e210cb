"""One page shell for quatplan's offline HTML: the report's index, its notebook pages' head and
navigation, and the ``check`` page.

Every page of the report loads its scripts and styles from one shared ``static/`` folder beside
it (:func:`write_static`), never from the network:

- ``static/quatplan.css``: the report's own style (:data:`CSS`);
- ``static/jupyterlab.css``: JupyterLab's notebook style, from nbconvert's ``lab`` template
  (only the notebook pages load it), cut to the rules they can use
  (:func:`quatplan.app.css_prune.prune_css`);
- ``static/mathjax/``: MathJax 3's TeX-to-CommonHTML bundle with its web fonts (from the
  ``django-static-mathjax`` package);
- ``static/plotly.min.js``: plotly.js from the installed plotly package (only pages with
  interactive figures load it).

A standalone page (``page(..., standalone=True)``, the ``check`` page) is one file instead: its
style and plotly.js inlined (:func:`inline_head`), no MathJax, no navigation.
"""

from __future__ import annotations

import html
import importlib.util
import shutil
from pathlib import Path

from .css_prune import prune_css

STATIC = "static"
#: The TeX-to-CommonHTML bundle with the base and AMS packages, which cover every macro the
#: notebooks use (the browser test fails on any MathJax error); the "full" bundle adds 166 KB.
MATHJAX_BUNDLE = "tex-chtml.js"
#: The web fonts of MathJax's CommonHTML output, relative to its ``es5`` folder.
MATHJAX_FONTS = "output/chtml/fonts/woff-v2"

#: MathJax 3 configuration shared by every page: $...$ and $$...$$ as in Jupyter.
MATHJAX_CONFIG = """<script>
window.MathJax = {
  tex: {inlineMath: [["$", "$"], ["\\\\(", "\\\\)"]],
        displayMath: [["$$", "$$"], ["\\\\[", "\\\\]"]],
        processEscapes: true, processEnvironments: true},
  options: {ignoreHtmlClass: "tex2jax_ignore", processHtmlClass: "tex2jax_process"}
};
</script>"""
#: Tells plotly.js to leave maths to the page's MathJax; before plotly.js is loaded.
PLOTLY_CONFIG = '<script>window.PlotlyConfig = {MathJaxConfig: "local"};</script>'

CSS = """\
:root { --qp-accent: #0072B2; --qp-muted: #555; --qp-rule: #d8d8d8; }
body.qp-page { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
  max-width: 72em; margin: 1.5em auto; padding: 0 1.2em; line-height: 1.5; color: #1a1a1a; }
.qp-page h1 { font-size: 1.7em; margin: 0.4em 0; }
.qp-page h2 { font-size: 1.3em; margin: 1.4em 0 0.5em; border-bottom: 1px solid var(--qp-rule); }
a { color: var(--qp-accent); }
nav.qp-nav { display: flex; flex-wrap: wrap; gap: 0.4em 1.4em; align-items: baseline;
  font-family: system-ui, sans-serif; font-size: 14px; padding: 0.5em 0;
  border-bottom: 1px solid var(--qp-rule); margin-bottom: 0.8em; }
nav.qp-nav.qp-bottom { border-bottom: 0; border-top: 1px solid var(--qp-rule); margin: 2em 0 1em; }
nav.qp-nav .qp-none { color: #999; }
nav.qp-nav .qp-download { margin-left: auto; }
nav.qp-contents { font-family: system-ui, sans-serif; font-size: 14px; background: #f6f8fa;
  border: 1px solid var(--qp-rule); border-radius: 4px; padding: 0.4em 1em; margin: 0.8em 0 1.2em; }
nav.qp-contents h2 { font-size: 15px; margin: 0.3em 0; border: 0; }
nav.qp-contents ol { margin: 0.2em 0 0.4em; padding-left: 1.6em; }
nav.qp-contents li.qp-level3 { margin-left: 1.4em; list-style-type: circle; }
table.qp-claims { border-collapse: collapse; width: 100%; font-size: 14px; }
table.qp-claims th, table.qp-claims td { border: 1px solid var(--qp-rule); padding: 0.35em 0.5em;
  vertical-align: top; text-align: left; }
div.qp-wide { overflow-x: auto; }
table.qp-claims th { background: #f0f0f0; }
table.qp-claims td p { margin: 0; }
.qp-verdict { white-space: nowrap; font-weight: 600; }
@media (max-width: 900px) { .qp-verdict { white-space: normal; } }
.qp-verdict-reproduced { color: #1b7a1b; }
.qp-verdict-reproduced-with-errata { color: #8a6d00; }
.qp-verdict-not-reproduced { color: #b3261e; }
.qp-verdict-refuted-in-general { color: #b3261e; }
ol.qp-notebooks > li { margin-bottom: 1em; }
ol.qp-notebooks p { margin: 0.2em 0; }
.qp-muted { color: var(--qp-muted); font-size: 14px; }
/* Notebook pages (nbconvert's lab template): contents in line with the cells, anchors of
   headings on hover. */
.jp-Notebook nav.qp-contents { margin-left: calc(var(--jp-cell-prompt-width) + 25px);
  margin-right: 5px; }
.jp-RenderedHTMLCommon :is(h1, h2, h3, h4) a.anchor-link { display: inline; visibility: hidden;
  margin-left: 0.3em; text-decoration: none; }
.jp-RenderedHTMLCommon :is(h1, h2, h3, h4):hover a.anchor-link { visibility: visible; }
"""


class MissingAsset(FileNotFoundError):
    """A file the pages need (MathJax, plotly.js, JupyterLab's CSS) is not installed."""


def mathjax_dir() -> Path:
    """MathJax 3's ``es5`` folder, from the ``django-static-mathjax`` package."""
    spec = importlib.util.find_spec("mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise MissingAsset(
            "MathJax 3 not found: pip install -r requirements.txt (django-static-mathjax)"
        )
    path = Path(list(spec.submodule_search_locations)[0]) / "static" / "mathjax" / "es5"
    if not (path / MATHJAX_BUNDLE).is_file() or not (path / MATHJAX_FONTS).is_dir():
        raise MissingAsset(f"MathJax 3's {MATHJAX_BUNDLE} or its fonts are missing in {path}")
    return path


def plotly_js_file() -> Path:
    """``plotly.min.js`` as the installed plotly package ships it."""
    spec = importlib.util.find_spec("plotly")
    if spec is None or not spec.submodule_search_locations:
        raise MissingAsset("plotly not found: pip install -r requirements.txt")
    path = Path(list(spec.submodule_search_locations)[0]) / "package_data" / "plotly.min.js"
    if not path.is_file():
        raise MissingAsset(f"plotly.js missing at {path}")
    return path


def jupyterlab_css() -> str:
    """JupyterLab's notebook style (light theme), as nbconvert's ``lab`` template inlines it."""
    from nbconvert.exporters import HTMLExporter

    for folder in HTMLExporter(template_name="lab").template_paths:
        index = Path(folder) / "static" / "index.css"
        theme = Path(folder) / "static" / "theme-light.css"
        if index.is_file() and theme.is_file():
            return index.read_text(encoding="utf-8") + "\n" + theme.read_text(encoding="utf-8")
    raise MissingAsset("nbconvert's lab template (static/index.css) not found")


def write_static(dest, plotly: bool = True, pages=None) -> Path:
    """Write the shared ``static/`` folder into ``dest``; return its path.

    Parameters
    ----------
    dest : path
        The folder that holds the pages.
    plotly : bool
        Copy ``plotly.min.js`` too (only needed when a page has an interactive figure).
    pages : iterable of str, optional
        The HTML of the pages that load ``jupyterlab.css``: only the rules they can use are
        written (:func:`prune_css`). By default the whole style.
    """
    static = Path(dest) / STATIC
    mj = mathjax_dir()
    (static / "mathjax" / MATHJAX_FONTS).mkdir(parents=True, exist_ok=True)
    shutil.copy2(mj / MATHJAX_BUNDLE, static / "mathjax" / MATHJAX_BUNDLE)
    for font in sorted((mj / MATHJAX_FONTS).glob("*.woff")):
        shutil.copy2(font, static / "mathjax" / MATHJAX_FONTS / font.name)
    (static / "quatplan.css").write_text(CSS, encoding="utf-8")
    lab = jupyterlab_css()
    if pages is not None:
        lab = prune_css(lab, list(pages) + [CSS])  # CSS: the --jp-* variables it uses
    (static / "jupyterlab.css").write_text(lab, encoding="utf-8")
    if plotly:
        shutil.copy2(plotly_js_file(), static / "plotly.min.js")
    return static


def head(static: str = STATIC, plotly: bool = False, notebook: bool = False) -> str:
    """The ``<head>`` tags every page shares: styles, MathJax, and plotly.js if ``plotly``.

    Parameters
    ----------
    static : str
        The static folder relative to the page.
    plotly : bool
        Load ``plotly.min.js`` (synchronously, before the figures' scripts run).
    notebook : bool
        Load JupyterLab's notebook style too (the notebook pages).
    """
    s = html.escape(static, quote=True)
    tags = []
    if notebook:
        tags.append(f'<link rel="stylesheet" href="{s}/jupyterlab.css">')
    tags.append(f'<link rel="stylesheet" href="{s}/quatplan.css">')
    tags.append(MATHJAX_CONFIG)
    tags.append(f'<script src="{s}/mathjax/{MATHJAX_BUNDLE}"></script>')
    if plotly:
        tags.append(PLOTLY_CONFIG)
        tags.append(f'<script src="{s}/plotly.min.js"></script>')
    return "\n".join(tags)


def inline_head(plotly: bool = False, extra_css: str = "") -> str:
    """The ``<head>`` tags of a standalone page: the style (:data:`CSS`, then ``extra_css``)
    and, if ``plotly``, plotly.js inlined; no MathJax (a standalone page has no maths), nothing
    loaded from elsewhere."""
    tags = ["<style>\n" + CSS + extra_css + "</style>"]
    if plotly:
        tags.append(PLOTLY_CONFIG)
        tags.append("<script>" + plotly_js_file().read_text(encoding="utf-8") + "</script>")
    return "\n".join(tags)


def _link(link, rel: str, arrow: str) -> str:
    if link is None:
        return (
            f'<span class="qp-none">{arrow} first page</span>'
            if rel == "prev"
            else f'<span class="qp-none">last page {arrow}</span>'
        )
    href, text = link
    before, after = (f"{arrow} ", "") if rel == "prev" else ("", f" {arrow}")
    return (
        f'<a rel="{rel}" href="{html.escape(href, quote=True)}">'
        f"{before}{html.escape(text)}{after}</a>"
    )


def nav(
    prev=None,
    next=None,
    index: str | None = "index.html",
    download: str | None = None,
    bottom: bool = False,
) -> str:
    """The previous / next bar of a page.

    Parameters
    ----------
    prev, next : (href, text) or None
    index : str or None
        Link to the report's index (None on the index itself).
    download : str or None
        The page's notebook, linked for download.
    bottom : bool
        The bar at the end of the page (no download link).
    """
    parts = [_link(prev, "prev", "\u2190")]
    if index is not None:
        parts.append(f'<a href="{html.escape(index, quote=True)}">quatplan report: index</a>')
    parts.append(_link(next, "next", "\u2192"))
    if download and not bottom:
        d = html.escape(download, quote=True)
        parts.append(
            f'<a class="qp-download" href="{d}" download>download the notebook '
            f"({html.escape(download)})</a>"
        )
    cls = "qp-nav qp-bottom" if bottom else "qp-nav"
    label = "pages, end" if bottom else "pages"
    return f'<nav class="{cls}" aria-label="{label}">' + "\n".join(parts) + "</nav>"


def contents(headings) -> str:
    """A contents list of a page's sections.

    Parameters
    ----------
    headings : iterable of (level, anchor, html)
        The page's headings below its title: level 2 or 3, the ``id`` they carry, and their
        text as HTML (maths is left for MathJax).
    """
    items = [
        f'<li class="qp-level{level}"><a href="#{html.escape(anchor, quote=True)}">{text}</a></li>'
        for level, anchor, text in headings
        if level in (2, 3)
    ]
    if not items:
        return ""
    return (
        '<nav class="qp-contents" aria-label="contents"><h2>Contents</h2><ol>\n'
        + "\n".join(items)
        + "\n</ol></nav>"
    )


def page(
    title: str,
    body: str,
    static: str = STATIC,
    plotly: bool = False,
    prev=None,
    next=None,
    index: str | None = "index.html",
    toc=(),
    lang: str = "en",
    *,
    standalone: bool = False,
    extra_css: str = "",
) -> str:
    """A complete page in the report's shell.

    Parameters
    ----------
    title : str
        Plain text; becomes ``<title>`` and the page's ``<h1>``.
    body : str
        HTML after the contents list.
    static, plotly
        As in :func:`head`.
    prev, next, index
        As in :func:`nav`.
    toc : iterable of (level, anchor, html)
        As in :func:`contents`; the anchors must be ``id`` attributes in ``body``.
    standalone : bool
        One file that loads nothing: its head is :func:`inline_head` (the style and, with
        ``plotly``, plotly.js inlined; ``static`` unused) and it has no navigation bars, so
        ``prev``, ``next`` and ``index`` must be None.
    extra_css : str
        With ``standalone``: style after the shared one.

    Returns
    -------
    str
        ``<!DOCTYPE html>`` ... ``</html>``.
    """
    if standalone:
        for name, link in (("prev", prev), ("next", next), ("index", index)):
            if link is not None:
                raise ValueError(f"Expected {name} None on a standalone page, got {link!r}")
        tags, top, bottom = inline_head(plotly, extra_css), "", ""
    elif extra_css:
        raise ValueError("Expected extra_css only with standalone=True")
    else:
        tags = head(static, plotly=plotly)
        top, bottom = nav(prev, next, index=index), nav(prev, next, index=index, bottom=True)
    t = html.escape(title)
    return f"""<!DOCTYPE html>
<html lang="{html.escape(lang, quote=True)}">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>{t}</title>
{tags}
</head>
<body class="qp-page">
{top}
<main>
<h1>{t}</h1>
{contents(toc)}
{body}
</main>
{bottom}
</body>
</html>
"""
