"""The static rate figures (matplotlib): angular velocity against the curve parameter, the
magnitudes of several methods on one axes, and speed beside acceleration."""

from __future__ import annotations

import numpy as np

from ...validation import as_float_array
from .coinciding import COINCIDING_DASH, coinciding, coinciding_label
from .grid import on_grid, settle_limits
from .style import COLOURS, exactly, legend_outside


@exactly
def angular_velocity_axes(
    u,
    omega=None,
    title: str = "",
    knots=None,
    ax=None,
    ylabel: str = r"$\omega$ (rad per unit of $u$)",
):
    """Static plot of angular-velocity components and magnitude against the curve parameter.

    Parameters
    ----------
    u : array-like, shape (N,), or list of (u, omega) pairs
        One curve, or one pair per segment (as :func:`quatplan.angular_velocity_segments`
        returns), drawn as separate lines so that jumps at knots show.
    omega : array-like, shape (N, 3)
        With a single ``u``.
    knots : sequence of float, optional
        Parameters of the interior knots, drawn as dotted vertical lines.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (the caller lays out its figure); default a new figure, laid out.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    segments = list(u) if omega is None else [(u, omega)]
    checked = []
    for j, (uj, wj) in enumerate(segments):
        uj = as_float_array(uj, f"u[{j}]" if omega is None else "u")
        wj = as_float_array(wj, f"omega[{j}]" if omega is None else "omega", last=3)
        if uj.ndim != 1 or wj.shape != uj.shape + (3,):
            raise ValueError(f"Expected u (N,) and omega (N, 3), got {uj.shape} and {wj.shape}")
        checked.append((uj, wj))
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
    else:
        fig = ax.figure
    for s, (uj, wj) in enumerate(checked):
        uj = on_grid(uj)
        for j, comp in enumerate("xyz"):
            ax.plot(
                uj,
                on_grid(wj[:, j]),
                color=COLOURS[j],
                lw=1.6,
                label=rf"$\omega_{comp}$" if s == 0 else None,
            )
        ax.plot(
            uj,
            on_grid(np.linalg.norm(wj, axis=1)),
            color="k",
            lw=2,
            ls="--",
            label=r"$|\omega|$" if s == 0 else None,
        )
    for k in knots or ():
        ax.axvline(k, color="#888888", ls=":", lw=1)
    ax.set_xlabel(r"$u$ (one unit per segment)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    settle_limits(ax)
    legend_outside(ax)
    if own:
        fig.tight_layout()
    return fig


@exactly
def magnitude_axes(
    series: dict,
    title: str = "",
    knots=None,
    ax=None,
    ylabel: str = r"$|\omega|$ (rad per unit of $u$)",
    xlabel: str = r"$u$",
    legend: bool = True,
):
    """Magnitudes of several methods' vector curves on one axes.

    Parameters
    ----------
    series : dict of name -> list of (u, values)
        As :func:`quatplan.angular_velocity_segments` returns; each segment is drawn separately
        so that jumps show.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (the caller lays out its figure); default a new figure, laid out.
    legend : bool
        A legend right of the axes (:func:`speed_acceleration_figure` draws one for its two
        panels).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
    else:
        fig = ax.figure
    drawn = {}
    for name, segments in series.items():
        pieces = []
        for u, v in segments:
            u = as_float_array(u, f"series[{name!r}] u")
            v = as_float_array(v, f"series[{name!r}] values", last=3)
            pieces.append((on_grid(u), on_grid(np.linalg.norm(v, axis=1))))
        drawn[name] = pieces
    found = coinciding(drawn)
    ax.coinciding = found  # read by speed_acceleration_figure for its shared legend
    stacked = {}
    for name, (base, _) in found.items():
        stacked.setdefault(base, []).append(name)
    for j, (name, pieces) in enumerate(drawn.items()):
        style = {}
        if name in found:  # drawn dashed over the curve it lies on, so that both show
            group = stacked[found[name][0]]
            dash = COINCIDING_DASH
            style = {"linestyle": (dash * (group.index(name) + 1), (dash, dash * len(group)))}
        for s, (u, m) in enumerate(pieces):
            ax.plot(
                u,
                m,
                color=COLOURS[j % len(COLOURS)],
                lw=1.8,
                label=coinciding_label(name, found.get(name)) if s == 0 else None,
                **style,
            )
    for k in knots or ():
        ax.axvline(k, color="#888888", ls=":", lw=1)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    settle_limits(ax)
    if legend:
        legend_outside(ax)
    if own:
        fig.tight_layout()
    return fig


@exactly
def speed_acceleration_figure(rates: dict, title: str, knots=(), unit: str = "u"):
    """Two panels side by side: angular speed and angular acceleration of several methods.

    Parameters
    ----------
    rates : dict
        As :func:`quatplan.smoothness.sample_rates` returns.
    title : str
    knots : sequence of float
        Interior knots, drawn as dotted lines.
    unit : {"u", "t"}
        The curve parameter: ``"u"`` (one unit per segment) or ``"t"`` (seconds).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    per = {"u": ("rad per unit of $u$", r"$u$"), "t": ("rad/s", "t (s)")}
    if unit not in per:
        raise ValueError(f"Expected unit to be 'u' or 't', got {unit!r}")
    rate_unit, xlabel = per[unit]
    acc_unit = "rad per unit of $u$ squared" if unit == "u" else "rad/s$^2$"
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
    for ax, key, quantity, ylabel in (
        (ax1, "omega", "angular speed", rf"$|\omega|$ ({rate_unit})"),
        (ax2, "alpha", "angular acceleration", rf"$|\alpha|$ ({acc_unit})"),
    ):
        magnitude_axes(
            rates[key],
            f"{title}: {quantity}",
            list(knots),
            ax=ax,
            ylabel=ylabel,
            xlabel=xlabel,
            legend=False,
        )
    # one legend for both panels, saying where a curve lies on another (drawn dashed over it)
    from matplotlib.lines import Line2D

    handles, labels = [], []
    for j, name in enumerate(rates["omega"]):
        speed, acc = ax1.coinciding.get(name), ax2.coinciding.get(name)
        if speed == acc:
            label = coinciding_label(name, speed)
        else:
            label = name + "".join(
                coinciding_label("", f, w)[1:]
                for f, w in ((speed, "|\u03c9|"), (acc, "|\u03b1|"))
                if f
            )
        handles.append(Line2D([], [], color=COLOURS[j % len(COLOURS)], lw=1.8))
        labels.append(label)
    legend_outside(ax2, handles, labels)
    fig.tight_layout()
    return fig
