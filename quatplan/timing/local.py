"""The local rounds of the refinement: a grid halved where the motion on it exceeds a limit,
switches, changes speed fast, turns sharply or bends a channel's share of the speed, until the
motion is within every limit to :data:`LIMIT_TOL` (:func:`_within`); intervals too short to
halve are slowed inside themselves (:class:`~quatplan.timing.stages.Caps`), and what is left
is taken out by stretching the time."""

from __future__ import annotations

import numpy as np

from .grid import Grid
from .stages import SHARP_TURN, Caps, Stages

#: The motion is within every limit to this time factor (an acceleration within twice this,
#: relative): intervals beyond it are halved (up to LOCAL_ROUNDS times), and what is left is
#: taken out by stretching the time.
LIMIT_TOL = 2.5e-4
LOCAL_ROUNDS = 24
#: Intervals shorter than this fraction of the path's arc length are not halved for the change
#: of the speed across them (beside a rest, where x grows from 0): the time the motion spends
#: in them is of the order of the square root of their length.
TINY_ARC = 1e-13
#: Across an interval that neither starts nor ends at rest, x changes by at most this factor.
X_RATIO = 2.5


def _within(curve, grid: Grid, limits, rtol, caps: Caps, bound: int):
    """The stages on a grid whose intervals have been halved where the motion exceeds a limit
    by more than LIMIT_TOL, turns sharply, switches or changes speed fast (or, where an
    interval is too short to halve, slowed inside itself: ``caps`` is tightened in place);
    returns (stages, motion, time stretch): 1 if within LIMIT_TOL, else (after LOCAL_ROUNDS
    rounds, or when the rounds stall or most of the grid cannot be cut) the factor that takes
    out what is left. The rounds do not grow the grid past ``bound`` intervals."""
    history = []
    for _ in range(LOCAL_ROUNDS):
        st = Stages(grid, limits, caps)
        motion = st.motion(curve, grid.path, limits)
        factor = st.excess(motion, limits)
        worst = float(factor.max(initial=1.0))
        history.append((len(st.s), worst))
        room = st.grid_.room()
        if _stalled(history) or room.mean() < 0.5:
            # (a grid most of whose intervals are too short to halve is as fine as the
            # curve's parameter allows)
            break
        stuck = np.flatnonzero((factor > 1.0 + LIMIT_TOL) & ~room)
        if stuck.size:
            # a little more than the factor, so that the next round is within
            caps.tighten(st.s[stuck], factor[stuck] * (1.0 + 0.5 * LIMIT_TOL))
        allowed, turn, cuts = _cuts(st, motion, rtol, room, grid.path.length)
        if worst <= 1.0 + LIMIT_TOL and not any(mask.any() for mask in cuts):
            return st, motion, 1.0
        pieces = _pieces(st, motion, factor, allowed, turn, *cuts)
        graded = _graded(st, factor, pieces, room)
        # (and the equal parts of a graded interval twice as many: the part next to the
        # graded one held the next round's excess, squad_timed on the seam 0.035%)
        pieces = np.where(graded != 0, 2 * pieces, pieces)
        if len(st.s) + int(pieces.sum()) - len(pieces) + int(np.abs(graded).sum()) > bound:
            # the grid does not grow past the refinement's own bound: a c2 tool path through
            # 1e-7 s intervals that detours by 1e13 rad split into 850,000 intervals (23 GB)
            # before this; what is left is taken out by stretching
            break
        grid = st.grid_.split(pieces, graded)
        if grid is st.grid_ and not stuck.size:  # nothing left to cut, nor to slow
            break
    return st, motion, (worst if worst > 1.0 + LIMIT_TOL else 1.0)


def _cuts(st, motion, rtol, room, length):
    """``(allowed, turn, (switching, uneven, sharp, bent))``: the time an interval where the
    motion switches may hold, the turn of every interval with room to halve, and the intervals
    (with room) to cut for a reason other than an excess: a switch longer than that, a fast
    change of the speed, a sharp turn, a bend of a channel's share of the speed."""
    # an interval where the motion switches (from a limit to cruising, say) holds an error
    # of up to its own duration: halved until the switches together hold at most a
    # quarter of rtol
    allowed = 0.25 * rtol * motion._t[-1] / max(1, int(st.transition.sum()))
    switching = st.transition & (motion._dt > allowed) & room
    # an interval over which the speed changes by a large factor (beside a rest, where
    # x grows from 0 as the arc length) holds a time law that its 9 nodes do not follow
    # to 1e-6: halved until x changes by at most X_RATIO across every interval that does
    # not start or end at rest
    lo_x, hi_x = np.minimum(st.x[:-1], st.x[1:]), np.maximum(st.x[:-1], st.x[1:])
    uneven = (lo_x > 0) & (hi_x > X_RATIO * lo_x) & (st.delta > TINY_ARC * length) & room
    # (beside a rest where x grows as a power of the arc length above 1.3, x changes
    # by the same factor across the interval next to it however short: halving it again
    # and again, c2's cusp on six poses from 1 us to 1000 s stalled the rounds and was
    # stretched; where those intervals hold a negligible time, a quarter of rtol, they stay)
    if uneven.any():
        budget = 0.25 * rtol * motion._t[-1] / int(uneven.sum())
        uneven &= motion._dt > budget
    # an interval across which the path turns sharply where its curvature is a good part
    # of an acceleration limit: the geometry inside it, interpolated from its ends and
    # its middle, is not what the check needs (SQUAD on 200 random keys: an interval that
    # turned by 1.9 rad, its curvature peaking at 29 /rad between 17 and 11 at its nodes,
    # hid an acceleration 64% over the limit): halved until it turns by SHARP_TURN at most
    turn = st.turn * room
    sharp = turn > SHARP_TURN
    # (a tool path) an interval inside which a channel's share of the speed bends where
    # it nears its velocity limit: halved until the bend is within a limit's tolerance
    bent = (st.bend > LIMIT_TOL) & room
    return allowed, turn, (switching, uneven, sharp, bent)


def _pieces(st, motion, factor, allowed, turn, switching, uneven, sharp, bent):
    """How many parts to cut each interval into, as many as its error needs, at most 16 at a
    time: an excess falls as the square of the interval's length where the motion rides a
    limit, a switch's error as its length."""
    with np.errstate(divide="ignore", invalid="ignore"):
        need = np.maximum(
            np.where(
                factor > 1.0 + 0.5 * LIMIT_TOL, np.sqrt((factor - 1.0) / (0.5 * LIMIT_TOL)), 1.0
            ),
            np.where(switching, motion._dt / allowed, 1.0),
        )
    need = np.where(uneven, np.maximum(need, 2.0), need)
    need = np.where(sharp, np.maximum(need, turn / SHARP_TURN), need)
    need = np.where(bent, np.maximum(need, np.sqrt(st.bend / LIMIT_TOL)), need)
    return np.clip(np.ceil(need), 1, 16).astype(int)


def _graded(st, factor, pieces, room):
    """Per interval, how many more times to halve its part beside a point where the motion
    meets an acceleration limit's speed (:attr:`Stages.touch`), towards that point, where it
    exceeds a limit: > 0 at its start, < 0 at its end, else 0. There the path acceleration
    the limit allows grows as the square root of the distance (a sharp turn at a knot: the
    speed the limit allows jumps up past it), a law no cubic follows: the excess of the part
    beside it falls as its length, not as its square (squad_timed on the seam: 4.4%, 0.37%,
    0.063% after cuts into 16, 6 and 3), and a grid graded towards the point takes it out in
    one round."""
    over = (factor > 1.0 + 0.5 * LIMIT_TOL) & room
    t0 = st.touch[:-1] & over
    t1 = st.touch[1:] & over & ~t0
    with np.errstate(divide="ignore", invalid="ignore"):
        first = (factor - 1.0) / pieces  # the excess of the part beside it, at first order
        levels = np.ceil(np.log2(np.maximum(first / (0.5 * LIMIT_TOL), 1.0)))
    levels = np.clip(np.where(np.isfinite(levels), levels, 0), 0, 20).astype(int)
    return np.where(t0, levels, np.where(t1, -levels, 0))


def _stalled(history, rounds: int = 4) -> bool:
    """Whether the last ``rounds`` rounds of :func:`_within` neither grew the grid by 1% nor
    brought the excess down by a tenth of itself: where a path turns below the rounding of
    its parameter (c2's swing through a 3e-7 s interval at 84 s: 50,000 intervals, 49,000
    too short to halve, 4 s a round) more rounds would not help; what is left is taken out
    by stretching the time."""
    if len(history) <= rounds:
        return False
    (n0, w0), (n1, w1) = history[-rounds - 1], history[-1]
    return n1 < 1.01 * n0 and (w1 - 1.0) > 0.9 * (w0 - 1.0)
