r"""Where a curve leaves a held pose, and where it swings away between two keys.

A *hold* is two consecutive keys that are the same pose, within a hold tolerance (by default the
curve's own, ``"c2"``'s ``hold_tol``, else :data:`quatplan.HOLD_TOL`): :func:`hold_excursions`
measures how far the curve leaves the held pose inside the segment between them. A *swing* is a
segment (not a hold) along which the curve goes farther from both of its keys than they are from
each other: :func:`segment_swings` finds them. Both give :class:`HoldExcursion` records, and
:func:`quatplan.knot_smoothness` reports the holds beside its knots.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ._curve import Curve

from ._algebra import HOLD_TOL, _rotation_angle
from ._curve import as_curve
from .validation import check_positive

#: Samples per held segment when measuring how far a method leaves the held pose.
HOLD_SAMPLES = 257


@dataclass(frozen=True)
class HoldExcursion:
    """How far a curve leaves a held pose (two consecutive equal keys) inside that segment."""

    segment: int  # the held segment: keys[segment] and keys[segment + 1] within a hold
    u_start: float
    u_end: float
    max_angle: float  # rad: the largest rotation away from the held pose inside the segment
    at: float  # the parameter where it is largest
    step: float = 0.0  # rad: how far apart the two keys are (0: an exact repeat)

    @property
    def max_angle_deg(self) -> float:
        return float(np.degrees(self.max_angle))


def _curve_and_steps(keys, method, times, hold_tol, options):
    """The curve, its hold tolerance (the given one, the curve's own, else HOLD_TOL) and the
    rotation angle of every step between consecutive keys."""
    curve = as_curve(keys, method, times, **options)
    tol = (
        getattr(curve, "hold_tol", HOLD_TOL)
        if hold_tol is None
        else check_positive(hold_tol, "hold_tol", minimum=0.0)
    )
    k = curve.keys
    return curve, tol, _rotation_angle(k[:-1], k[1:])


def _excursions(curve, segments, steps, samples: int) -> list:
    """For each of ``segments``, the largest angle of the curve inside it to the nearer of its
    two keys, where it is, and the keys' own distance: HoldExcursion records. Sampled at
    ``samples`` points of each segment (ends included), a bounded number of samples at a
    time; a loop over those blocks and over the records, not over samples."""
    k, knots = curve.keys, curve.knots
    h = np.linspace(0.0, 1.0, samples)
    worst = np.zeros(len(segments))
    where = np.zeros(len(segments), int)
    per_block = max(1, 2_000_000 // samples)
    for lo in range(0, len(segments), per_block):
        seg = segments[lo : lo + per_block]
        i = np.repeat(seg, samples)
        q = curve.on_segments(i, np.tile(h, seg.size), 0)
        away = np.minimum(_rotation_angle(q, k[i]), _rotation_angle(q, k[i + 1]))
        away = away.reshape(seg.size, samples)
        worst[lo : lo + seg.size], where[lo : lo + seg.size] = away.max(axis=1), away.argmax(axis=1)
    return [
        HoldExcursion(
            segment=int(j),
            u_start=float(knots[j]),
            u_end=float(knots[j + 1]),
            max_angle=float(a),
            at=float(knots[j] + h[w] * (knots[j + 1] - knots[j])),
            step=float(steps[j]),
        )
        for j, a, w in zip(segments, worst, where, strict=True)
    ]


def hold_excursions(
    keys: ArrayLike | Curve,
    method: str | None = None,
    *,
    times: ArrayLike | None = None,
    samples: int = HOLD_SAMPLES,
    hold_tol: float | None = None,
    **options,
) -> list:
    """Where two consecutive keys are the same pose (within ``hold_tol`` rad: by default the
    curve's own, ``"c2"``'s ``hold_tol``, else :data:`quatplan.HOLD_TOL`, 0.001 deg), how far
    the curve leaves those poses inside the segment between them (the angle to the nearer of
    the two).

    SLERP stays still (0); ``"c2"`` too (it stops at both keys); SQUAD and the splines move,
    because their tangents at the two keys come from the neighbouring segments.

    Returns
    -------
    list of HoldExcursion
    """
    curve, tol, steps = _curve_and_steps(keys, method, times, hold_tol, options)
    return _excursions(curve, np.flatnonzero(steps <= tol), steps, samples)


#: Samples per segment when looking for swings (:func:`segment_swings`).
SWING_SAMPLES = 17


def segment_swings(
    keys: ArrayLike | Curve,
    method: str | None = None,
    *,
    times: ArrayLike | None = None,
    samples: int = SWING_SAMPLES,
    hold_tol: float | None = None,
    **options,
) -> list:
    """The segments (not holds) along which the curve goes farther from both of its keys than
    they are from each other, a detour SLERP never makes (``"c2"`` swings 22.4 deg away
    between two poses 1 deg apart, on KUKA rows 90,0,0 / 91,0,0 between 0,0,0 and 0,0,45).

    Returns
    -------
    list of HoldExcursion
        One per such segment: ``max_angle`` is the largest angle to the nearer key, ``step``
        the angle between the keys. Holds (keys within ``hold_tol``, as in
        :func:`hold_excursions`) are left to that function.
    """
    check_positive(samples, "samples", integer=True, minimum=2)
    curve, tol, steps = _curve_and_steps(keys, method, times, hold_tol, options)
    moving = np.flatnonzero(steps > tol)
    return [x for x in _excursions(curve, moving, steps, samples) if x.max_angle > x.step]
