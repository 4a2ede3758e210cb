r"""The geometry of a path, parametrised by its arc length: what the timing needs of a curve.

A curve :math:`q(s)` (and, for a tool path, a position curve :math:`p(s)`) is timed along its
arc length :math:`\sigma`, not along its own parameter ``s``: the own parameter of keys at
uneven times crowds one segment and starves another, while the arc length follows the motion.
For an orientation, :math:`d\sigma = |w_s|\,ds` is the rotation angle (:math:`w_s` the world
angular velocity per unit of ``s``); for a tool path the lengths are combined,
:math:`d\sigma^2 = |w_s|^2 ds^2 + |p_s|^2 ds^2 / L^2` (:class:`Channel` ``scale`` is
:math:`L`). Per unit of :math:`\sigma` a channel's rate is :math:`w_\sigma = w_s / \sigma_s`
and its derivative :math:`a_\sigma = (a_s - w_\sigma \sigma_{ss}) / \sigma_s^2`; for an
orientation alone :math:`|w_\sigma| = 1` and :math:`|a_\sigma|` is the path's geodesic
curvature :math:`\kappa = |w_s \times a_s| / |w_s|^3`.

:class:`PathGeometry` finds, once per curve:

- the *pilot*: samples of each segment, bisected where the direction of travel turns by more
  than :data:`PILOT_TURN` between two samples, so that a sharp turn inside a segment is seen;
  an interval that keeps turning by more than a right angle down to :data:`CUSP_WIDTH` of its
  segment holds a *cusp* (the path stops and goes back);
- the *stops*: the corners of :func:`quatplan.knot_kinds`, knots where the direction of
  travel jumps by more than :data:`~quatplan.kinks.KINK_ANGLE` (the motion must come to rest),
  judged at each knot by its own one-sided directions, through any stretch that does not move
  (a held pose), and the cusps;
- the *grid* (:meth:`PathGeometry.grid`): the knots, the cusps, and points spread evenly in
  a measure that is half arc length and half turning of the direction of travel.

The geometry at grid points (:class:`GridGeometry`) is one-sided at knots: the values of the
segment that starts there (``right``) and of the one that ends there (``left``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

# the stop rule and its angle live with the knots' kinds (quatplan.kinks); KINK_ANGLE and
# _angle keep their names here (quatplan.timing exports KINK_ANGLE, the stages use _angle)
from ..kinks import KINK_ANGLE as KINK_ANGLE
from ..kinks import direction_angle as _angle
from ..kinks import knot_kinds

#: The pilot bisects a stretch between two samples where the direction of travel turns by
#: more than this (rad).
PILOT_TURN = 0.05
#: Pilot samples per segment before bisection.
PILOT_START = 16
#: An interval of the pilot narrower than this fraction of its segment that still turns by
#: more than a right angle is a cusp.
CUSP_WIDTH = 1e-9
#: A stretch of a segment shorter than this fraction of the path's arc length (or exactly
#: zero) does not move: a held pose, crossed in no time.
STILL = 1e-12
#: Where a channel's speed vanishes at a point (a rest end, a cusp), its direction of travel
#: and curvature are taken this fraction of the interval inside it.
NUDGE = 1e-7


@dataclass(frozen=True)
class Channel:
    """One part of the pose that moves along the path: the orientation, or the position.

    Attributes
    ----------
    name : str
        ``"orientation"`` or ``"position"``.
    rates : callable
        ``rates(s, seg, order)``: the channel's first (``order=1``) or second (``order=2``)
        derivative with respect to the path parameter at points ``s`` (1-D) of segments
        ``seg``, shape ``s.shape + (3,)``; a point at a segment's end knot takes that
        segment's (left-sided) value.
    scale : float
        Its unit in the arc length: the arc length is :math:`\\sqrt{\\sum_c |v_c|^2 / L_c^2}`.
    both : callable, optional
        ``both(s, seg)``: the first and second derivatives together, as ``rates`` gives them,
        where one evaluation gives both for less than two.
    """

    name: str
    rates: Callable[..., Any]
    scale: float = 1.0
    both: Callable[..., Any] | None = None


def sided(call, knots):
    """``rates(s, seg, order)`` from ``call(s, order, side)``, a function of the curve's
    parameter that is one-sided at knots by ``side``: the points at their segment's end knot
    are asked from the left."""
    knots = np.asarray(knots, float)

    def rates(s, seg, order):
        left = s >= knots[seg + 1]
        if not left.any():
            return call(s, order, "right")
        v = np.empty(s.shape + (3,))
        for side, mask in (("right", ~left), ("left", left)):
            if mask.any():
                v[mask] = call(s[mask], order, side)
        return v

    return rates


def channel_rates(channels, s, seg, knots, order):
    """Every channel's rates at ``s`` on segments ``seg`` (one-sided at knots): a list of
    arrays (N, 3)."""
    return [c.rates(s, seg, order) for c in channels]


def channel_rates_both(channels, s, seg, knots):
    """Every channel's first and second derivatives at ``s`` on segments ``seg``: two lists
    of arrays (N, 3)."""
    pairs = [
        c.both(s, seg) if c.both is not None else (c.rates(s, seg, 1), c.rates(s, seg, 2))
        for c in channels
    ]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def _stack(channels, vs):
    """The combined vector of the arc-length metric: each channel's vector over its scale."""
    return np.concatenate([v / c.scale for c, v in zip(channels, vs, strict=True)], axis=-1)


@dataclass
class PointGeometry:
    """A channel's :math:`w_\\sigma`, :math:`a_\\sigma` at points inside grid intervals."""

    w: np.ndarray
    a: np.ndarray


@dataclass
class GridGeometry:
    """A channel's geometry on the grid, per unit of arc length (see the module docstring).

    Attributes
    ----------
    w_right, a_right : ndarray, shape (m, 3)
        :math:`w_\\sigma`, :math:`a_\\sigma` of the grid interval that starts at each point
        (at the last point, of the one that ends there).
    w_left, a_left : ndarray, shape (m, 3)
        The same of the interval that ends at each point (at the first, that starts).
    """

    w_right: np.ndarray
    a_right: np.ndarray
    w_left: np.ndarray
    a_left: np.ndarray


class PathGeometry:
    """A curve's path, pilot-sampled: arc length, stops and the grid of its timing.

    Parameters
    ----------
    channels : list of Channel
    knots : ndarray, shape (n,)
        The curve's knots (strictly increasing); the path parameter runs from the first to
        the last.

    Attributes
    ----------
    length : float
        Arc length of the path.
    segment_lengths : ndarray, shape (n - 1,)
    stop_knots : ndarray of int
        Interior knots where the motion must stop (corners).
    cusps : ndarray
        Path parameters of cusps inside segments (stops too).
    """

    def __init__(self, channels, knots):
        self.channels = list(channels)
        self.knots = np.asarray(knots, dtype=float)
        self._pilot()
        self._find_stops()

    # ---- the pilot ------------------------------------------------------------------------

    def _speed_and_direction(self, s, seg):
        v = _stack(self.channels, channel_rates(self.channels, s, seg, self.knots, 1))
        return np.linalg.norm(v, axis=-1), v

    def _pilot(self):
        knots = self.knots
        nseg = len(knots) - 1
        h = np.linspace(0.0, 1.0, PILOT_START + 1)
        s = (knots[:-1, None] + h[None, :] * np.diff(knots)[:, None]).ravel()
        seg = np.repeat(np.arange(nseg), len(h))
        speed, v = self._speed_and_direction(s, seg)
        width = np.diff(knots)
        cusps = []
        for _ in range(60):  # each pass halves the intervals that turn too much
            same = seg[1:] == seg[:-1]
            # a sample where the speed vanishes (a rest end: its direction is rounding noise)
            # is not compared
            alive = _alive(speed, s, seg, knots)
            turn = np.where(alive[:-1] & alive[1:], _angle(v[:-1], v[1:]), 0.0)
            wide = (s[1:] - s[:-1]) > CUSP_WIDTH * width[seg[:-1]]
            split = same & (turn > PILOT_TURN) & wide
            narrow_cusp = same & (turn > np.pi / 2) & ~wide
            if narrow_cusp.any():
                j = np.flatnonzero(narrow_cusp)
                cusps.extend(self._reversal(s[j], s[j + 1], seg[j], v[j]))
            if not split.any():
                break
            j = np.flatnonzero(split)
            mid = 0.5 * (s[j] + s[j + 1])
            m_speed, m_v = self._speed_and_direction(mid, seg[j])
            s = np.insert(s, j + 1, mid)
            seg = np.insert(seg, j + 1, seg[j])
            speed = np.insert(speed, j + 1, m_speed)
            v = np.insert(v, j + 1, m_v, axis=0)
        self.cusps = np.unique(np.asarray(cusps, dtype=float))
        self._s, self._seg, self._speed, self._v = s, seg, speed, v
        # arc length and turning of every pilot interval (trapezoid: the pilot only places
        # the grid; the grid's own lengths are integrated exactly in grid())
        same = seg[1:] == seg[:-1]
        dsig = np.where(same, 0.5 * (speed[1:] + speed[:-1]) * np.diff(s), 0.0)
        # (the direction where the speed vanishes, a rest end, is rounding noise: not counted,
        # or the grid would move with the last bits of another CPU)
        alive = _alive(speed, s, seg, knots)
        dpsi = np.where(same & alive[:-1] & alive[1:], _angle(v[:-1], v[1:]), 0.0)
        self._dsig, self._dpsi = dsig, dpsi
        self.segment_lengths = np.bincount(seg[:-1], weights=dsig, minlength=nseg)
        self.length = float(self.segment_lengths.sum())
        self.turning = float(dpsi.sum())

    def _reversal(self, a, b, seg, v_a):
        """Where the direction of travel reverses between ``a`` and ``b`` (the direction at
        ``a`` is ``v_a``, at ``b`` more than a right angle from it): bisected on the sign of
        the direction's component along ``v_a``, to the floating point of the parameter, so
        that no grid interval holds the reversal inside it."""
        a, b = np.array(a, float), np.array(b, float)
        for _ in range(64):
            mid = 0.5 * (a + b)
            inside = (mid > a) & (mid < b)
            if not inside.any():
                break
            _, v = self._speed_and_direction(mid, seg)
            ahead = np.einsum("ij,ij->i", v, v_a) > 0
            a = np.where(inside & ahead, mid, a)
            b = np.where(inside & ~ahead, mid, b)
        return b.tolist()

    # ---- stops ----------------------------------------------------------------------------

    def direction(self, s, seg, side):
        """The unit direction of travel (combined vector) at ``s`` on ``seg``: of the segment,
        one-sided; where the speed vanishes, a little inside (:data:`NUDGE`) to the ``side``
        (``"right"``, ``"left"``, or per point a bool array: True for the left)."""
        s = np.atleast_1d(np.asarray(s, float))
        seg = np.atleast_1d(np.asarray(seg, int))
        speed, v = self._speed_and_direction(s, seg)
        width = np.diff(self.knots)[seg]
        scale = np.maximum(self.segment_lengths[seg] / width, 1e-300)
        small = speed <= 1e-9 * scale
        if small.any():
            left = np.broadcast_to(
                np.asarray(side) == "left" if isinstance(side, str) else side, s.shape
            )
            step = NUDGE * width[small]
            inward = s[small] + np.where(left[small], -step, step)
            _, v[small] = self._speed_and_direction(inward, seg[small])
        n = np.linalg.norm(v, axis=-1)
        return v / np.where(n > 0, n, 1.0)[:, None]

    def _find_stops(self):
        """Corners at knots (:func:`quatplan.knot_kinds`), judged on each knot's own one-sided
        directions of travel (a little inside a side whose speed vanishes); a stretch that
        does not move is looked through (the directions either side of a held pose)."""
        knots = self.knots
        nseg = len(knots) - 1
        still = self.segment_lengths <= STILL * max(self.length, 1e-300)
        self.still_segments = still
        pairs = []  # (k, e): knots k .. e bound the still segments k .. e - 1
        k = 1
        while k < nseg:
            e = k
            while e < nseg and still[e]:
                e += 1
            if e >= nseg:  # still to the end: the last moving knot stops anyway
                break
            if not still[k - 1]:  # (moving starts at e after a still start: no corner)
                pairs.append((k, e))
            k = e + 1
        stops = []
        if pairs:
            ks, es = (np.array(v, dtype=int) for v in zip(*pairs, strict=True))
            # both sides in one evaluation
            both = self.direction(
                np.concatenate([knots[ks], knots[es]]),
                np.concatenate([ks - 1, es]),
                np.arange(2 * len(ks)) < len(ks),
            )
            before, after = both[: len(ks)], both[len(ks) :]
            kinds = knot_kinds(before, after)
            for k, e, kind in zip(ks, es, kinds, strict=True):
                if kind == "corner":
                    stops.extend(range(int(k), int(e) + 1))
        self.stop_knots = np.asarray(stops, dtype=int)

    # ---- the grid -------------------------------------------------------------------------

    def grid(self, intervals: int):
        """The timing grid: the knots, the cusps, and about ``intervals`` intervals spread
        over the segments by a measure that is half arc length, half turning (each over its
        total), at least 2 in every segment that moves; inside a segment, two thirds by that
        measure and a third evenly in the curve's parameter.

        Returns
        -------
        s : ndarray, shape (m,)
            Path parameters, increasing; segments that do not move have no inner point.
        seg : ndarray of int, shape (m,)
            The segment each point's interval belongs to (the last point: the last segment).
        """
        knots = self.knots
        nseg = len(knots) - 1
        seg_p = self._seg[:-1]
        w_sig = self._dsig / max(self.length, 1e-300)
        w_psi = self._dpsi / self.turning if self.turning > 1e-12 else 0.0 * self._dpsi
        mu = 0.5 * (w_sig + w_psi) if self.turning > 1e-12 else w_sig
        per_seg = np.bincount(seg_p, weights=mu, minlength=nseg)
        counts = np.where(
            self.still_segments, 1, np.maximum(2, np.ceil(intervals * per_seg - 1e-9))
        ).astype(int)
        out_s, out_seg = [], []
        for j in range(nseg):
            sj = self._s[self._seg == j]
            inner = (seg_p == j) & (self._seg[1:] == j)  # the pilot intervals of segment j
            # inside the segment, a third of the points evenly in its own parameter too: where
            # the path barely turns per unit of it (a rest end), the map from arc length back to
            # the parameter needs them
            local = mu[inner] / max(mu[inner].sum(), 1e-300)
            cum = np.concatenate(
                [[0.0], np.cumsum((2.0 * local + np.diff(sj) / (sj[-1] - sj[0])) / 3.0)]
            )
            if counts[j] == 1 or cum[-1] <= 0:
                pts = np.array([knots[j]])
            else:
                targets = np.linspace(0.0, cum[-1], counts[j] + 1)[:-1]
                pts = np.interp(targets, cum, sj)
                pts[0] = knots[j]
            inside = self.cusps[(self.cusps > knots[j]) & (self.cusps < knots[j + 1])]
            pts = _thin(np.unique(np.concatenate([pts, inside])), knots[j + 1], inside)
            out_s.append(pts)
            out_seg.append(np.full(len(pts), j))
        out_s.append(knots[-1:])
        out_seg.append(np.array([nseg - 1]))
        return np.concatenate(out_s), np.concatenate(out_seg)

    def grid_geometry(self, s, seg):
        """The combined speed :math:`\\sigma_s` and every channel's geometry at grid points
        ``s`` (``seg``: the segment of the interval that starts at each), one-sided at knots,
        and at the middle of every interval (in the curve's parameter): one evaluation.

        Returns
        -------
        speed_right, speed_left : ndarray, shape (m,)
            One-sided speeds (they differ at knots only).
        geometry : list of GridGeometry, one per channel
        speed_mid : ndarray, shape (m - 1,)
        mids : list of PointGeometry, one per channel
        """
        m = len(s)
        at = np.flatnonzero(np.isin(s, self.knots[1:]))  # interior knots and the end
        seg_l = np.searchsorted(self.knots, s[at], side="left") - 1
        pts = np.concatenate([s, s[at], 0.5 * (s[:-1] + s[1:])])
        segs = np.concatenate([seg, seg_l, seg[:-1]])
        left = np.zeros(len(pts), bool)
        left[m : m + at.size] = True
        speed, geo = self._local(pts, segs, left)
        speed_r = speed[:m]
        speed_l = speed_r.copy()
        speed_l[at] = speed[m : m + at.size]
        speed_l[0] = speed_r[0]
        out, mids = [], []
        for w, a in geo:
            wl, al = w[:m].copy(), a[:m].copy()
            wl[at], al[at] = w[m : m + at.size], a[m : m + at.size]
            out.append(GridGeometry(w_right=w[:m], a_right=a[:m], w_left=wl, a_left=al))
            mids.append(PointGeometry(w=w[m + at.size :], a=a[m + at.size :]))
        return speed_r, speed_l, out, speed[m + at.size :], mids

    def speed(self, s, seg):
        """The combined speed :math:`\\sigma_s` at ``s`` on segments ``seg``."""
        return self._speed_and_direction(np.asarray(s, float), np.asarray(seg, int))[0]

    def speed_and_slope(self, s, seg):
        """:math:`\\sigma_s` and :math:`\\sigma_{ss}` at ``s`` on ``seg`` (where the speed
        vanishes, :math:`\\sigma_{ss}` is the norm of the second derivative: the one-sided
        limit of the first's growth)."""
        s, seg = np.asarray(s, float), np.asarray(seg, int)
        v1, v2 = channel_rates_both(self.channels, s, seg, self.knots)
        V1, V2 = _stack(self.channels, v1), _stack(self.channels, v2)
        sp = np.linalg.norm(V1, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(
                sp > 0,
                np.einsum("ij,ij->i", V1, V2) / np.where(sp > 0, sp, 1),
                np.linalg.norm(V2, axis=-1),
            )
        return sp, slope

    def unit_rates(self, s, seg, side="right"):
        """Per channel ``(w_sigma, a_sigma)`` at points ``s`` on segments ``seg``."""
        return self._local(np.asarray(s, float), np.asarray(seg, int), side)[1]

    def _local(self, s, seg, side):
        """The combined speed at ``s`` on ``seg``, and per channel ``(w_sigma, a_sigma)``
        there; where the speed vanishes, the geometry a little inside (:data:`NUDGE`) to the
        ``side`` (``"right"``, ``"left"``, or per point a bool array: True for the left)."""
        s = np.asarray(s, float)
        width = np.diff(self.knots)[seg]
        v1, v2 = channel_rates_both(self.channels, s, seg, self.knots)
        speed = np.linalg.norm(_stack(self.channels, v1), axis=-1)
        scale = np.maximum(self.segment_lengths[seg] / width, 1e-300)
        small = speed <= 1e-9 * scale
        if small.any():
            # inside the segment: to the given side, or to the other at the segment's own end
            # (the right of a segment's last point is outside it: c2's direction there, at
            # its rest end, was rounding noise, its components 1.36 times a per-axis limit)
            if isinstance(side, str):
                sign = 1.0 if side == "right" else -1.0
            else:
                sign = np.where(np.asarray(side)[small], -1.0, 1.0)
            step = sign * NUDGE * width[small]
            lo, hi = self.knots[seg[small]], self.knots[seg[small] + 1]
            at = s[small] + step
            at = np.where((at > hi) | (at < lo), s[small] - step, at)
            at = np.clip(at, lo, hi)
            n1, n2 = channel_rates_both(self.channels, at, seg[small], self.knots)
            for v, n in zip(v1 + v2, n1 + n2, strict=True):
                v[small] = n
        V1, V2 = _stack(self.channels, v1), _stack(self.channels, v2)
        sp_at = np.linalg.norm(V1, axis=-1)
        moving = sp_at > 0
        sp = np.where(moving, sp_at, 1.0)
        sig_ss = np.einsum("ij,ij->i", V1, V2) / sp
        out = []
        # where the speed vanishes (a rest end, a cusp) the curvature of the point a little
        # inside is rounding over a vanishing speed squared (1e19 /rad at c2's rest end, read
        # as 6,000 rad/s^2 where the motion's speed is 1e-8 short of its stop); the motion
        # is at rest there, and its curvature term vanishes with its speed: taken as 0
        curved = moving & ~small
        for w, a in zip(v1, v2, strict=True):
            w_sig = w / sp[:, None]
            a_sig = (a - w_sig * sig_ss[:, None]) / (sp**2)[:, None]
            out.append(
                (np.where(moving[:, None], w_sig, 0.0), np.where(curved[:, None], a_sig, 0.0))
            )
        return speed, out


def _thin(pts, end, keep):
    """A segment's grid points (from its start, which stays, to before ``end``) without
    those closer to the point before them, or to ``end``, than a grid interval can be cut
    (:meth:`~quatplan.timing.grid.Grid.room`: 1e-12 of the parameter's size), except
    ``keep`` (the cusps). Where the pilot bisected a sharp turn to the last bit of the
    parameter (squad_timed in a segment far shorter than the time at which it starts), the
    geometry at such points is the rounding of the parameter, not the path's."""
    tol = 1e-12 * max(abs(pts[0]), abs(end))
    gap = np.diff(np.append(pts, end))
    ok = np.r_[True, gap[:-1] > tol] & (end - pts > tol)
    ok[0] = True
    ok |= np.isin(pts, keep)
    return pts[ok]


def _alive(speed, s, seg, knots):
    """Pilot samples whose direction of travel counts: at a segment's ends (where the speed
    may vanish, a rest end, and the direction is rounding noise that would move the grid with
    the last bits of another CPU) a speed above 1e-9 of the segment's highest; inside it, above
    1e-12 (a near-cusp of c2's, where the speed falls far below 1e-9 of the segment's peak
    between two samples and the path reverses there: its direction is still good, and its turn
    is a stop)."""
    top = np.maximum.reduceat(speed, np.flatnonzero(np.r_[True, seg[1:] != seg[:-1]]))
    end = (s == knots[seg]) | (s == knots[np.minimum(seg + 1, len(knots) - 1)])
    return speed > np.where(end, 1e-9, 1e-12) * top[seg]
