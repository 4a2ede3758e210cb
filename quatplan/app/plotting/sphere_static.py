"""The static sphere figures (matplotlib): curves and points on a wireframe unit sphere, and the
Hopf image of a motion beside the traces of its body axes."""

from __future__ import annotations

import numpy as np

from ...validation import as_float_array
from .grid import on_grid
from .sphere import as_points, sphere_mesh, stays_at_one_point, view_towards, viewpoint
from .style import COLOURS, exactly


def _in_box(p, center, half_width):
    """Points ``p`` (N, 3) with those outside the plotted box set to NaN, so that a line drawn
    through them stops at the box (matplotlib's 3-D axes do not clip)."""
    p = np.array(p, dtype=float)
    outside = (np.abs(p - center) > half_width * (1 + 1e-9)).any(axis=-1)
    p[outside] = np.nan
    return p


@exactly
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
    """Static matplotlib version of :func:`~quatplan.app.plotting.sphere_figure` (wireframe
    sphere, curves, points).

    Parameters
    ----------
    curves, points, title
        As in :func:`~quatplan.app.plotting.sphere_figure`.
    elev, azim : float
        View angles in degrees (see :func:`~quatplan.app.plotting.view_towards`).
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
    _draw_wireframe(ax, c, half_width)
    _draw_curves(ax, curves, c, half_width)
    marked = {}
    for label, pt in (points or {}).items():
        marked[label] = on_grid(as_float_array(pt, f"points[{label!r}]", last=3))
        ax.scatter(*marked[label], color="k", s=18, depthshade=False)
    _set_box(ax, c, half_width)
    ax.view_init(elev=elev, azim=azim)
    _label_points(ax, marked)
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def _draw_wireframe(ax, c, half_width) -> None:
    """Every other line of the sphere's mesh, light grey, cut at the plotted box (a finer mesh
    for a close-up)."""
    mesh = sphere_mesh(25 if half_width >= 0.5 else 61)
    lines = [np.stack([m[r] for m in mesh], axis=-1) for r in range(0, mesh[0].shape[0], 2)]
    lines += [np.stack([m[:, k] for m in mesh], axis=-1) for k in range(0, mesh[0].shape[1], 2)]
    wire = _in_box(
        np.concatenate([np.vstack([w, np.full((1, 3), np.nan)]) for w in lines]), c, half_width
    )
    ax.plot(wire[:, 0], wire[:, 1], wire[:, 2], color="#cccccc", lw=0.4)


def _draw_curves(ax, curves: dict, c, half_width) -> None:
    """Each curve as a line cut at the box, or as a marker where it stays at one point."""
    for j, (name, p) in enumerate(curves.items()):
        p = on_grid(as_points(p, f"curves[{name!r}]"))
        colour = COLOURS[j % len(COLOURS)]
        if stays_at_one_point(p, half_width):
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


def _set_box(ax, c, half_width) -> None:
    """The plotted box, its axis labels and ticks, a cube."""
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


def _label_points(ax, marked: dict) -> None:
    """Point labels a few points up and right of their marker on the screen (a label placed in
    3-D beside its point can land behind the marker, seen from some directions); after the
    view is set."""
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


@exactly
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

    hp = as_points(hopf_points, "hopf_points")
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
