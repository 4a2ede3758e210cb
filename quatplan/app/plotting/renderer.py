"""The report's plotly renderer: a figure as plotly's JSON for a notebook (the same on every
run), and as HTML for a page that loads the report's shared plotly.js."""

from __future__ import annotations


def plotly_json(fig) -> dict:
    """The figure as the JSON of plotly's mime type, compact and the same on every run.

    Numeric arrays stay as plotly's typed-array spec (``{"dtype", "bdata"}``: base64 of the
    array's bytes), so a float32 array (:func:`~quatplan.app.plotting.sphere_figure` makes
    them) costs 4 bytes a number. The layout's template keeps the defaults of the trace types
    the figure has only.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure or dict

    Returns
    -------
    dict
        ``{"data": [...], "layout": {...}}``, plain JSON types.
    """
    import json

    import plotly.io as pio

    out = json.loads(pio.to_json(fig, validate=False, remove_uids=False))
    template = out.get("layout", {}).get("template", {})
    if isinstance(template.get("data"), dict):
        used = {t.get("type", "scatter") for t in out.get("data", [])}
        template["data"] = {k: v for k, v in template["data"].items() if k in used}
    return out


def figure_html(fig_json: dict, div_id: str) -> str:
    """HTML for a figure on a page that loads plotly.js itself (the report's shared copy).

    Parameters
    ----------
    fig_json : dict
        As :func:`plotly_json` returns, or a notebook's ``application/vnd.plotly.v1+json``.
    div_id : str
        The ``id`` of the figure's ``<div>``: the page's figures are named in order, so that
        the page is the same on every build.

    Returns
    -------
    str
        A ``<div>`` and a ``<script>`` calling ``Plotly.newPlot``; no plotly.js, no MathJax,
        nothing loaded from elsewhere.
    """
    import plotly.io as pio

    return pio.to_html(
        dict(fig_json),
        include_plotlyjs=False,
        include_mathjax=False,
        full_html=False,
        div_id=div_id,
        validate=False,
        config={"displaylogo": False},
    )


def use_report_renderer() -> str:
    """Make plotly's default renderer ``plotly_mimetype`` and return that name.

    ``fig.show()`` then gives plotly's JSON mime type alone: deterministic, so nbval compares
    it strictly, and JupyterLab draws it. The report's figures use
    :func:`~quatplan.app.plotting.show_figure` instead, which adds a static image for GitHub
    and nbviewer.
    """
    import plotly.io as pio

    pio.renderers.default = "plotly_mimetype"
    return pio.renderers.default
