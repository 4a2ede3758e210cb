"""Plotting helpers for the report: curves on the unit sphere and angular-velocity plots.

Interactive figures use plotly, static ones matplotlib; :func:`show_figure` shows one of each
as a single notebook output (plotly's JSON for JupyterLab, a PNG for GitHub and nbviewer). The
maths lives elsewhere in quatplan; these functions only draw arrays they are given.
:func:`save_figure` writes every static figure of the report, under a deterministic name.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..validation import as_float_array
from ._files import atomic_file
from .sameness import GRID_BITS, PLOTLY_MIME

#: Colours of the report, one per curve, in order (colour-blind safe, Okabe-Ito).
COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")

_FIG_NAME = re.compile(r"^fig[0-9]+[a-z]?(-[a-z0-9]+)+$")
#: Resolution of the matplotlib figures shown in the notebooks (inline, and ``save_figure(...,
#: show=True)``): 80 dpi keeps every label legible and the committed notebooks and the report
#: small (the PNGs written to figures/ by save_figure keep their own, higher dpi).
INLINE_DPI = 80
#: Resolution of the PNG files that :func:`save_figure` writes to figures/.
FIGURE_DPI = 120


def on_grid(values) -> np.ndarray:
    """Values as they are drawn: rounded to a grid of ``2**-GRID_BITS`` (about 1e-6) of their
    scale, so that the last bits of a computation do not reach a picture.

    numpy computes sines, exponentials and the like with the widest SIMD the CPU has, and the
    last bits differ between CPUs (AVX-512 against AVX2, say). Drawn as they are, those bits
    can move an axis limit and with it a snapped line by a pixel, or store a mathematically
    zero coordinate as 1e-16 in one run and 0 in another. On the grid, values that agree to
    about 1e-10 of their scale are the same numbers: the axis limits, the plotly JSON and
    nearly every pixel come out the same on any CPU (what is left, the report compares within
    a tolerance: :mod:`quatplan.app.sameness`). The grid is 1e-6 of the scale, far below a pixel.

    The scale is the power of two at or above 1.37 times the largest magnitude (exact:
    ``np.frexp``; the factor keeps round values such as 1 and 0.5 away from a change of
    scale). Non-finite values (NaN gaps between pieces) stay as they are.

    Parameters
    ----------
    values : array-like

    Returns
    -------
    ndarray, float64, the shape of ``values``; exactly representable in float32.
    """
    a = np.array(values, dtype=float)
    finite = np.isfinite(a)
    if not finite.any():
        return a
    top = float(np.abs(a[finite]).max())
    if top == 0.0:
        return a
    _, exponent = np.frexp(1.37 * top)  # 1.37 * top < 2**exponent, exactly
    step = np.ldexp(1.0, int(exponent) - GRID_BITS)
    a[finite] = np.round(a[finite] / step) * step + 0.0  # + 0.0: no -0 (its bytes differ)
    return a


def settle_limits(ax, margin: float = 0.05, data=None) -> None:
    """Fix the axis limits of a 2-D ``ax`` to round numbers just outside its data (or
    ``data``, a matplotlib ``Bbox``: the union of the data of axes that share their limits).

    matplotlib's autoscaling puts the limits at the data's extremes plus a margin, to the last
    bit, and the axes' lines and ticks are snapped to pixels from them: a last-bit change of
    the largest value (another CPU) can move a line by a pixel. Here each limit is rounded
    outward to a step of about 1% of the span (1, 2 or 5 times a power of ten), so the limits,
    and everything snapped to them, are the same unless the data move by about that much.
    """
    lim = ax.dataLim if data is None else data
    for (lo, hi), setter in (((lim.x0, lim.x1), ax.set_xlim), ((lim.y0, lim.y1), ax.set_ylim)):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            continue
        span = hi - lo
        if span <= 0:
            span = max(abs(hi), 1.0)
        pad = margin * span
        step = 10.0 ** np.floor(np.log10(span / 100.0))
        step *= next(m for m in (1.0, 2.0, 5.0, 10.0) if span / (step * m) <= 200.0)
        low = np.floor((lo - pad) / step) * step
        high = np.ceil((hi + pad) / step) * step
        setter(float(low) + 0.0, float(high) + 0.0)


#: matplotlib settings under which the report's figures are built and drawn. Path
#: simplification is off: it drops points of a dense line that are within 1/9 px of the line
#: through their neighbours, and which points those are can change with the last bits of one
#: value, redrawing a stretch of the line (another CPU gave 18 px of changed pixels).
DRAWING = {"path.simplify": False}


def _exactly(function):
    """Run a figure-building function under :data:`DRAWING`."""
    import functools

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        import matplotlib as mpl

        with mpl.rc_context(DRAWING):
            return function(*args, **kwargs)

    return wrapper


def _points(p, name):
    arr = as_float_array(p, name, last=3)
    if arr.ndim != 2:
        raise ValueError(f"Expected {name} with shape (N, 3), got shape {arr.shape}")
    return arr


def sphere_mesh(n: int = 41):
    """Longitude-latitude mesh of the unit sphere: arrays x, y, z of shape (n, 2n - 1)."""
    lat = np.linspace(-np.pi / 2, np.pi / 2, n)
    lon = np.linspace(-np.pi, np.pi, 2 * n - 1)
    lon, lat = np.meshgrid(lon, lat)
    return np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)


def viewpoint(points) -> np.ndarray:
    """A unit direction to look at a set of points on the sphere from: their mean direction, or,
    where the points balance out (their mean is at the origin, e.g. two opposite points), the
    first point that is not the origin, or the X axis.

    Parameters
    ----------
    points : array-like, shape (N, 3)

    Returns
    -------
    ndarray, shape (3,)
    """
    p = _points(np.atleast_2d(as_float_array(points, "points")), "points")
    mean = p.mean(axis=0)
    scale = max(float(np.abs(p).max()), 1e-300)
    if np.linalg.norm(mean) > 1e-6 * scale:
        return mean / np.linalg.norm(mean)
    for row in p:
        if np.linalg.norm(row) > 1e-6 * scale:
            return row / np.linalg.norm(row)
    return np.array([1.0, 0.0, 0.0])


def camera_eye_towards(point, distance: float = 1.9, lift: float = 0.35) -> dict:
    """A plotly camera ``eye`` looking at the sphere from outside, towards ``point``."""
    p = as_float_array(point, "point", last=3)
    n = np.linalg.norm(p)
    if n == 0:
        raise ValueError("point must not be the origin")
    e = on_grid(distance * p / n + np.array([0.0, 0.0, lift]))
    return {"x": float(e[0]), "y": float(e[1]), "z": float(e[2])}


def view_towards(point):
    """matplotlib ``(elev, azim)`` in degrees that look at the sphere from the side of ``point``."""
    p = as_float_array(point, "point", last=3)
    n = np.linalg.norm(p)
    if n == 0:
        raise ValueError("point must not be the origin")
    x, y, z = p / n
    elev, azim = on_grid([np.degrees(np.arcsin(z)), np.degrees(np.arctan2(y, x))])
    return float(elev), float(azim)


def sphere_figure(
    curves: dict,
    points: dict | None = None,
    title: str = "",
    camera_eye: dict | None = None,
    sphere_opacity: float = 0.15,
    mesh: int = 25,
):
    """Interactive plotly figure: curves and labelled points on a translucent unit sphere.

    Parameters
    ----------
    curves : dict of name -> array, shape (N, 3)
        Curves on the sphere (for example Hopf images of interpolated quaternions).
    points : dict of label -> array, shape (3,), optional
        Marked, labelled points (key poses Q1.., the joint K).
    title : str
    camera_eye : dict, optional
        plotly ``scene.camera.eye``; see :func:`camera_eye_towards`.
    sphere_opacity : float
    mesh : int
        Latitude lines of the sphere's mesh (see :func:`sphere_mesh`); 25 (7.5 degree steps)
        looks round.

    Returns
    -------
    plotly.graph_objects.Figure
        One ``surface`` trace (the sphere), one ``scatter3d`` line per curve and one
        ``scatter3d`` marker trace for the points. Coordinates are on the grid of
        :func:`on_grid` (2e-6 here) and stored as float32 (4 bytes each in the figure's JSON):
        far below what the eye sees, and the same on any CPU.
    """
    import plotly.graph_objects as go

    x, y, z = (on_grid(a).astype(np.float32) for a in sphere_mesh(mesh))
    fig = go.Figure()
    fig.add_trace(
        go.Surface(
            x=x,
            y=y,
            z=z,
            opacity=sphere_opacity,
            showscale=False,
            colorscale=[[0, "#bbbbbb"], [1, "#bbbbbb"]],
            hoverinfo="skip",
            name="unit sphere",
        )
    )
    for j, (name, p) in enumerate(curves.items()):
        p = on_grid(_points(p, f"curves[{name!r}]")).astype(np.float32)
        colour = COLOURS[j % len(COLOURS)]
        if p.size and np.ptp(p, axis=0).max() < POINT_EXTENT:  # it stays at one point
            fig.add_trace(
                go.Scatter3d(
                    x=p[:1, 0],
                    y=p[:1, 1],
                    z=p[:1, 2],
                    mode="markers",
                    name=f"{name} (stays at one point)",
                    marker={"size": 7, "color": colour},
                )
            )
            continue
        fig.add_trace(
            go.Scatter3d(
                x=p[:, 0],
                y=p[:, 1],
                z=p[:, 2],
                mode="lines",
                name=name,
                line={"width": 6, "color": colour},
            )
        )
    if points:
        labels = list(points)
        pts = _points(np.array([points[k] for k in labels], dtype=float), "points")
        pts = on_grid(pts).astype(np.float32)
        fig.add_trace(
            go.Scatter3d(
                x=pts[:, 0],
                y=pts[:, 1],
                z=pts[:, 2],
                mode="markers+text",
                text=labels,
                textposition="top center",
                name="key points",
                marker={"size": 5, "color": "#000000"},
            )
        )
    scene = {
        "aspectmode": "cube",
        "xaxis": {"range": [-1.1, 1.1], "title": {"text": "X"}},
        "yaxis": {"range": [-1.1, 1.1], "title": {"text": "Y"}},
        "zaxis": {"range": [-1.1, 1.1], "title": {"text": "Z"}},
    }
    if camera_eye is not None:
        scene["camera"] = {"eye": camera_eye}
    fig.update_layout(
        title={"text": title},
        scene=scene,
        width=700,
        height=600,
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
        legend={"x": 0.02, "y": 0.95},
    )
    return fig


#: A curve whose extent is below this fraction of the plotted half-width stays at one point:
#: drawn as a marker.
POINT_EXTENT = 1e-3


def _in_box(p, center, half_width):
    """Points ``p`` (N, 3) with those outside the plotted box set to NaN, so that a line drawn
    through them stops at the box (matplotlib's 3-D axes do not clip)."""
    p = np.array(p, dtype=float)
    outside = (np.abs(p - center) > half_width * (1 + 1e-9)).any(axis=-1)
    p[outside] = np.nan
    return p


@_exactly
def sphere_axes(
    curves: dict,
    points: dict | None = None,
    title: str = "",
    elev: float = 25,
    azim: float = 30,
    center=None,
    half_width: float = 1.0,
    ax=None,
):
    """Static matplotlib version of :func:`sphere_figure` (wireframe sphere, curves, points).

    Parameters
    ----------
    curves, points, title
        As in :func:`sphere_figure`.
    elev, azim : float
        View angles in degrees (see :func:`view_towards`).
    center : array-like, shape (3,), optional
        Centre of the plotted box (default the origin): with ``half_width < 1`` a close-up.
    half_width : float
        Half the side of the plotted box.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    c = np.zeros(3) if center is None else as_float_array(center, "center", last=3)
    if not half_width > 0:
        raise ValueError(f"Expected half_width > 0, got {half_width!r}")
    if ax is None:
        fig = plt.figure(figsize=(5.5, 5.5))
        ax = fig.add_subplot(projection="3d")
    else:
        fig = ax.figure
    mesh = sphere_mesh(25 if half_width >= 0.5 else 61)
    lines = [np.stack([m[r] for m in mesh], axis=-1) for r in range(0, mesh[0].shape[0], 2)]
    lines += [np.stack([m[:, k] for m in mesh], axis=-1) for k in range(0, mesh[0].shape[1], 2)]
    wire = _in_box(
        np.concatenate([np.vstack([w, np.full((1, 3), np.nan)]) for w in lines]), c, half_width
    )
    ax.plot(wire[:, 0], wire[:, 1], wire[:, 2], color="#cccccc", lw=0.4)
    for j, (name, p) in enumerate(curves.items()):
        p = on_grid(_points(p, f"curves[{name!r}]"))
        colour = COLOURS[j % len(COLOURS)]
        if p.size and np.ptp(p, axis=0).max() < POINT_EXTENT * half_width:
            # a curve that stays at one point (a motion along a Hopf fibre): a line of zero
            # length would not show
            ax.scatter(
                *p[0],
                color=colour,
                s=60,
                marker="o",
                depthshade=False,
                label=f"{name} (stays at one point)",
            )
        else:
            p = _in_box(p, c, half_width)
            ax.plot(p[:, 0], p[:, 1], p[:, 2], color=colour, lw=2, label=name)
    marked = {}
    for label, pt in (points or {}).items():
        marked[label] = on_grid(as_float_array(pt, f"points[{label!r}]", last=3))
        ax.scatter(*marked[label], color="k", s=18, depthshade=False)
    for setter, k in ((ax.set_xlim, 0), (ax.set_ylim, 1), (ax.set_zlim, 2)):
        setter(c[k] - half_width, c[k] + half_width)
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.set_zlabel("Z")
    # ticks inside the box, not at its corners, where the labels of two axes meet
    for axis, k in ((ax.xaxis, 0), (ax.yaxis, 1), (ax.zaxis, 2)):
        axis.set_ticks(np.round(c[k] + half_width * np.array([-0.5, 0.0, 0.5]), 2))
    ax.tick_params(labelsize=8, pad=0)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev, azim=azim)
    # point labels a few points up and right of their marker on the screen (a label placed
    # in 3-D beside its point can land behind the marker, seen from some directions)
    from mpl_toolkits.mplot3d import proj3d

    for label, pt in marked.items():
        x2, y2, _ = proj3d.proj_transform(*pt, ax.get_proj())
        ax.annotate(
            label,
            xy=(x2, y2),
            xytext=(5, 4),
            textcoords="offset points",
            fontsize=10,
            bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7},
        )
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    return fig


@_exactly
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
    _legend_outside(ax)
    if own:
        fig.tight_layout()
    return fig


@_exactly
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
                label=_with_note(name, found.get(name)) if s == 0 else None,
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
        _legend_outside(ax)
    if own:
        fig.tight_layout()
    return fig


#: Two curves closer than this fraction of the largest value drawn lie on one another (about a
#: pixel of a figure's axes): :func:`coinciding`.
COINCIDE = 0.005
#: A curve within NEAR of the largest value of another on at least NEAR_SHARE of its samples
#: is mostly hidden by it (a line is about 1% of an axes tall): :func:`coinciding`.
NEAR, NEAR_SHARE = 0.015, 0.75
#: Dash length (points) of a curve drawn over one it lies on.
COINCIDING_DASH = 3.0


def coinciding(drawn: dict) -> dict:
    """Which curves lie on, or mostly near, an earlier one, so that one would hide the other.

    Parameters
    ----------
    drawn : dict of name -> list of (x, y)
        Each curve's pieces; two curves are compared where their pieces have the same ``x``.

    Returns
    -------
    dict of name -> (earlier name, "on" or "near")
        "on": within :data:`COINCIDE` of the largest value of all the curves at every point
        (SQUAD and the timed SQUAD at equal intervals are one curve); "near": within
        :data:`NEAR` of it on at least :data:`NEAR_SHARE` of the samples (the spline and the log
        spline on the weld seam). The earlier curve is the first such that is not itself on or
        near another one. A reader of a figure needs to be told, or one curve hides the other.
    """
    tops = [np.nanmax(np.abs(y)) for pieces in drawn.values() for _, y in pieces if y.size]
    top = max((t for t in tops if np.isfinite(t)), default=0.0)
    names = list(drawn)
    found = {}
    for j, name in enumerate(names):
        for base in names[:j]:
            if base in found:
                continue
            a, b = drawn[base], drawn[name]
            if len(a) != len(b) or not all(
                xa.shape == xb.shape and np.array_equal(xa, xb)
                for (xa, _), (xb, _) in zip(a, b, strict=True)
            ):
                continue
            gaps = np.concatenate([np.abs(ya - yb) for (_, ya), (_, yb) in zip(a, b, strict=True)])
            gaps = gaps[np.isfinite(gaps)]
            if not gaps.size:
                continue
            if gaps.max() <= COINCIDE * top:
                found[name] = (base, "on")
                break
            if np.mean(gaps <= NEAR * top) >= NEAR_SHARE:
                found[name] = (base, "near")
                break
    return found


def _with_note(name, found, where=""):
    """A legend label: ``name (on base)`` or ``name (near base)`` (see :func:`coinciding`)."""
    if found is None:
        return name
    base, how = found
    return f"{name} ({how} {base}{' in ' + where if where else ''})"


def _legend_outside(ax, handles=None, labels=None):
    """The legend to the right of ``ax``, outside it: it never hides a curve, and placing it
    costs nothing (``loc="best"`` searches for a place, a quarter of a figure's drawing)."""
    kw = {"fontsize": 8, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0}
    return ax.legend(**kw) if handles is None else ax.legend(handles, labels, **kw)


@_exactly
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
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 3.8))
    magnitude_axes(
        rates["omega"],
        f"{title}: angular speed",
        list(knots),
        ax=ax1,
        ylabel=rf"$|\omega|$ ({rate_unit})",
        xlabel=xlabel,
        legend=False,
    )
    acc_unit = "rad per unit of $u$ squared" if unit == "u" else "rad/s$^2$"
    magnitude_axes(
        rates["alpha"],
        f"{title}: angular acceleration",
        list(knots),
        ax=ax2,
        ylabel=rf"$|\alpha|$ ({acc_unit})",
        xlabel=xlabel,
        legend=False,
    )
    # one legend for both panels, saying where a curve lies on another (drawn dashed over it)
    from matplotlib.lines import Line2D

    handles, labels = [], []
    for j, name in enumerate(rates["omega"]):
        speed, acc = ax1.coinciding.get(name), ax2.coinciding.get(name)
        if speed == acc:
            label = _with_note(name, speed)
        else:
            label = name + "".join(
                _with_note("", f, w)[1:] for f, w in ((speed, "|\u03c9|"), (acc, "|\u03b1|")) if f
            )
        handles.append(Line2D([], [], color=COLOURS[j % len(COLOURS)], lw=1.8))
        labels.append(label)
    _legend_outside(ax2, handles, labels)
    fig.tight_layout()
    return fig


@_exactly
def hopf_and_axes_figure(hopf_points, axes_traces, title: str = "", marks: dict | None = None):
    """Two static panels: the Hopf image of a motion, and the traces of its three body axes.

    Parameters
    ----------
    hopf_points : array-like, shape (N, 3)
    axes_traces : array-like, shape (N, 3, 3)
        Body axes x, y, z in the fixed frame (:func:`quatplan.body_axes`).
    marks : dict of label -> index into the samples, optional
        Samples to mark (knots) on both panels.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    hp = _points(hopf_points, "hopf_points")
    tr = as_float_array(axes_traces, "axes_traces", last=3)
    if tr.shape != hp.shape[:1] + (3, 3):
        raise ValueError(f"Expected axes_traces with shape {hp.shape[:1] + (3, 3)}, got {tr.shape}")
    fig = plt.figure(figsize=(9, 4.4))
    ax1 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    marks = marks or {}
    elev, azim = view_towards(viewpoint(hp))
    sphere_axes(
        {"Hopf image": hp},
        {k: hp[i] for k, i in marks.items()},
        title="Hopf image (eq. 10)",
        elev=elev,
        azim=azim,
        ax=ax1,
    )
    traces = {f"body {a}": tr[:, j, :] for j, a in enumerate("xyz")}
    axis_marks = {f"{k} ({a})": tr[i, j] for k, i in marks.items() for j, a in ((0, "x"), (2, "z"))}
    sphere_axes(traces, axis_marks, title="body axes x, y, z", elev=25, azim=30, ax=ax2)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plotly_json(fig) -> dict:
    """The figure as the JSON of plotly's mime type, compact and the same on every run.

    Numeric arrays stay as plotly's typed-array spec (``{"dtype", "bdata"}``: base64 of the
    array's bytes), so a float32 array (:func:`sphere_figure` makes them) costs 4 bytes a
    number. The layout's template keeps the defaults of the trace types the figure has only.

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


def figure_bundle(fig, static=None, dpi: int = 90, png: bytes | None = None) -> dict:
    """One mime bundle for an interactive figure and its static rendering.

    - ``application/vnd.plotly.v1+json`` (:func:`plotly_json`): JupyterLab's plotly extension
      draws it; the report build turns it into HTML that uses the report's shared plotly.js.
    - ``image/png``: ``static`` (a matplotlib figure of the same curves, for example from
      :func:`sphere_axes`), which GitHub and nbviewer show, as they do not know plotly's type.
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
    it strictly, and JupyterLab draws it. The report's figures use :func:`show_figure`
    instead, which adds a static image for GitHub and nbviewer.
    """
    import plotly.io as pio

    pio.renderers.default = "plotly_mimetype"
    return pio.renderers.default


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


def _report_palette() -> np.ndarray:
    """The fixed 256-colour palette of :func:`compact_png`, shape (256, 3), uint8.

    Greys from black to white (text, axes, the knot and limit lines), and for each colour of
    :data:`COLOURS` a ramp from white to it and one from the light grey of the sphere's mesh to
    it (a line's antialiased edge over the background or over the mesh), and every two
    colours' mean (where curves cross). On the report's figures the nearest colour of this
    palette is within 0.1-0.6 levels of the drawn one on average (measured on figures/).
    """

    def rgb(h):
        return np.array([int(h[i : i + 2], 16) for i in (1, 3, 5)], float)

    cols = [rgb(c) for c in COLOURS if c != "#000000"]
    white, light = np.full(3, 255.0), np.full(3, 204.0)
    pal = [np.full(3, v) for v in np.linspace(0.0, 255.0, 48)]
    for c in cols:
        pal += [white + f * (c - white) for f in np.linspace(0.0, 1.0, 23)[1:]]
        pal += [light + f * (c - light) for f in np.linspace(0.0, 1.0, 10)[1:-1]]
    pal += [(a + b) / 2 for j, a in enumerate(cols) for b in cols[j + 1 :]]
    pal = np.unique(np.round(np.array(pal)).clip(0, 255).astype(np.uint8), axis=0)
    out = np.full((256, 3), 255, np.uint8)  # unused entries: white
    out[: len(pal)] = pal
    return out


_PALETTE = None


def palette_indices(rgb: np.ndarray) -> np.ndarray:
    """Index of the nearest colour of the report's fixed palette for each pixel of ``rgb``
    (shape (H, W, 3), uint8): shape (H, W), uint8. Exact integer distances, first of equals:
    each pixel's colour decides its own index, so a pixel drawn differently changes only
    itself (an adaptive palette, such as median cut, can move every pixel's colour)."""
    global _PALETTE
    if _PALETTE is None:
        _PALETTE = _report_palette()
    flat = rgb.reshape(-1, 3).astype(np.int32)
    key = (flat[:, 0] << 16) | (flat[:, 1] << 8) | flat[:, 2]
    colours, where = np.unique(key, return_inverse=True)
    unique = np.stack((colours >> 16, (colours >> 8) & 255, colours & 255), axis=1)
    distance = ((unique[:, None, :] - _PALETTE[None, :, :].astype(np.int32)) ** 2).sum(axis=2)
    return distance.argmin(axis=1).astype(np.uint8)[where].reshape(rgb.shape[:2])


def compact_png(png: bytes) -> bytes:
    """The PNG as a palette PNG of the report's fixed 256 colours where that is smaller (about
    2.2 times for a figure), else ``png`` itself.

    Only opaque RGB(A) images are converted (matplotlib's on a white figure), to the nearest
    colour of a fixed palette (:func:`palette_indices`), without dithering, which keeps lines
    and text crisp, and keeps every pixel's colour its own: two drawings that differ in a few
    pixels (another CPU's last bits) give PNGs that differ in those pixels only, so that
    :mod:`quatplan.app.sameness` can tell them apart from a real change. A palette PNG is
    returned as it is, so compacting twice changes nothing. The PNGs the notebooks show go
    through this in the kernel (the report build applies it to any other).
    """
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(png))
    if img.mode not in ("RGB", "RGBA"):
        return png
    if img.mode == "RGBA":
        if img.getchannel("A").getextrema() != (255, 255):
            return png
        img = img.convert("RGB")
    indices = palette_indices(np.asarray(img))
    used, indices = np.unique(indices, return_inverse=True)  # the colours used, in order
    indices = indices.reshape(img.size[1], img.size[0]).astype(np.uint8)
    out = Image.frombytes("P", img.size, indices.tobytes())
    out.putpalette(_PALETTE[used].ravel().tolist(), rawmode="RGB")
    buf = io.BytesIO()
    out.save(buf, format="PNG", optimize=True)
    return buf.getvalue() if buf.tell() < len(png) else png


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


@_exactly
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
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from ..validation import angle_unit_scale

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
                fig.add_hline(
                    y=float(limit),
                    line={"dash": "dash", "color": "#888888", "width": 1},
                    row=j + 1,
                    col=col,
                )
    # every row of a column on one value axis, from 0 to above its limit and its peaks
    for col in (1, 2):
        ys = [np.nanmax(d.y) for d in fig.data[col - 1 :: 2] if len(d.y)]
        limits = [
            f * v
            for x in timings.values()
            for v in ([x.omega_max] if col == 1 else [x.alpha_max])
            if np.isfinite(v)
        ]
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
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(
        rows=1,
        cols=2,
        horizontal_spacing=0.09,
        subplot_titles=("angular speed |\u03c9|", "angular acceleration |\u03b1|"),
    )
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
    if limits is not None:
        for col, limit in ((1, limits[0]), (2, limits[1])):
            limit = float(limit)
            tops[col - 1] = max(tops[col - 1], limit)
            fig.add_hline(
                y=limit, line={"dash": "dash", "color": "#888888", "width": 1}, row=1, col=col
            )
    knots = as_float_array(list(knots), "knots") if len(knots) else np.zeros(0)
    if knots.size:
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


def use_report_style() -> None:
    """The notebooks' matplotlib settings: inline figures at :data:`INLINE_DPI`."""
    import matplotlib as mpl

    mpl.rcParams["figure.dpi"] = INLINE_DPI
    mpl.rcParams.update(DRAWING)
