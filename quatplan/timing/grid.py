r"""The timing grid: points of the path, the geometry there, and its refinement.

A :class:`Grid` holds the grid points ``s`` (the curve's own parameter; every knot and cusp is
one), the combined speed :math:`\sigma_s` and each channel's :math:`w_\sigma, a_\sigma` at
them (one-sided at knots), and the same at the middle of every interval, the interval's
*collocation point*. From these follow each interval's arc length (Simpson's rule: fourth
order, the speed being smooth inside an interval) and the fraction :math:`\lambda` of it up to
the collocation point.

:meth:`Grid.split` cuts chosen intervals into equal parts (halving: the new grid point is the
old collocation point, whose geometry is known), and grades a part towards one end where the
motion's law is singular there; only the new points are evaluated, in one call. Refining where a
limit is exceeded, and where halving changes the duration most, costs the curve evaluations of
the new points alone.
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
        self.speed_r, self.speed_l, geo, self.speed_m, mids = path.grid_geometry(self.s, self.seg)
        self.points = dict(zip(self.names, geo, strict=True))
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

    def split(self, pieces, graded=None) -> Grid:
        """A new grid with interval ``j`` cut into ``pieces[j]`` equal parts (1: as it is; a
        bool array: halved where True), and where ``graded[j]`` is ``L > 0`` (or ``-L``), the
        part at its start (or its end) halved ``L`` more times towards that end: a grid graded
        towards a point where the motion's law is singular. Only the new points are
        evaluated."""
        cut = _new_points(self.s, self.room(), pieces, graded)
        if cut is None:
            return self
        j, owner, frac = cut
        new_s = self.s[owner] + frac * (self.s[owner + 1] - self.s[owner])
        new_seg = self.seg[owner]
        at = owner + 1
        # the new points, and the collocation points of the new intervals: one evaluation
        keep_at, new_at = _insertion(len(self.s), at)
        s_all = _inserted(self.s, new_s, keep_at, new_at)
        seg_all = _inserted(self.seg, new_seg, keep_at, new_at)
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

        def put(old, new_values):
            return _inserted(old, new_values, keep_at, new_at)

        new.speed_r, new.speed_l = put(self.speed_r, speed_p), put(self.speed_l, speed_p)
        new.points = {}
        for name, (w, a) in zip(self.names, geo_p, strict=True):
            g = self.points[name]
            new.points[name] = GridGeometry(
                w_right=put(g.w_right, w),
                a_right=put(g.a_right, a),
                w_left=put(g.w_left, w),
                a_left=put(g.a_left, a),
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


def merged(grid: Grid, keep) -> Grid:
    """The grid without the points where ``keep`` (bool, one per point) is False, evaluating
    nothing: each such point, whose neighbours are kept, becomes the collocation point of the
    interval the two around it merge into (as it was before :meth:`Grid.split` halved it, but
    for the last bit a point evaluated in another batch may round to). The halved grid of the
    error estimate, with the halving kept only where the refinement wants it."""
    keep = np.asarray(keep, bool)
    if keep.all():
        return grid
    dropped = np.flatnonzero(~keep)
    kept = np.flatnonzero(keep)
    # each kept interval: the one starting at a kept point, merged with the next where that
    # next point is dropped
    starts = kept[:-1]
    joined = ~keep[np.minimum(starts + 1, len(keep) - 1)]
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
    at = starts + 1  # (where joined: the dropped point)
    new.speed_m = np.where(
        joined, grid.speed_r[np.minimum(at, len(keep) - 1)], grid.speed_m[starts]
    )
    new.mids = {}
    for n, mid in grid.mids.items():
        g = grid.points[n]
        i = np.minimum(at, len(keep) - 1)
        new.mids[n] = PointGeometry(
            w=np.where(joined[:, None], g.w_right[i], mid.w[starts]),
            a=np.where(joined[:, None], g.a_right[i], mid.a[starts]),
        )
    assert dropped.size == int(joined.sum())  # every dropped point between two kept ones
    new._lengths()
    return new


def _new_points(s, room, pieces, graded):
    """``(j, owner, frac)`` of :meth:`Grid.split`: the intervals cut, and each new point's
    interval and fraction of it, in order (None: nothing to cut)."""
    pieces = np.asarray(pieces)
    pieces = (
        np.where(pieces.astype(bool), np.maximum(pieces.astype(int), 2), 1)
        if pieces.dtype == bool
        else np.maximum(pieces.astype(int), 1)
    )
    pieces = np.where(room, pieces, 1)
    levels = np.zeros(len(pieces), int) if graded is None else np.where(room, graded, 0)
    j = np.flatnonzero((pieces > 1) | (levels != 0))
    if not j.size:
        return None
    k, lv = pieces[j], levels[j]
    if lv.any():
        # no graded part shorter than what an interval needs to be cut again (room())
        width = (s[j + 1] - s[j]) / k
        floor = 16e-12 * np.maximum(np.abs(s[j]), np.abs(s[j + 1])) + 1e-300
        with np.errstate(divide="ignore"):
            deepest = np.floor(np.log2(np.maximum(width / floor, 1.0))).astype(int)
        lv = np.sign(lv) * np.minimum(np.abs(lv), deepest)
    # the new grid points inside the split intervals, and where they go
    owner = np.repeat(j, k - 1)
    first = np.repeat(np.cumsum(k - 1) - (k - 1), k - 1)
    frac = (np.arange(owner.size) - first + 1) / np.repeat(k, k - 1)
    g = np.flatnonzero(lv)
    if g.size:
        # the graded part: 2^-L, ..., 1/2 of the first (or last) of the equal parts
        depth = np.abs(lv[g])
        at_g = np.repeat(g, depth)
        first = np.repeat(np.cumsum(depth) - depth, depth)
        e = 0.5 ** (np.repeat(depth, depth) - (np.arange(at_g.size) - first)) / k[at_g]
        e = np.where(lv[at_g] > 0, e, 1.0 - e)
        owner = np.concatenate([owner, j[at_g]])
        frac = np.concatenate([frac, e])
        order = np.lexsort((frac, owner))
        owner, frac = owner[order], frac[order]
    return j, owner, frac


def _insertion(n: int, at: np.ndarray):
    """Where the ``n`` old and the new elements go when the new ones are inserted before the
    old indices ``at`` (ascending), as :func:`numpy.insert` places them."""
    new_at = at + np.arange(len(at))
    keep_at = np.arange(n) + np.searchsorted(at, np.arange(n), side="right")
    return keep_at, new_at


def _inserted(old, new, keep_at, new_at):
    """``np.insert(old, at, new, axis=0)`` by the places :func:`_insertion` gives."""
    out = np.empty((len(keep_at) + len(new_at),) + old.shape[1:], old.dtype)
    out[keep_at] = old
    out[new_at] = new
    return out


def _origin(new_s, old_s):
    """For each interval of the new grid, the interval of the old grid it lies in."""
    return np.clip(np.searchsorted(old_s, new_s[:-1], side="right") - 1, 0, len(old_s) - 2)
