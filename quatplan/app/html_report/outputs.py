"""What the build does to a notebook's outputs: PNGs compacted, remote scripts removed, plotly's
JSON turned into HTML drawn by the report's shared plotly.js."""

from __future__ import annotations

import base64
import copy
import re

from ..sameness import PLOTLY_MIME

#: Remote scripts that outputs may carry (plotly adds MathJax from a CDN to HTML figures).
_REMOTE_SCRIPT = re.compile(r"<script[^>]*\bsrc=\"https?://[^\"]*\"[^>]*>\s*</script>", re.I)


def compact_images(nb) -> int:
    """Store PNG outputs as 256-colour palette PNGs where that is smaller
    (:func:`quatplan.app.plotting.compact_png`); return how many. The package's own figures come
    out of the kernel compact already, so that nbval can compare them byte for byte. Any other
    PNG (a figure shown with ``plt.show()``) is compacted here, so the committed bytes differ
    from a run's and nbval fails on it: the report's notebooks show figures through
    ``plotting.save_figure(..., show=True)`` and ``plotting.show_figure`` only (tested)."""
    from ..plotting import compact_png

    changed = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "image/png" not in data:
                continue
            raw = base64.b64decode("".join(data["image/png"]))
            small = compact_png(raw)
            if small is not raw:
                data["image/png"] = base64.b64encode(small).decode("ascii")
                changed += 1
    return changed


def strip_remote_scripts(nb) -> int:
    """Remove remote ``<script src="http...">`` tags from HTML outputs; return how many."""
    removed = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "text/html" in data:
                text = data["text/html"]
                text = "".join(text) if isinstance(text, list) else text
                new, n = _REMOTE_SCRIPT.subn("", text)
                if n:
                    data["text/html"] = new
                    removed += n
    return removed


def plotly_to_html(nb) -> int:
    """Replace each output's plotly JSON (and its PNG) by HTML that draws it; return how many.

    The figures' ``<div>`` ids are ``figure-1``, ``figure-2``, ... in page order. The page
    must load plotly.js (:func:`quatplan.app.html_page.head` with ``plotly=True``).
    """
    from ..plotting import figure_html

    n = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if PLOTLY_MIME in data:
                n += 1
                fig = copy.deepcopy(data[PLOTLY_MIME])
                out["data"] = {
                    "text/html": figure_html(fig, f"figure-{n}"),
                    "text/plain": data.get("text/plain", ""),
                }
    return n
