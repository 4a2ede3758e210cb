"""The unit sphere of the Hopf pictures: its mesh, the points drawn on it, and where to look
at them from (shared by the interactive and the static sphere figures)."""

from __future__ import annotations

import numpy as np

from ...validation import as_float_array
from .grid import on_grid

#: A curve whose extent is below this fraction of the plotted half-width stays at one point:
#: drawn as a marker.
POINT_EXTENT = 1e-3


def as_points(p, name) -> np.ndarray:
    """``p`` as points in 3-D, float64 shape (N, 3); a ``ValueError`` naming ``name`` else."""
    arr = as_float_array(p, name, last=3)
    if arr.ndim != 2:
        raise ValueError(f"Expected {name} with shape (N, 3), got shape {arr.shape}")
    return arr


def stays_at_one_point(p, half_width=1.0) -> bool:
    """Whether the curve ``p`` (N, 3) stays at one point: its extent is below
    :data:`POINT_EXTENT` of the plotted half-width (a motion along a Hopf fibre). A line of
    zero length would not show: such a curve is drawn as a marker."""
    return bool(p.size and np.ptp(p, axis=0).max() < POINT_EXTENT * half_width)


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
    p = as_points(np.atleast_2d(as_float_array(points, "points")), "points")
    mean = p.mean(axis=0)
    scale = max(float(np.abs(p).max()), 1e-300)
    if np.linalg.norm(mean) > 1e-6 * scale:
        return mean / np.linalg.norm(mean)
    for row in p:
        if np.linalg.norm(row) > 1e-6 * scale:
            return row / np.linalg.norm(row)
    return np.array([1.0, 0.0, 0.0])


def _away_from_origin(point):
    """``point`` as a 3-vector and its norm; a ``ValueError`` for the origin."""
    p = as_float_array(point, "point", last=3)
    n = np.linalg.norm(p)
    if n == 0:
        raise ValueError("point must not be the origin")
    return p, n


def camera_eye_towards(point, distance: float = 1.9, lift: float = 0.35) -> dict:
    """A plotly camera ``eye`` looking at the sphere from outside, towards ``point``."""
    p, n = _away_from_origin(point)
    e = on_grid(distance * p / n + np.array([0.0, 0.0, lift]))
    return {"x": float(e[0]), "y": float(e[1]), "z": float(e[2])}


def view_towards(point):
    """matplotlib ``(elev, azim)`` in degrees that look at the sphere from the side of ``point``."""
    p, n = _away_from_origin(point)
    x, y, z = p / n
    elev, azim = on_grid([np.degrees(np.arcsin(z)), np.degrees(np.arctan2(y, x))])
    return float(elev), float(azim)
