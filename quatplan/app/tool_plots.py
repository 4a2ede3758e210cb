"""Figures of a tool path and its timed motion: the TCP's path in 3-D with its keys, the linear
and angular rates against time, and which limit binds where (notebook 11, the check page).

They only draw what :class:`quatplan.ToolPath` and :class:`quatplan.Motion` compute; values are
put on :func:`quatplan.app.plotting.on_grid` first, so the pictures are the same on any CPU.
"""

from __future__ import annotations

import numpy as np

from ..tool_timing import bound_intervals
from .plotting import COLOURS, exactly, on_grid, settle_limits

#: The colour of each limit, the same in every figure.
LIMIT_COLOURS = {
    "angular velocity": COLOURS[0],
    "angular acceleration": COLOURS[2],
    "linear velocity": COLOURS[1],
    "linear acceleration": COLOURS[3],
}


def tcp_samples(path, per_segment: int = 60) -> np.ndarray:
    """The TCP's path sampled evenly in each segment's parameter: (N, 3), keys included."""
    h = np.linspace(0.0, 1.0, per_segment + 1)
    nseg = path.n_keys - 1
    i = np.repeat(np.arange(nseg), len(h))
    return path.on_segments(i, np.tile(h, nseg), 0)


def tcp_path_figure(paths: dict, keys, title: str = "", unit: str = "mm"):
    """Interactive plotly figure of TCP paths in 3-D, with the key positions marked K0, K1, ...

    Parameters
    ----------
    paths : dict of name -> ndarray (N, 3)
        Sampled paths (:func:`tcp_samples`).
    keys : array-like, shape (n, 3)
    title : str
    unit : str
        The positions' length unit, for the axis titles.

    Returns
    -------
    plotly.graph_objects.Figure
        Equal scales on the three axes (``aspectmode="data"``).
    """
    import plotly.graph_objects as go

    fig = go.Figure()
    for j, (name, p) in enumerate(paths.items()):
        p = on_grid(np.asarray(p, float)).astype(np.float32)
        fig.add_trace(
            go.Scatter3d(
                x=p[:, 0],
                y=p[:, 1],
                z=p[:, 2],
                mode="lines",
                name=name,
                line={"width": 6, "color": COLOURS[j % len(COLOURS)]},
            )
        )
    k = on_grid(np.asarray(keys, float)).astype(np.float32)
    fig.add_trace(
        go.Scatter3d(
            x=k[:, 0],
            y=k[:, 1],
            z=k[:, 2],
            mode="markers+text",
            text=[f"K{j}" for j in range(len(k))],
            textposition="top center",
            name="keys",
            marker={"size": 4, "color": "#000000"},
        )
    )
    axes = {f"{c}axis": {"title": {"text": f"{c.upper()} ({unit})"}} for c in "xyz"}
    fig.update_layout(
        title={"text": title},
        scene={"aspectmode": "data", **axes},
        width=700,
        height=520,
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
        legend={"x": 0.02, "y": 0.95},
    )
    return fig


@exactly
def tcp_path_axes(paths: dict, keys, title: str = "", unit: str = "mm"):
    """The static rendering of :func:`tcp_path_figure`: the paths seen from above (X, Y, at
    equal scales) and from the side (X, Z), with the keys marked."""
    import matplotlib.pyplot as plt

    k = on_grid(np.asarray(keys, float))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, (a, b) in zip(axes, ((0, 1), (0, 2)), strict=True):
        for j, (name, p) in enumerate(paths.items()):
            p = on_grid(np.asarray(p, float))
            ax.plot(p[:, a], p[:, b], color=COLOURS[j % len(COLOURS)], lw=1.6, label=name)
        ax.plot(k[:, a], k[:, b], "o", color="#000000", ms=3.5)
        for j, point in enumerate(k):
            ax.annotate(
                f"K{j}", (point[a], point[b]), textcoords="offset points", xytext=(4, 4), fontsize=8
            )
        ax.set_xlabel(f"{'XYZ'[a]} ({unit})")
        ax.set_ylabel(f"{'XYZ'[b]} ({unit})")
        ax.grid(alpha=0.3)
        settle_limits(ax)
    axes[0].set_aspect("equal", adjustable="box")
    axes[0].set_title("from above", fontsize=9, loc="left")
    axes[1].set_title("from the side", fontsize=9, loc="left")
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


@exactly
def limits_figure(motion, title: str, per_interval: int = 8, knots_at=None):
    """Which limit binds where: the motion's linear and angular velocity (top) and
    acceleration (bottom) as fractions of their limits against time, with a band under each
    panel marking where each limit binds.

    Parameters
    ----------
    motion : quatplan.Motion
        A timed motion (of a tool path: four limits; of a curve: two).
    title : str
    per_interval : int
        Samples per grid interval (both one-sided values at every grid point).
    knots_at : array-like, optional
        Times at which the motion passes the keys, drawn as thin vertical lines.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    t, ratios = motion.sampled_ratios(per_interval)
    t = on_grid(t)
    spans = bound_intervals(t, ratios)
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.2), sharex=True)
    for ax, kind in zip(axes, ("velocity", "acceleration"), strict=True):
        names = [n for n in ratios if n.endswith(kind)]
        for j, name in enumerate(names):
            colour = LIMIT_COLOURS[name]
            ax.plot(t, on_grid(ratios[name]), color=colour, lw=1.4, label=name)
            for a, b in spans[name]:  # a band below the curves where the limit binds
                ax.axvspan(a, b, ymin=0.02 + 0.05 * j, ymax=0.06 + 0.05 * j, color=colour, lw=0)
        ax.axhline(1.0, color="#888888", ls="--", lw=0.9)
        for k in () if knots_at is None else on_grid(knots_at):
            ax.axvline(k, color="#bbbbbb", lw=0.6, zorder=0)
        ax.set_ylabel(f"{kind} / its limit")
        ax.set_ylim(0.0, 1.12)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    axes[-1].set_xlabel("t (s)")
    settle_limits(axes[-1])
    axes[-1].set_ylim(0.0, 1.12)
    fig.suptitle(
        f"{title}: each rate over its limit (1: the limit binds; bands: where)", fontsize=10
    )
    fig.tight_layout()
    return fig


def limit_ratios_figure(
    motions: dict, title: str = "", samples: int = 1201, width: int = 980, row_height: int = 150
):
    """Interactive small multiples of timed motions, one row per method: each rate over its
    limit against time, velocities (left) and accelerations (right), 1 dashed (the limit
    binds there); the interactive counterpart of :func:`limits_figure`.

    Parameters
    ----------
    motions : dict of name -> quatplan.Motion
    title : str
    samples : int
        About this many samples per motion (at least 2 per grid interval).
    width, row_height : int

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    n = len(motions)
    titles = []
    for name, motion in motions.items():
        titles += [
            f"{name}: {motion.duration:.3f} s, velocities over their limits",
            "accelerations over their limits",
        ]
    fig = make_subplots(
        rows=max(n, 1),
        cols=2,
        shared_xaxes="all",
        vertical_spacing=0.5 / (n + 1),
        horizontal_spacing=0.08,
        subplot_titles=titles,
    )
    shown = set()
    for j, (name, motion) in enumerate(motions.items()):
        per = max(1, int(samples) // max(1, len(motion.grid) - 1))
        t, ratios = motion.sampled_ratios(per)
        t = on_grid(t).astype(np.float32)
        for limit, r in ratios.items():
            col = 1 if limit.endswith("velocity") else 2
            fig.add_trace(
                go.Scatter(
                    x=t,
                    y=on_grid(r).astype(np.float32),
                    mode="lines",
                    name=limit,
                    legendgroup=limit,
                    showlegend=limit not in shown,
                    line={"width": 1.5, "color": LIMIT_COLOURS[limit]},
                    hovertemplate=f"{name}, {limit}: %{{y:.4f}} of its limit at t = %{{x:.4g}} s"
                    "<extra></extra>",
                ),
                row=j + 1,
                col=col,
            )
            shown.add(limit)
        for col in (1, 2):
            fig.add_hline(
                y=1.0, line={"dash": "dash", "color": "#888888", "width": 1}, row=j + 1, col=col
            )
    fig.update_yaxes(range=[0.0, 1.12])
    fig.update_xaxes(title_text="t (s)", row=max(n, 1))
    for ann in fig.layout.annotations:
        ann.font = {"size": 11}
    fig.update_layout(
        title=title,
        width=width,
        height=80 + row_height * max(n, 1),
        margin={"l": 50, "r": 20, "t": 70, "b": 40},
        template="plotly_white",
    )
    return fig
