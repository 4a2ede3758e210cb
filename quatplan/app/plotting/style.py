"""The report's look: its colours, resolutions and the matplotlib settings its figures are
drawn under."""

from __future__ import annotations

import functools

#: Colours of the report, one per curve, in order (colour-blind safe, Okabe-Ito).
COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")
#: A limit in an interactive figure: a dashed grey horizontal line (plotly ``line``).
LIMIT_LINE = {"dash": "dash", "color": "#888888", "width": 1}

#: Resolution of the matplotlib figures shown in the notebooks (inline, and ``save_figure(...,
#: show=True)``): 80 dpi keeps every label legible and the committed notebooks and the report
#: small (the PNGs written to figures/ by save_figure keep their own, higher dpi).
INLINE_DPI = 80
#: Resolution of the PNG files that :func:`~quatplan.app.plotting.save_figure` writes to
#: figures/.
FIGURE_DPI = 120

#: matplotlib settings under which the report's figures are built and drawn. Path
#: simplification is off: it drops points of a dense line that are within 1/9 px of the line
#: through their neighbours, and which points those are can change with the last bits of one
#: value, redrawing a stretch of the line (another CPU gave 18 px of changed pixels).
DRAWING = {"path.simplify": False}


def exactly(function):
    """Run a figure-building function under :data:`DRAWING` (a decorator)."""

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        import matplotlib as mpl

        with mpl.rc_context(DRAWING):
            return function(*args, **kwargs)

    return wrapper


def use_report_style() -> None:
    """The notebooks' matplotlib settings: inline figures at :data:`INLINE_DPI`."""
    import matplotlib as mpl

    mpl.rcParams["figure.dpi"] = INLINE_DPI
    mpl.rcParams.update(DRAWING)


def legend_outside(ax, handles=None, labels=None):
    """The legend to the right of ``ax``, outside it: it never hides a curve, and placing it
    costs nothing (``loc="best"`` searches for a place, a quarter of a figure's drawing)."""
    kw = {"fontsize": 8, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0}
    return ax.legend(**kw) if handles is None else ax.legend(handles, labels, **kw)
