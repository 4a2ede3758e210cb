"""The interactive sphere figure (plotly): curves and labelled points on a translucent unit
sphere, for JupyterLab and the report's pages."""

from __future__ import annotations

import numpy as np

from .grid import on_grid
from .sphere import as_points, sphere_mesh, stays_at_one_point
from .style import COLOURS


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
        plotly ``scene.camera.eye``; see :func:`~quatplan.app.plotting.camera_eye_towards`.
    sphere_opacity : float
    mesh : int
        Latitude lines of the sphere's mesh (see :func:`~quatplan.app.plotting.sphere_mesh`);
        25 (7.5 degree steps) looks round.

    Returns
    -------
    plotly.graph_objects.Figure
        One ``surface`` trace (the sphere), one ``scatter3d`` line per curve and one
        ``scatter3d`` marker trace for the points. Coordinates are on the grid of
        :func:`~quatplan.app.plotting.on_grid` (2e-6 here) and stored as float32 (4 bytes each
        in the figure's JSON): far below what the eye sees, and the same on any CPU.
    """
    import plotly.graph_objects as go

    fig = go.Figure()
    fig.add_trace(_sphere_surface(mesh, sphere_opacity))
    for j, (name, p) in enumerate(curves.items()):
        p = on_grid(as_points(p, f"curves[{name!r}]")).astype(np.float32)
        fig.add_trace(_curve_trace(name, p, COLOURS[j % len(COLOURS)]))
    if points:
        fig.add_trace(_key_points_trace(points))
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


def _sphere_surface(mesh: int, opacity: float):
    """The translucent grey unit sphere, float32 on the grid."""
    import plotly.graph_objects as go

    x, y, z = (on_grid(a).astype(np.float32) for a in sphere_mesh(mesh))
    return go.Surface(
        x=x,
        y=y,
        z=z,
        opacity=opacity,
        showscale=False,
        colorscale=[[0, "#bbbbbb"], [1, "#bbbbbb"]],
        hoverinfo="skip",
        name="unit sphere",
    )


def _curve_trace(name: str, p: np.ndarray, colour: str):
    """One curve (float32 on the grid) as a line, or as a marker where it stays at one point."""
    import plotly.graph_objects as go

    if stays_at_one_point(p):
        return go.Scatter3d(
            x=p[:1, 0],
            y=p[:1, 1],
            z=p[:1, 2],
            mode="markers",
            name=f"{name} (stays at one point)",
            marker={"size": 7, "color": colour},
        )
    return go.Scatter3d(
        x=p[:, 0],
        y=p[:, 1],
        z=p[:, 2],
        mode="lines",
        name=name,
        line={"width": 6, "color": colour},
    )


def _key_points_trace(points: dict):
    """The labelled points, black markers with their labels above."""
    import plotly.graph_objects as go

    labels = list(points)
    pts = as_points(np.array([points[k] for k in labels], dtype=float), "points")
    pts = on_grid(pts).astype(np.float32)
    return go.Scatter3d(
        x=pts[:, 0],
        y=pts[:, 1],
        z=pts[:, 2],
        mode="markers+text",
        text=labels,
        textposition="top center",
        name="key points",
        marker={"size": 5, "color": "#000000"},
    )
