r"""The timing grid: points of the path, the geometry there, and its refinement.

A :class:`Grid` holds the grid points ``s`` (the curve's own parameter; every knot and cusp is
one), the combined speed :math:`\sigma_s` and each channel's :math:`w_\sigma, a_\sigma` at
them (one-sided at knots), and the same at the middle of every interval, the interval's
*collocation point*. From these follow each interval's arc length (Simpson's rule: fourth
order, the speed being smooth inside an interval) and the fraction :math:`\lambda` of it up to
the collocation point.

:meth:`Grid.split` halves chosen intervals: the new grid point is the old collocation point,
whose geometry is known, so only the two new collocation points are evaluated. Refining where a
limit is exceeded, and then everywhere, costs the curve evaluations of the new points alone.
"""

from __future__ import annotations

import numpy as np

from .path import GridGeometry, PathGeometry, PointGeometry


class Grid:
    """The grid of a :class:`~quatplan.timing.path.PathGeometry` (see the module docstring).

    Attributes
    ----------
    s, seg : ndarray, shape (m,)
        Grid points and the segment of the interval that starts at each.
    speed_r, speed_l : ndarray, shape (m,)
        One-sided combined speeds.
    points : dict of channel name -> GridGeometry
    mids : dict of channel name -> PointGeometry
        At the collocation points, shape (m - 1, 3).
    delta, lam : ndarray, shape (m - 1,)
        Arc length of every interval, and the share of it up to its collocation point.
    """

    def __init__(self, path: PathGeometry, s, seg):
        self.path = path
        self.names = [c.name for c in path.channels]
        self.s = np.asarray(s, float)
        self.seg = np.asarray(seg, int)
        self.speed_r, self.speed_l, geo = path.grid_geometry(self.s, self.seg)
        self.points = dict(zip(self.names, geo, strict=True))
        self.speed_m, mids = path.midpoints(self.s, self.seg)
        self.mids = dict(zip(self.names, mids, strict=True))
        self._lengths()

    def _lengths(self):
        ds = np.diff(self.s)
        a, m, b = self.speed_r[:-1], self.speed_m, self.speed_l[1:]
        self.delta = ds * (a + 4.0 * m + b) / 6.0
        half = ds * (5.0 * a + 8.0 * m - b) / 24.0
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = np.where(self.delta > 0, half / np.where(self.delta > 0, self.delta, 1), 0.5)
        self.lam = np.clip(lam, 1e-6, 1.0 - 1e-6)

    def room(self) -> np.ndarray:
        """Whether each interval can be cut: an interval too short to cut in its parameter's
        floating point (1e-12 of the parameter's size) cannot."""
        width = self.s[1:] - self.s[:-1]
        return width > 1e-12 * np.maximum(np.abs(self.s[1:]), np.abs(self.s[:-1]))

    def split(self, pieces) -> Grid:
        """A new grid with interval ``j`` cut into ``pieces[j]`` equal parts (1: as it is; a
        bool array: halved where True). Only the new points are evaluated."""
        pieces = np.asarray(pieces)
        pieces = (
            np.where(pieces.astype(bool), np.maximum(pieces.astype(int), 2), 1)
            if pieces.dtype == bool
            else np.maximum(pieces.astype(int), 1)
        )
        pieces = np.where(self.room(), pieces, 1)
        j = np.flatnonzero(pieces > 1)
        if not j.size:
            return self
        k = pieces[j]
        # the new grid points inside the split intervals, and where they go
        owner = np.repeat(j, k - 1)
        frac = np.concatenate([np.arange(1, n) / n for n in k])
        new_s = self.s[owner] + frac * (self.s[owner + 1] - self.s[owner])
        new_seg = self.seg[owner]
        at = owner + 1
        # the new points, and the collocation points of the new intervals: one evaluation
        s_all = np.insert(self.s, at, new_s)
        seg_all = np.insert(self.seg, at, new_seg)
        split = np.zeros(len(self.s) - 1, bool)
        split[j] = True
        inside = np.flatnonzero(split[_origin(s_all, self.s)])
        mids_s = 0.5 * (s_all[inside] + s_all[inside + 1])
        speed_both, geo_both = self.path._local(
            np.concatenate([new_s, mids_s]), np.concatenate([new_seg, seg_all[inside]]), "right"
        )
        p = len(new_s)
        speed_p, speed_m = speed_both[:p], speed_both[p:]
        geo_p = [(w[:p], a[:p]) for w, a in geo_both]
        geo_m = [(w[p:], a[p:]) for w, a in geo_both]
        new = object.__new__(Grid)
        new.path, new.names = self.path, self.names
        new.s, new.seg = s_all, seg_all
        new.speed_r = np.insert(self.speed_r, at, speed_p)
        new.speed_l = np.insert(self.speed_l, at, speed_p)
        new.points = {}
        for name, (w, a) in zip(self.names, geo_p, strict=True):
            g = self.points[name]
            new.points[name] = GridGeometry(
                w_right=np.insert(g.w_right, at, w, axis=0),
                a_right=np.insert(g.a_right, at, a, axis=0),
                w_left=np.insert(g.w_left, at, w, axis=0),
                a_left=np.insert(g.a_left, at, a, axis=0),
            )
        # collocation points: the new intervals' were evaluated, the others kept
        old = np.flatnonzero(~split)
        keep_new = np.setdiff1d(np.arange(len(new.s) - 1), inside)
        new.speed_m = np.empty(len(new.s) - 1)
        new.speed_m[keep_new] = self.speed_m[old]
        new.speed_m[inside] = speed_m
        new.mids = {}
        for name, (w, a) in zip(self.names, geo_m, strict=True):
            m = self.mids[name]
            mw, ma = np.empty((len(new.s) - 1, 3)), np.empty((len(new.s) - 1, 3))
            mw[keep_new], ma[keep_new] = m.w[old], m.a[old]
            mw[inside], ma[inside] = w, a
            new.mids[name] = PointGeometry(w=mw, a=ma)
        new._lengths()
        return new


def coarsened(grid: Grid, keep_points) -> tuple[Grid, np.ndarray, np.ndarray]:
    """The grid with every other point removed (except ``keep_points``, bool (m,): knots,
    stops), evaluating nothing: a removed point becomes the collocation point of the merged
    interval, whose length is the sum of its two halves'. For an estimate of the error of a
    solution on ``grid``. Returns ``(coarse, starts, merged)``: the coarse grid, the fine
    interval each coarse one starts with, and whether it also holds the next."""
    m = len(grid.s)
    drop = np.zeros(m, bool)
    drop[1:-1:2] = True
    drop &= ~np.asarray(keep_points, bool)
    kept = ~drop
    new = object.__new__(Grid)
    new.path, new.names = grid.path, grid.names
    new.s, new.seg = grid.s[kept], grid.seg[kept]
    new.speed_r, new.speed_l = grid.speed_r[kept], grid.speed_l[kept]
    new.points = {
        n: GridGeometry(
            w_right=g.w_right[kept],
            a_right=g.a_right[kept],
            w_left=g.w_left[kept],
            a_left=g.a_left[kept],
        )
        for n, g in grid.points.items()
    }
    # intervals of the new grid: old interval i (start kept) alone, or merged with i + 1
    starts = np.flatnonzero(kept[:-1])
    merged = drop[starts + 1]
    delta = grid.delta[starts].copy()
    delta[merged] += grid.delta[starts[merged] + 1]
    lam = grid.lam[starts].copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        lam[merged] = np.where(
            delta[merged] > 0,
            grid.delta[starts[merged]] / np.where(delta[merged] > 0, delta[merged], 1),
            0.5,
        )
    new.delta, new.lam = delta, np.clip(lam, 1e-6, 1.0 - 1e-6)
    new.speed_m = np.where(
        merged, grid.speed_r[np.minimum(starts + 1, m - 1)], grid.speed_m[starts]
    )
    new.mids = {}
    for n, mid in grid.mids.items():
        g = grid.points[n]
        at = np.minimum(starts + 1, m - 1)
        new.mids[n] = PointGeometry(
            w=np.where(merged[:, None], g.w_right[at], mid.w[starts]),
            a=np.where(merged[:, None], g.a_right[at], mid.a[starts]),
        )
    return new, starts, merged


def _origin(new_s, old_s):
    """For each interval of the new grid, the interval of the old grid it lies in."""
    return np.clip(np.searchsorted(old_s, new_s[:-1], side="right") - 1, 0, len(old_s) - 2)
