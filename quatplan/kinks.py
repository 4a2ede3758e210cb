r"""The kinds of a path's knots: where a motion along it must stop, and where only its speed
jumps.

At a knot a path has two one-sided velocities: that of the segment that ends there (``left``)
and that of the one that starts there (``right``). :func:`knot_kinds` sorts each knot into one
of :data:`KINDS` by one rule:

- ``"rest"``: both sides are at rest (``"c2"`` at the keys of a hold): the motion is stopped
  there already;
- ``"corner"``: the direction of travel jumps: the two directions differ by more than
  :data:`KINK_ANGLE`, or one side is at rest and the other is not. A motion along the path
  must stop there (or its velocity jumps: an impulse of acceleration);
- ``"speed jump"``: the velocity jumps (the knot is not C1) but not its direction: only the
  speed jumps (SQUAD at uneven key times), so a motion timed along the path passes the knot;
- ``"smooth"``: the velocity is continuous (C1).

A side is at rest where its speed is at most :data:`REST_RTOL` of the knot's larger one-sided
speed: relative to the knot's own rates, not to the path's peak, so a knot of a slow stretch is
judged as one of a fast stretch is; and, where the caller knows the level of rounding of its
rates (``floor``), where the speed is at or below it.

Two callers, one rule; each says what the two sides of its knots are:

- :func:`quatplan.knot_smoothness` gives each knot its kind (:attr:`KnotSmoothness.kind
  <quatplan.KnotSmoothness>`) from the knot's one-sided angular velocities and its C1
  verdict; :attr:`quatplan.SmoothnessReport.corners` and
  :attr:`~quatplan.SmoothnessReport.speed_jumps` list the kinks of each kind;
- :func:`quatplan.time_optimal` stops at the corners of its path
  (:class:`quatplan.timing.PathGeometry`), judged on the directions of travel either side of
  each knot, through any stretch that does not move (a held pose), and, where a side's speed
  vanishes, a little inside that side's segment (its limit direction); it gives no C1 verdict:
  it retimes the speed, so a knot whose direction is continuous is passed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

#: A knot where the direction of travel jumps by more than this angle (rad) is a corner: a
#: motion along the path stops there.
KINK_ANGLE = 1e-6
#: A side of a knot whose speed is at most this fraction of the knot's larger one-sided speed
#: is at rest.
REST_RTOL = 1e-6
#: The kinds of knots, from :func:`knot_kinds`.
KINDS = ("smooth", "speed jump", "corner", "rest")


def direction_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles (rad) between the rows of ``a`` and ``b`` (vectors of any dimension, the
    directions of travel of a path's channels stacked), ``2 atan2(|a' - b'|, |a' + b'|)`` of
    the unit vectors (accurate near 0 and pi); 0 where either is zero. No validation."""
    na, nb = np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1)
    ok = (na > 0) & (nb > 0)
    ua = a / np.where(ok, na, 1.0)[..., None]
    ub = b / np.where(ok, nb, 1.0)[..., None]
    ang = 2.0 * np.arctan2(np.linalg.norm(ua - ub, axis=-1), np.linalg.norm(ua + ub, axis=-1))
    return np.where(ok, ang, 0.0)


def knot_kinds(
    left: ArrayLike, right: ArrayLike, c1: ArrayLike | None = None, floor: float = 0.0
) -> np.ndarray:
    """The kind of each knot (one of :data:`KINDS`; see the module docstring for the rule).

    Parameters
    ----------
    left, right : array-like, shape (m, d)
        The one-sided velocities (or directions of travel) at ``m`` knots: of the segment
        that ends at each (``left``) and of the one that starts there (``right``); any
        dimension ``d`` (3 for an angular velocity, 6 for a tool path's two channels).
    c1 : array-like of bool, shape (m,), optional
        Which knots' velocity is continuous (:attr:`quatplan.KnotSmoothness.c1`): those are
        ``"smooth"`` (or ``"rest"``), the others a ``"corner"`` or a ``"speed jump"``. Without
        it only the directions are judged: a knot is a ``"corner"``, ``"rest"`` or
        ``"smooth"`` (its direction continuous), as a timing along the path, which sets the
        speed itself, asks.
    floor : float or array-like, shape (m,), default 0
        Speeds at or below this are at rest too: the rounding of the rates (the knot reports
        pass :data:`quatplan.smoothness.ROUNDING_OMEGA` over the shorter interval beside each
        knot, so that SQUAD going out and back through a key, its speed rounding on one side
        and 0 on the other, is at rest there).

    Returns
    -------
    ndarray of str, shape (m,)

    Examples
    --------
    >>> import quatplan as qp
    >>> qp.knot_kinds([[1, 0, 0], [1, 0, 0], [1, 0, 0], [0, 0, 0]],
    ...               [[0, 1, 0], [2, 0, 0], [1, 0, 0], [0, 0, 0]], c1=[False, False, True, True])
    array(['corner', 'speed jump', 'smooth', 'rest'], dtype='<U10')
    """
    left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
    if left.ndim != 2 or left.shape != right.shape:
        raise ValueError(
            f"Expected left and right to be (m, d) arrays of one shape, got {left.shape} "
            f"and {right.shape}"
        )
    nl, nr = np.linalg.norm(left, axis=-1), np.linalg.norm(right, axis=-1)
    top = np.maximum(nl, nr)
    floor = np.maximum(REST_RTOL * top, floor)
    rest_l, rest_r = nl <= floor, nr <= floor
    turns = direction_angle(left, right) > KINK_ANGLE
    corner = (rest_l != rest_r) | (~rest_l & ~rest_r & turns)
    if c1 is None:
        kinds = np.where(corner, "corner", "smooth")
    else:
        c1 = np.asarray(c1, dtype=bool)
        if c1.shape != nl.shape:
            raise ValueError(f"Expected c1 to have shape {nl.shape}, got {c1.shape}")
        kinds = np.where(c1, "smooth", np.where(corner, "corner", "speed jump"))
    return np.where(rest_l & rest_r, "rest", kinds).astype("<U10")
