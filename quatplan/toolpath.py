r"""The whole tool pose: a position curve beside the orientation curve, on the same knots.

:class:`ToolPath` pairs a :class:`quatplan.Curve` through key orientations with a curve through
key positions of the tool centre point (TCP). Both are functions of the same parameter (``u = i``
at key ``i``, or the key times), so the pose at ``u`` is ``(path.position(u),
path.orientation(u))`` and :func:`quatplan.time_optimal` times the two together.

Each orientation method has a natural position counterpart, the same construction in
:math:`\mathbb{R}^3` (every one exact at the keys, each segment a polynomial in its local
parameter ``h`` in [0, 1]):

=================  ======================  ====================================================
method             position (``position``)  the construction
=================  ======================  ====================================================
``slerp``          ``"linear"``            straight segments (C0: SLERP's corners are the
                                           path's corners)
``squad``          ``"catmull_rom"``       eq. (9) with straight-line interpolation for SLERP:
                                           the cubic Hermite with tangent
                                           :math:`(d_{k-1} + d_k)/2` per unit of ``h`` at key
                                           ``k`` (:math:`d_k` the chords), the chord at the
                                           ends (the paper's :math:`S_0 = Q_0`); C1 in ``h``
``squad_timed``    ``"catmull_rom_timed"``  the non-uniform Catmull-Rom tangent
                                           :math:`(d_{k-1} + d_k)/(\Delta t_{k-1} + \Delta
                                           t_k)`, chord rates at the ends; C1 in time
``spline``         ``"chord_ends"``        the C2 cubic spline whose end slopes are the end
                                           chords' rates (scipy's ``RotationSpline`` fixes its
                                           end rates the same way)
``c2``             ``"c2"``                the same steps as the orientation: the cubic
                                           spline's rates and accelerations at the keys (zero
                                           at the ends for ``ends="rest"``, natural end rows
                                           for ``"natural"``), a quintic Hermite per segment;
                                           with ``holds="stop"`` the position stops at both
                                           keys of a held position (:attr:`ToolPath.hold_length`)
``log_bspline``    ``"natural"`` /         the cubic spline through the positions with the
                   ``"repeated"``          orientation's end conditions (``ends``)
=================  ======================  ====================================================

``position=`` names another of these for any method. Rates are per unit of the curve
parameter (per second with key times), in the positions' own length unit.
"""

from __future__ import annotations

import copy

import numpy as np
from numpy.typing import ArrayLike

from ._c2 import _knot_rates, hermite_quintics, quintic_values
from ._curve import Curve, blocks
from ._spline import slope_system
from .validation import as_float_array, check_choice, check_positive

#: The position curve of each method (:data:`POSITION_KINDS` names them all).
COUNTERPARTS = {
    "slerp": "linear",
    "squad": "catmull_rom",
    "squad_timed": "catmull_rom_timed",
    "spline": "chord_ends",
    "c2": "c2",
    "log_bspline": "natural",
}
#: The position curve of a method that has no counterpart above (a method added to the
#: registry): a curve as smooth as its orientation guarantees (its ``continuity``).
BY_CONTINUITY = {"C0": "linear", "C1": "catmull_rom_timed", "C2": "natural"}
POSITION_KINDS = (
    "linear",
    "catmull_rom",
    "catmull_rom_timed",
    "chord_ends",
    "natural",
    "repeated",
    "c2",
)
#: Two consecutive key positions closer than this fraction of the largest step between keys
#: are a held position (for ``position="c2"`` with ``holds="stop"``): rounding, not motion.
HOLD_FRACTION = 1e-9


def _cubic_coefficients(p, start, end):
    """:func:`quatplan._c2.hermite_quintics`' two forms of the cubic Hermite segments through
    ``p`` (n, 3) with slopes ``start`` and ``end`` (n - 1, 3) per unit of ``h`` at each
    segment's ends (their powers of 4 and 5 zero)."""
    d = p[1:] - p[:-1]

    def powers(d, m0, m1):
        c = np.zeros((len(d), 6, 3))
        c[:, 1], c[:, 2], c[:, 3] = m0, 3.0 * d - 2.0 * m0 - m1, m0 + m1 - 2.0 * d
        return c

    return powers(d, start, end), powers(-d, -end, -start)


def _spline_slopes(p, dt, ends):
    """Slopes (n, 3) per unit of the parameter at the keys of the C2 cubic spline through
    ``p``: end rows fixing the end chords' rates (``"chord_ends"``), zero second derivative
    (``"natural"``) or the repeated end control points of :mod:`quatplan._log_bspline`."""
    from scipy.linalg import solve_banded

    s = (p[1:] - p[:-1]) / dt[:, None]
    ab, rhs = slope_system(s, dt)
    if ends == "chord_ends":
        ab[1, 0] = ab[1, -1] = 1.0
        rhs[0], rhs[-1] = s[0], s[-1]
    else:
        main = 2.0 if ends == "natural" else 3.0
        ab[1, 0], ab[0, 1], rhs[0] = main, 1.0, 3.0 * s[0]
        ab[1, -1], ab[2, -2], rhs[-1] = main, 1.0, 3.0 * s[-1]
    return solve_banded((1, 1), ab, rhs)


def position_coefficients(p, dt, kind, *, ends="rest", holds="stop", hold_length=0.0):
    """Each segment's polynomial of the position curve ``kind`` through ``p`` (n, 3) at knot
    intervals ``dt`` (n - 1,), as the change from its start key in powers of ``h`` and from
    its end key in powers of ``1 - h`` (:func:`quatplan._c2.hermite_quintics`: accurate near
    both ends, a rest end's zero rates exactly zero); ``ends``, ``holds`` and
    ``hold_length`` for ``kind="c2"``. No validation."""
    d = p[1:] - p[:-1]
    w = dt[:, None]
    if kind == "linear":
        return _cubic_coefficients(p, d, d)
    if kind in ("catmull_rom", "catmull_rom_timed"):
        tangent = np.empty_like(p)  # per unit of h (plain) or of time (timed)
        if kind == "catmull_rom":
            tangent[0], tangent[-1] = d[0], d[-1]
            tangent[1:-1] = 0.5 * (d[:-1] + d[1:])
            return _cubic_coefficients(p, tangent[:-1], tangent[1:])
        tangent[0], tangent[-1] = d[0] / dt[0], d[-1] / dt[-1]
        tangent[1:-1] = (d[:-1] + d[1:]) / (dt[:-1] + dt[1:])[:, None]
        return _cubic_coefficients(p, w * tangent[:-1], w * tangent[1:])
    if kind in ("chord_ends", "natural", "repeated"):
        m = _spline_slopes(p, dt, kind)
        return _cubic_coefficients(p, w * m[:-1], w * m[1:])
    stops = None
    if holds == "stop":
        held = np.linalg.norm(d, axis=1) <= hold_length
        stops = np.zeros(len(p), dtype=bool)
        stops[:-1] |= held
        stops[1:] |= held
    m, acc = _knot_rates(d / w, dt, ends, stops)
    return hermite_quintics(w * m[:-1], w**2 * acc[:-1], d, w * m[1:], w**2 * acc[1:])


class ToolPath:
    r"""Positions and orientations through key poses, on the same knots.

    Parameters
    ----------
    positions : array-like, shape (n, 3)
        Key positions of the tool centre point, in any length unit (the rates are in it).
    keys : array-like, shape (n, 4)
        Key quaternions ``(w, x, y, z)``, as for :class:`quatplan.Curve`.
    method : str, default "c2"
        The orientation's method (a name in :data:`quatplan.METHODS`).
    times : array-like, shape (n,), optional
        Key times; without them key ``i`` sits at ``u = i``.
    position : str, optional
        The position curve (:data:`POSITION_KINDS`); default the method's counterpart
        (module docstring): for ``c2`` and ``log_bspline`` with their ``ends`` option.
    hold_length : float, optional
        For ``position="c2"`` with ``holds="stop"``: consecutive key positions at most this far
        apart are a hold, where the position stops. Default :data:`HOLD_FRACTION` of the
        largest step between keys (repeats up to rounding).
    **options
        The orientation method's options (``ends``, ``holds``, ``shortest_path``, ...).

    Attributes
    ----------
    orientation : quatplan.Curve
        The orientation curve of the keys.
    positions : ndarray, shape (n, 3)
        The key positions, read-only.
    position_kind : str
    knots, domain, dt, times, method
        As the orientation curve's.

    Examples
    --------
    >>> import numpy as np, quatplan as qp
    >>> keys = np.array([[1.0, 0, 0, 0], qp.from_axis_angle((0, 0, 1), np.pi / 2)])
    >>> path = qp.ToolPath([[0, 0, 0], [100.0, 0, 0]], keys, "slerp")
    >>> path.position(0.25).tolist(), path.position(0.25, 1).tolist()
    ([25.0, 0.0, 0.0], [100.0, 0.0, 0.0])
    """

    def __init__(
        self,
        positions: ArrayLike,
        keys: ArrayLike,
        method: str = "c2",
        times: ArrayLike | None = None,
        *,
        position: str | None = None,
        hold_length: float | None = None,
        **options,
    ) -> None:
        self.orientation = Curve(keys, method, times, **options)
        o = self.orientation
        p = as_float_array(positions, "positions", last=3)
        if p.ndim != 2 or len(p) != o.n_keys:
            raise ValueError(
                f"Expected positions of shape ({o.n_keys}, 3), one per key, got {p.shape}"
            )
        self.method = o.method
        self.position_kind = check_choice(
            self._default_kind() if position is None else position, "position", POSITION_KINDS
        )
        step = float(np.linalg.norm(np.diff(p, axis=0), axis=1).max())
        self.hold_length = (
            HOLD_FRACTION * step
            if hold_length is None
            else check_positive(hold_length, "hold_length", minimum=0.0)
        )
        p = p.copy()
        p.setflags(write=False)
        self.positions = p
        self.knots, self.domain, self.dt, self.times = o.knots, o.domain, o.dt, o.times
        self._steps = np.ascontiguousarray(np.diff(p, axis=0))
        self._coef, self._coef_end = position_coefficients(
            p,
            o.dt,
            self.position_kind,
            ends=getattr(o, "ends", "rest") if o.method == "c2" else "rest",
            holds=getattr(o, "holds", "pass"),
            hold_length=self.hold_length,
        )
        self._inv_dt = 1.0 / o.dt

    def _default_kind(self):
        o = self.orientation
        if o.method == "log_bspline":
            return o.ends
        if o.method not in COUNTERPARTS:
            return BY_CONTINUITY[o.continuity]
        return COUNTERPARTS[o.method]

    def with_orientation_held(self) -> ToolPath:
        """The same position curve with the orientation held at the first key throughout (a
        SLERP through equal keys: rates exactly zero): the TCP's path alone, for timing it
        without the orientation (:func:`quatplan.tool_timing.time_tool`)."""
        o = self.orientation
        held = copy.copy(self)
        held.orientation = Curve(np.tile(o.keys[0], (o.n_keys, 1)), "slerp", o.times)
        held.method = "slerp"
        return held

    @property
    def n_keys(self) -> int:
        return self.orientation.n_keys

    def position(self, u: ArrayLike, order: int = 0, side: str = "right") -> np.ndarray:
        """The position (``order=0``), velocity (1) or acceleration (2) at parameters ``u``,
        per unit of the parameter; one-sided at a knot by ``side`` as for
        :class:`quatplan.Curve`. Returns shape ``u.shape + (3,)``."""
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"Expected order to be 0, 1 or 2, got {order!r}")
        check_choice(side, "side", ("right", "left"))
        u = self.orientation.check_parameter(u)
        flat = u.ravel()
        out = np.empty(flat.shape + (3,))
        for sl in blocks(flat.size):
            i, h = self.orientation.locate(flat[sl], side)
            out[sl] = self.on_segments(i, h, order)
        return out.reshape(u.shape + (3,))

    def on_segments(self, i: np.ndarray, h: np.ndarray, order: int = 0) -> np.ndarray:
        """As :meth:`position` on explicit segments ``i`` at local ``h`` in [0, 1] (``h = 1``
        on segment ``k - 1`` is the left-sided value at knot ``k``). No validation."""
        change = quintic_values(self._coef, self._coef_end, self._steps, i, h, order)
        if order == 0:
            p = np.take(self.positions, i, axis=0) + change[0]
            end = h == 1.0
            if end.any():  # the next key itself, not p_i plus the step
                p[end] = np.take(self.positions, i[end] + 1, axis=0)
            return p
        inv = np.take(self._inv_dt, i)[:, None]
        return change[order] * inv**order

    def __repr__(self) -> str:
        lo, hi = self.domain
        return (
            f"ToolPath(method={self.method!r}, position={self.position_kind!r}, "
            f"{self.n_keys} keys, {self.orientation.param} in [{lo:g}, {hi:g}])"
        )

    def chord_distances(self, per_segment: int = 200) -> np.ndarray:
        """Each segment's largest distance from the straight line between its two keys (in
        the positions' unit), sampled at ``per_segment`` + 1 points: how far the TCP leaves
        the polyline through the keys (0 for ``"linear"``). Shape (n - 1,)."""
        per = int(check_positive(per_segment, "per_segment", integer=True, minimum=2))
        h = np.linspace(0.0, 1.0, per + 1)
        nseg = self.n_keys - 1
        i = np.repeat(np.arange(nseg), len(h))
        p = self.on_segments(i, np.tile(h, nseg), 0).reshape(nseg, len(h), 3)
        a, d = self.positions[:-1, None], (self.positions[1:] - self.positions[:-1])[:, None]
        dd = np.sum(d * d, axis=-1, keepdims=True)
        along = np.clip(
            np.sum((p - a) * d, axis=-1, keepdims=True) / np.where(dd > 0, dd, 1), 0.0, 1.0
        )
        return np.linalg.norm(p - a - along * d, axis=-1).max(axis=1)
