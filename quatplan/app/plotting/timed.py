"""The timing figures: small multiples of timed motions, one row per method, its angular speed
and acceleration against time with the limits dashed (static and interactive)."""

from __future__ import annotations

import numpy as np

from ...validation import angle_unit_scale
from .grid import on_grid, settle_limits
from .style import COLOURS, LIMIT_LINE, exactly


def _timed_rows(timings: dict, samples: int):
    """What each row of :func:`motion_figure` and :func:`timed_rates_figure` draws: per
    method ``(name, timed, t, |w|, |a|, title)``, the motion sampled interval by interval with
    both one-sided values at every grid point (a jump of the acceleration is drawn as it is,
    not as whichever side a sample happened to fall on), about ``samples`` points and at least
    2 per grid interval; the title names the duration, and an earlier row whose motion is the
    same (the same path: ``squad_timed``'s and ``squad``'s through evenly timed keys)."""
    if not timings:
        raise ValueError("Expected at least one timed motion in timings")
    seen, rows = [], []
    for name, x in timings.items():
        per = max(1, int(samples) // max(1, len(x.motion.grid) - 1))
        t, w, a = x.motion.sampled(per)
        same = next(
            (
                m
                for m, y in seen
                if abs(y.duration - x.duration) <= 1e-9 * x.duration
                and abs(y.path_length - x.path_length) <= 1e-9 * x.path_length
            ),
            None,
        )
        seen.append((name, x))
        label = f"{name}: {x.duration:.3f} s" + (f" (the same path as {same})" if same else "")
        rows.append(
            (
                name,
                x,
                on_grid(t),
                on_grid(np.linalg.norm(w, axis=1)),
                on_grid(np.linalg.norm(a, axis=1)),
                label,
            )
        )
    return rows


@exactly
def motion_figure(timings: dict, title: str, samples: int = 1201):
    """Small multiples of timed motions: one row per method, its angular speed (left) and
    acceleration (right) against time, with the limits dashed. The rows share their time axis
    (so the durations compare at a glance) and each column its value axis; a time-optimal
    motion rides its limits, so on one panel the methods would lie on one another. A motion
    the same as an earlier row's (the same path: ``squad_timed``'s and ``squad``'s through
    evenly timed keys) says so in its title.

    Parameters
    ----------
    timings : dict
        As :func:`quatplan.metrics.compare_timings` returns (method -> TimedPath).
    title : str
    samples : int
        About this many samples per motion (at least 2 per grid interval of its timing).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    rows = _timed_rows(timings, samples)
    n = len(rows)
    fig, axes = plt.subplots(
        n, 2, figsize=(11, 0.9 + 1.25 * n), sharex=True, sharey="col", squeeze=False
    )
    for j, (_, x, t, w, a, label) in enumerate(rows):
        colour = COLOURS[j % len(COLOURS)]
        axes[j, 0].plot(t, w, color=colour, lw=1.5)
        axes[j, 1].plot(t, a, color=colour, lw=1.2)
        axes[j, 0].set_title(label, loc="left", fontsize=9, color=colour)
        for ax, limit in ((axes[j, 0], x.omega_max), (axes[j, 1], x.alpha_max)):
            if np.isfinite(limit):
                ax.axhline(limit, color="#888888", ls="--", lw=0.9)
            ax.grid(alpha=0.3)
    # the columns' quantities, over the first row (right of its method's title)
    axes[0, 0].set_title(r"$|\omega|$ (rad/s)", fontsize=9, loc="right")
    axes[0, 1].set_title(r"$|\alpha|$ (rad/s$^2$)", fontsize=9, loc="right")
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    from matplotlib.transforms import Bbox

    for col in axes.T:  # the shared limits, from every row's data
        settle_limits(col[0], data=Bbox.union([ax.dataLim for ax in col]))
    fig.suptitle(
        f"{title}: angular speed and acceleration, one method a row (limits dashed)", fontsize=10
    )
    fig.tight_layout()
    return fig


def timed_rates_figure(
    timings: dict,
    *,
    title: str = "",
    samples: int = 1201,
    width: int = 980,
    row_height: int = 150,
    angle_unit: str = "rad",
):
    """Interactive small multiples of timed motions: one row per method, its angular speed
    (left) and acceleration (right) against time, the limits dashed, the rows sharing their
    time axis (the interactive counterpart of :func:`motion_figure`: on one panel the motions,
    which ride their limits, would lie on one another).

    Parameters
    ----------
    timings : dict
        As :func:`quatplan.metrics.compare_timings` returns (method -> TimedPath).
    title : str
    samples : int
        About this many samples per motion (as :func:`motion_figure`).
    width, row_height : int
    angle_unit : {"rad", "deg"}
        The rates and limits drawn in rad/s or deg/s (and per s squared).

    Returns
    -------
    plotly.graph_objects.Figure
        Per method two ``scatter`` lines (float32 data), in rows of their own.
    """
    from plotly.subplots import make_subplots

    f = angle_unit_scale(angle_unit)
    rows = _timed_rows(timings, samples)
    n = len(rows)
    titles = []
    for *_, label in rows:
        titles += [f"{label}, |\u03c9| ({angle_unit}/s)", f"|\u03b1| ({angle_unit}/s\u00b2)"]
    fig = make_subplots(
        rows=n,
        cols=2,
        shared_xaxes="all",
        vertical_spacing=0.5 / (n + 1),
        horizontal_spacing=0.08,
        subplot_titles=titles,
    )
    _add_rows(fig, rows, f)
    # every row of a column on one value axis, from 0 to above its limit and its peaks
    for col, limit in ((1, "omega_max"), (2, "alpha_max")):
        ys = [np.nanmax(d.y) for d in fig.data[col - 1 :: 2] if len(d.y)]
        limits = [f * v for v in (getattr(x, limit) for x in timings.values()) if np.isfinite(v)]
        top = 1.08 * max(ys + limits + [1e-300])
        fig.update_yaxes(range=[0.0, float(f"{top:.3g}")], col=col)
    fig.update_xaxes(title_text="t (s)", row=n)
    for ann in fig.layout.annotations:
        ann.font = {"size": 11}
    fig.update_layout(
        title=title,
        width=width,
        height=80 + row_height * n,
        margin={"l": 50, "r": 20, "t": 70, "b": 40},
        template="plotly_white",
    )
    return fig


def _add_rows(fig, rows, f: float) -> None:
    """Each row's speed and acceleration (in the unit of scale ``f``) as lines, and its finite
    limits as dashed lines."""
    import plotly.graph_objects as go

    for j, (name, x, t, w, a, _) in enumerate(rows):
        colour = COLOURS[j % len(COLOURS)]
        for col, y, limit in ((1, f * w, f * x.omega_max), (2, f * a, f * x.alpha_max)):
            fig.add_trace(
                go.Scatter(
                    x=t.astype(np.float32),
                    y=y.astype(np.float32),
                    mode="lines",
                    name=name,
                    legendgroup=name,
                    showlegend=False,
                    line={"width": 1.6, "color": colour},
                    hovertemplate=f"{name}: %{{y:.4g}} at t = %{{x:.4g}} s<extra></extra>",
                ),
                row=j + 1,
                col=col,
            )
            if np.isfinite(limit):
                fig.add_hline(y=float(limit), line=LIMIT_LINE, row=j + 1, col=col)
