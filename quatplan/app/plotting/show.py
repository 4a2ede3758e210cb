"""Showing and saving figures: an interactive figure with its static rendering as one notebook
output, and every static figure of the report written to figures/ under a deterministic name."""

from __future__ import annotations

import re
from pathlib import Path

from .._files import atomic_file
from ..sameness import PLOTLY_MIME
from .palette import compact_png
from .renderer import plotly_json
from .style import DRAWING, FIGURE_DPI, INLINE_DPI

_FIG_NAME = re.compile(r"^fig[0-9]+[a-z]?(-[a-z0-9]+)+$")


def figure_bundle(fig, static=None, dpi: int = 90, png: bytes | None = None) -> dict:
    """One mime bundle for an interactive figure and its static rendering.

    - ``application/vnd.plotly.v1+json`` (:func:`plotly_json`): JupyterLab's plotly extension
      draws it; the report build turns it into HTML that uses the report's shared plotly.js.
    - ``image/png``: ``static`` (a matplotlib figure of the same curves, for example from
      :func:`~quatplan.app.plotting.sphere_axes`), which GitHub and nbviewer show, as they do
      not know plotly's type.
    - ``text/plain``: the figure's title.

    Parameters
    ----------
    fig : plotly.graph_objects.Figure
    static : matplotlib.figure.Figure, optional
    dpi : int
        Resolution of the PNG.
    png : bytes, optional
        The static rendering already drawn (instead of ``static``).

    Returns
    -------
    dict of mime type -> data (the PNG base64-encoded, as notebooks store it)
    """
    import base64
    import io

    data = plotly_json(fig)
    bundle = {PLOTLY_MIME: data}
    if png is None and static is not None:
        buf = io.BytesIO()
        import matplotlib as mpl

        with mpl.rc_context(DRAWING):
            static.savefig(
                buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None}
            )
        png = compact_png(buf.getvalue())
    if png is not None:
        bundle["image/png"] = base64.b64encode(png).decode("ascii")
    title = data.get("layout", {}).get("title", {})
    title = title.get("text", "") if isinstance(title, dict) else str(title or "")
    bundle["text/plain"] = f"<interactive figure{': ' + title if title else ''}>"
    return bundle


def show_figure(
    fig, static=None, dpi: int = 90, save_as: str | None = None, folder="figures"
) -> Path | None:
    """Display an interactive figure with its static rendering as one output (see
    :func:`figure_bundle`).

    The output is the same on every run (nbval compares the plotly JSON, the PNG and the text
    strictly).
    ``static`` is closed afterwards, so that matplotlib's inline backend does not show it a
    second time. With ``save_as`` (a :func:`save_figure` name) the static rendering is also
    written to ``folder``, drawn once: the file at :func:`save_figure`'s resolution, the shown
    PNG resampled from it to ``dpi``; the file's path is returned.
    """
    from IPython.display import display

    path = png = None
    if save_as is not None:
        if static is None:
            raise ValueError("save_as needs the static rendering (static=...) to write")
        path, drawn = _write_png(static, save_as, folder, FIGURE_DPI)
        png = _resampled(drawn, min(1.0, dpi / FIGURE_DPI))
    display(figure_bundle(fig, static, dpi=dpi, png=png), raw=True)
    if static is not None:
        import matplotlib.pyplot as plt

        plt.close(static)
    return path


def save_figure(
    fig, name: str, folder="figures", dpi: int = FIGURE_DPI, show: bool = False
) -> Path:
    """Write a matplotlib figure as ``folder/name.png`` and return the path.

    ``name`` must look like ``fig2a-slerp-sphere`` (``fig``, a number, an optional letter, then
    lower-case words joined by hyphens), so that every file in ``figures/`` has a deterministic,
    readable name. The PNG carries no timestamp, so rewriting it with the same content gives
    the same bytes.

    With ``show=True`` the notebook shows that same picture, resampled to the size of an inline
    figure (:data:`INLINE_DPI`, so that notebooks and the report stay small), and the figure is
    closed: it is drawn once, not a second time by the inline backend (drawing is most of a
    figure's cost).
    """
    path, png = _write_png(fig, name, folder, dpi)
    if show:
        import matplotlib.pyplot as plt
        from IPython.display import Image, display

        # at most the inline size: a file drawn at a lower dpi is shown as it is
        display(Image(data=_resampled(png, min(1.0, INLINE_DPI / dpi)), format="png"))
        plt.close(fig)
    return path


def _write_png(fig, name: str, folder, dpi: int) -> tuple[Path, bytes]:
    """:func:`save_figure`'s file: its path and its bytes."""
    import io

    if not _FIG_NAME.match(name):
        raise ValueError(f"Figure name {name!r} must look like 'fig2a-slerp-sphere'")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.png"
    buf = io.BytesIO()
    import matplotlib as mpl

    with mpl.rc_context(DRAWING):
        fig.savefig(buf, dpi=dpi, format="png", metadata={"Software": None})
    png = buf.getvalue()
    with atomic_file(path, "wb") as f:  # other processes may write the same figure
        f.write(png)
    return path, png


def _resampled(png: bytes, scale: float) -> bytes:
    """A PNG scaled by ``scale`` (at most 1), opaque RGB on white. Area averaging: as sharp as
    a native drawing at the lower resolution here, and it compresses a third better than
    LANCZOS's, which keeps the notebooks and the report small."""
    import io

    from PIL import Image

    if not 0 < scale <= 1:
        raise ValueError(f"Expected a scale in (0, 1] (a smaller picture), got {scale!r}")
    im = Image.open(io.BytesIO(png)).convert("RGBA")
    white = Image.new("RGBA", im.size, (255, 255, 255, 255))
    im = Image.alpha_composite(white, im).convert("RGB")  # a transparent figure on white
    size = tuple(max(1, round(n * scale)) for n in im.size)
    out = io.BytesIO()
    im.resize(size, Image.Resampling.BOX).save(out, format="png")
    return compact_png(out.getvalue())
