"""The interactive rate figure (plotly): angular speed beside angular acceleration of one or
several motions, with their knots and limits."""

from __future__ import annotations

import numpy as np

from ...validation import as_float_array
from .grid import on_grid
from .style import COLOURS, LIMIT_LINE


def _joined_pieces(pieces, name):
    """One line through pieces of a curve: x (N,) and values (N,) or (N, k) (their norm), joined
    with a NaN between pieces, so that a jump between two pieces shows as a gap, not a steep
    line. Returns float32 arrays (x, y)."""
    xs, ys = [], []
    for j, (x, v) in enumerate(pieces):
        x = as_float_array(x, f"{name}[{j}] x")
        v = as_float_array(v, f"{name}[{j}] values")
        if v.ndim == 2:
            v = np.linalg.norm(v, axis=-1)
        if x.ndim != 1 or v.shape != x.shape:
            raise ValueError(
                f"Expected {name}[{j}] as x (N,) and values (N,) or (N, k), got "
                f"{x.shape} and {v.shape}"
            )
        if xs:
            xs.append(np.array([np.nan]))
            ys.append(np.array([np.nan]))
        xs.append(x)
        ys.append(v)
    if not xs:
        return np.zeros(0, np.float32), np.zeros(0, np.float32)
    return (
        on_grid(np.concatenate(xs)).astype(np.float32),
        on_grid(np.concatenate(ys)).astype(np.float32),
    )


def rates_figure(
    speed: dict,
    acceleration: dict,
    *,
    knots=(),
    title: str = "",
    xlabel: str = "u",
    speed_unit: str = "rad per unit of u",
    acceleration_unit: str = "rad per unit of u squared",
    limits=None,
    width: int = 980,
    height: int = 360,
):
    """Interactive 2-D figure, two panels side by side: angular speed and angular acceleration
    of one or several motions against the curve parameter or time (plotly ``scatter``, drawn as
    SVG: no WebGL context).

    Parameters
    ----------
    speed, acceleration : dict of name -> list of (x, values)
        For each motion, its pieces: ``x`` shape (N,), ``values`` (N,) magnitudes or (N, 3)
        vectors (their norm is drawn), for example :meth:`quatplan.Curve.segment_samples`, one
        piece per segment with its one-sided ends. The pieces of a motion are one line with
        gaps, so that a jump at a knot shows as two values.
    knots : sequence of float
        Parameters to mark with dotted vertical lines (one legend entry, "knots").
    title, xlabel, speed_unit, acceleration_unit : str
    limits : (float, float), optional
        ``(omega_max, alpha_max)``, drawn as dashed horizontal lines.
    width, height : int

    Returns
    -------
    plotly.graph_objects.Figure
        Per motion one ``scatter`` line in each panel; then the knot lines and the limits.
        Data are float32.
    """
    from plotly.subplots import make_subplots

    fig = make_subplots(
        rows=1,
        cols=2,
        horizontal_spacing=0.09,
        subplot_titles=("angular speed |\u03c9|", "angular acceleration |\u03b1|"),
    )
    tops = _add_rates(fig, speed, acceleration, xlabel)
    if limits is not None:
        for col, limit in ((1, limits[0]), (2, limits[1])):
            limit = float(limit)
            tops[col - 1] = max(tops[col - 1], limit)
            fig.add_hline(y=limit, line=LIMIT_LINE, row=1, col=col)
    knots = as_float_array(list(knots), "knots") if len(knots) else np.zeros(0)
    if knots.size:
        _add_knot_lines(fig, knots, tops)
    fig.update_xaxes(title_text=xlabel)
    fig.update_yaxes(title_text=f"|\u03c9| ({speed_unit})", rangemode="tozero", row=1, col=1)
    fig.update_yaxes(title_text=f"|\u03b1| ({acceleration_unit})", rangemode="tozero", row=1, col=2)
    fig.update_layout(
        title={"text": title},
        width=width,
        height=height,
        margin={"l": 60, "r": 20, "t": 60, "b": 50},
        legend={"orientation": "h", "y": -0.2},
    )
    return fig


def _add_rates(fig, speed: dict, acceleration: dict, xlabel: str) -> list[float]:
    """Each motion's speed (left) and acceleration (right) as a line; returns the largest value
    of each panel (0 for none)."""
    import plotly.graph_objects as go

    tops = [0.0, 0.0]
    for col, series, label in ((1, speed, "speed"), (2, acceleration, "acceleration")):
        for j, (name, pieces) in enumerate(series.items()):
            x, y = _joined_pieces(pieces, f"{label}[{name!r}]")
            if y.size and np.isfinite(y).any():
                tops[col - 1] = max(tops[col - 1], float(np.nanmax(y)))
            fig.add_trace(
                go.Scatter(
                    x=x,
                    y=y,
                    mode="lines",
                    name=name,
                    legendgroup=name,
                    showlegend=col == 1,
                    line={"width": 1.8, "color": COLOURS[j % len(COLOURS)]},
                    hovertemplate=f"{name}: %{{y:.4g}} at {xlabel} = %{{x:.4g}}<extra></extra>",
                ),
                row=1,
                col=col,
            )
    return tops


def _add_knot_lines(fig, knots: np.ndarray, tops) -> None:
    """The knots as dotted vertical lines from 0 to just above each panel's top: one trace a
    panel, one legend entry."""
    import plotly.graph_objects as go

    for col in (1, 2):
        top = 1.05 * tops[col - 1] if tops[col - 1] > 0 else 1.0
        xs = np.repeat(on_grid(knots), 3).astype(np.float32)
        xs[2::3] = np.nan
        ys = np.tile(np.array([0.0, top, np.nan], np.float32), knots.size)
        fig.add_trace(
            go.Scatter(
                x=xs,
                y=ys,
                mode="lines",
                name="knots",
                legendgroup="knots",
                showlegend=col == 1,
                hoverinfo="skip",
                line={"width": 1, "dash": "dot", "color": "#888888"},
            ),
            row=1,
            col=col,
        )
