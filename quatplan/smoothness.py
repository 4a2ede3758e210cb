r"""Measured smoothness of a planned curve at its interior knots, and where it leaves a hold
(measured by :mod:`quatplan.holds`; its functions are importable from here too).

At an interior knot the curve's two one-sided values are compared:

- C1: the jump of angular velocity :math:`|\omega^+ - \omega^-|`;
- C2: the jump of angular acceleration :math:`|\alpha^+ - \alpha^-|`;
- the angle between the incoming and outgoing tangents of the Hopf image, which is what the
  paper's Fig. 2 asks the eye to judge.

The magnitudes do not depend on the frame: at a knot ``q`` is continuous, and
:math:`\alpha_\mathrm{world} = R(q)\,\alpha_\mathrm{body}` because :math:`\omega \times \omega = 0`.

Verdicts that do not depend on units, nor on the rest of the path
-----------------------------------------------------------------
A jump is compared with a reference of the same dimension taken from the curve beside the
knot: the larger one-sided value at the knot, unless that is below 1e-3 of the scale of the two
segments that meet there (a knot where the motion nearly stops, a hold), in which case that
scale. A segment's scale is its peak angular speed :math:`W_s` (for C1) and, for C2, the larger
of its peak angular acceleration and :math:`W_s / \Delta t_s` (so that a uniform turn, whose
acceleration is zero, still has a scale). So a very fast or very slow segment elsewhere (a
1e-7 s interval at the start) does not make a knot's kink look small. A knot is C1 (C2) when
the relative jump is at most ``rtol``, or when the jump is at the level of floating-point
rounding for that knot (:data:`ROUNDING_OMEGA` rad per segment duration, :data:`ROUNDING_ALPHA`
rad per segment duration squared). Every reference scales like the jump under a change of time
unit (all times times ``k``) and of the size of the motion, so the verdicts do not change; nor
do they when a segment that does not touch the knot is made faster or slower by any factor
from 1e-6 to 1e6 (both in ``tests/test_properties.py``). The rounding floors only matter for
motions with steps below about ``ROUNDING_OMEGA / SMOOTH_RTOL`` = 1e-6 rad.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ._curve import Curve

from ._algebra import HOLD_TOL as HOLD_TOL  # (defined once there; importable from here too)
from ._algebra import _cross, _rotate
from ._curve import as_curve
from ._geometry import vector_angle
from ._hopf import _relabel

# the holds' records and searches have a module of their own; their names stay here too
from .holds import HOLD_SAMPLES as HOLD_SAMPLES
from .holds import SWING_SAMPLES as SWING_SAMPLES
from .holds import HoldExcursion as HoldExcursion
from .holds import hold_excursions
from .holds import segment_swings as segment_swings
from .kinks import knot_kinds
from .validation import angle_unit_scale

#: Default relative tolerance for calling a knot C1 or C2 smooth.
SMOOTH_RTOL = 1e-6

#: Jumps of angular velocity below ``ROUNDING_OMEGA / dt`` (dt: the shorter neighbouring
#: interval) are rounding: the closed-form rates carry a few float64 roundings of a rate of the
#: order of a radian per segment, far less.
ROUNDING_OMEGA = 1e-12
#: Jumps of angular acceleration below ``ROUNDING_ALPHA / dt**2`` are rounding: above the
#: truncation error of the one-sided differences a method without a closed-form acceleration
#: gets (:data:`quatplan._curve.ALPHA_STEP` to the fourth power, in rad per segment squared).
ROUNDING_ALPHA = 1e-11


@dataclass(frozen=True)
class KnotSmoothness:
    """The one-sided values and their jumps at one interior knot (see :func:`knot_smoothness`)."""

    knot: int
    u: float
    omega_left: np.ndarray
    omega_right: np.ndarray
    omega_jump: float
    omega_jump_rel: float
    alpha_left: np.ndarray
    alpha_right: np.ndarray
    alpha_jump: float
    alpha_jump_rel: float
    hopf_tangent_angle: float  # radians; NaN where the Hopf image is stationary on one side
    c1: bool
    c2: bool
    rtol: float = SMOOTH_RTOL
    #: :func:`quatplan.knot_kinds` of the knot: "smooth" (C1), "speed jump", "corner" (the
    #: direction of the angular velocity jumps: the arm must stop) or "rest"
    kind: str = "smooth"

    @property
    def hopf_tangent_angle_deg(self) -> float:
        return float(np.degrees(self.hopf_tangent_angle))


@dataclass(frozen=True)
class SmoothnessReport:
    """Smoothness of a curve at each interior knot, and its holds; ``repr`` is a table."""

    method: str
    knots: list = field(default_factory=list)
    rtol: float = SMOOTH_RTOL
    param: str = "u"  # the curve parameter: "u" (one unit per segment) or "t" (key times)
    holds: list = field(default_factory=list)
    scale_omega: float = 0.0
    scale_alpha: float = 0.0

    def __len__(self):
        return len(self.knots)

    def __getitem__(self, i) -> KnotSmoothness:
        return self.knots[i]

    def __iter__(self):
        return iter(self.knots)

    @property
    def c1(self) -> bool:
        return all(k.c1 for k in self.knots)

    @property
    def c2(self) -> bool:
        return all(k.c2 for k in self.knots)

    @property
    def verdict(self) -> str:
        """A plain verdict: ``"C2"``, ``"C1, not C2 at knots 1, 3"`` or ``"kinks at knots 2"``."""
        if self.c2:
            return "C2"
        if self.c1:
            return "C1, not C2 at knot(s) " + ", ".join(str(k.knot) for k in self.knots if not k.c2)
        return "kinks (not C1) at knot(s) " + ", ".join(str(k.knot) for k in self.knots if not k.c1)

    @property
    def corners(self) -> list:
        """The knots that are not C1 where the direction of the angular velocity jumps (or it
        is zero on one side only): a motion along the path must stop there
        (:func:`quatplan.knot_kinds`)."""
        return [k for k in self.knots if k.kind == "corner"]

    @property
    def speed_jumps(self) -> list:
        """The knots that are not C1 where only the angular speed jumps (its direction is
        continuous): a motion timed along the path passes them."""
        return [k for k in self.knots if k.kind == "speed jump"]

    @property
    def max_hold_excursion(self) -> float:
        """The largest rotation (rad) away from a held pose inside a hold; 0 without holds."""
        return max((h.max_angle for h in self.holds), default=0.0)

    def rows(self):
        """One dict per knot, for tables."""
        return [
            {
                "knot": k.knot,
                "u": k.u,
                "|w jump|": k.omega_jump,
                "w jump rel": k.omega_jump_rel,
                "|a jump|": k.alpha_jump,
                "a jump rel": k.alpha_jump_rel,
                "Hopf angle (deg)": k.hopf_tangent_angle_deg,
                "C1": k.c1,
                "C2": k.c2,
            }
            for k in self.knots
        ]

    def __repr__(self) -> str:
        return "\n".join(self.table_lines())

    def table_lines(self, knots=None, per: str | None = None, angle_unit: str = "rad") -> list:
        """The lines of the report's table (its ``repr``): the title, the header, a line per
        knot (every knot, or those at the indices ``knots``), then the holds; the rates per
        ``per`` (``"s"`` for key times in seconds; default the parameter, ``t`` or ``u``), in
        ``angle_unit`` (``"rad"`` or ``"deg"``; the relative jumps have none).
        Formatting a line costs more than computing it: a large report formats only the lines
        it shows."""
        scale = angle_unit_scale(angle_unit)
        p = self.param
        unit = p if per is None else per
        head = (
            f"{'knot':>4s} {p:>7s} {'|w jump|':>10s} {'rel':>9s} {'|a jump|':>10s} "
            f"{'rel':>9s} {'Hopf angle':>10s}  C1   C2"
        )
        lines = [
            f"Knot smoothness of {self.method} (rtol {self.rtol:g}; w in "
            f"{angle_unit}/{unit}, a in {angle_unit}/{unit}^2, Hopf tangent angle in deg):"
            f" {self.verdict}",
            head,
        ]
        for k in self.knots if knots is None else [self.knots[j] for j in knots]:
            ang = (
                "undefined" if np.isnan(k.hopf_tangent_angle) else f"{k.hopf_tangent_angle_deg:.3f}"
            )
            lines.append(
                f"{k.knot:4d} {k.u:7.3g} "
                f"{jump_text(scale * k.omega_jump, k.omega_jump_rel, 10, 3)} "
                f"{jump_text(k.omega_jump_rel, k.omega_jump_rel, 9, 2, True)} "
                f"{jump_text(scale * k.alpha_jump, k.alpha_jump_rel, 10, 3)} "
                f"{jump_text(k.alpha_jump_rel, k.alpha_jump_rel, 9, 2, True)} {ang:>10s}  "
                f"{'yes' if k.c1 else 'no ':3s}  {'yes' if k.c2 else 'no'}"
            )
        if not self.knots:
            lines.append("(no interior knots)")
        for h in self.holds:
            lines.append(
                f"hold on segment {h.segment} ({p} {h.u_start:g} to {h.u_end:g}): "
                f"leaves the held pose by up to {h.max_angle_deg:.4g} deg "
                f"(at {p} = {h.at:.4g})"
            )
        return lines


#: In the table, jumps whose relative size is below this are rounding: shown as "rounding" and
#: "<1e-9" (their digits would differ from one machine to the next).
SHOWN_RTOL = 1e-9


def jump_text(
    value: float, relative: float, width: int, digits: int, is_relative: bool = False
) -> str:
    """A jump as the knot tables show it (:meth:`SmoothnessReport.table_lines`, the check
    page's): its digits, or where its relative size is below
    :data:`SHOWN_RTOL` "<1e-9" (the relative column, ``is_relative``) or "rounding" (the
    absolute one, whether the jump came out as 0 or as a few last bits: which one is the
    CPU's choice)."""
    if relative < SHOWN_RTOL:
        text = "<1e-9" if is_relative else "rounding"
    else:
        text = f"{value:.{digits}e}"
    return f"{text:>{width}s}"


def _reference(left: np.ndarray, right: np.ndarray, scale: float) -> np.ndarray:
    local = np.maximum(np.linalg.norm(left, axis=-1), np.linalg.norm(right, axis=-1))
    return np.where(local >= 1e-3 * scale, local, scale)


def _relative(jump: np.ndarray, reference: np.ndarray) -> np.ndarray:
    return np.where(jump > 0, jump / np.where(reference > 0, reference, 1.0), 0.0)


def segment_peaks(curve, per_segment: int = 9):
    """Each segment's peak angular speed and acceleration, from samples of the segment (ends
    included, one-sided): two arrays of shape (n - 1,)."""
    nseg = curve.n_keys - 1
    h = np.linspace(0.0, 1.0, per_segment)
    w, a = curve.rates_on_segments(
        np.repeat(np.arange(nseg), per_segment), np.tile(h, nseg), "body"
    )
    return (
        np.linalg.norm(w, axis=-1).reshape(nseg, per_segment).max(axis=1),
        np.linalg.norm(a, axis=-1).reshape(nseg, per_segment).max(axis=1),
    )


def curve_scales(curve, per_segment: int = 9, peaks=None):
    """The curve's own scales: peak angular speed ``W`` and the acceleration scale
    ``max(peak |alpha|, W / median(dt))``, from samples of every segment (ends included)."""
    w, a = segment_peaks(curve, per_segment) if peaks is None else peaks
    scale_w = float(w.max())
    return scale_w, max(float(a.max()), scale_w / float(np.median(curve.dt)))


def _knot_rates(curve):
    """The one-sided world angular velocities and accelerations at the interior knots,
    ``wl, wr, al, ar`` (n - 2, 3) each: both sides in one evaluation (the end of the segment
    before, the start of the one after)."""
    m = curve.n_keys - 2
    seg = np.arange(m)
    w, a = curve.rates_on_segments(
        np.concatenate((seg, seg + 1)), np.concatenate((np.ones(m), np.zeros(m))), "world"
    )
    return w[:m], w[m:], a[:m], a[m:]


def knots_clearly_c2(curve, rtol: float = SMOOTH_RTOL):
    """True where :func:`knot_jumps` certainly calls every interior knot C2, from the knots'
    own rates alone (no samples of the segments): each jump at most half of ``rtol`` times
    the larger one-sided value (the reference of the verdict is never below that value, so
    the verdict's relative jump is then below ``rtol`` whatever the segments' peaks), or at
    the level of rounding. False says nothing: ask :func:`knot_jumps`. No validation."""
    wl, wr, al, ar = _knot_rates(curve)
    dt_local = np.minimum(curve.dt[:-1], curve.dt[1:])
    ok = []
    for left, right, floor in (
        (wl, wr, ROUNDING_OMEGA / dt_local),
        (al, ar, ROUNDING_ALPHA / dt_local**2),
    ):
        jump = np.linalg.norm(right - left, axis=-1)
        local = np.maximum(np.linalg.norm(left, axis=-1), np.linalg.norm(right, axis=-1))
        ok.append(((local > 0) & (jump <= 0.5 * rtol * local)) | (jump <= floor))
    return bool(np.all(ok[0] & ok[1]))


def knot_jumps(curve, rtol: float = SMOOTH_RTOL, peaks=None):
    """What :func:`knot_smoothness` decides at the interior knots of ``curve`` (n >= 3 keys),
    as arrays (n - 2, ...): the one-sided world angular velocities and accelerations ``wl, wr,
    al, ar``, the jumps ``wj, aj``, their relative sizes ``wjr, ajr`` and the verdicts ``c1,
    c2``. ``peaks``: :func:`segment_peaks` of the curve, if already known. No validation."""
    n = curve.n_keys
    peaks = segment_peaks(curve) if peaks is None else peaks
    left = np.arange(n - 2)
    right = left + 1
    wl, wr, al, ar = _knot_rates(curve)
    wj = np.linalg.norm(wr - wl, axis=-1)
    aj = np.linalg.norm(ar - al, axis=-1)
    # each knot against its own neighbourhood: the two segments beside it (a fast or slow
    # segment elsewhere does not change its verdict)
    seg_w = peaks[0]
    seg_a = np.maximum(peaks[1], peaks[0] / np.asarray(curve.dt, float))
    dt_local = np.minimum(curve.dt[:-1], curve.dt[1:])
    # a jump at the level of rounding has no size relative to anything: where the motion is
    # held on both sides, its rates are rounding too, and their ratio (0.4 to 1.4 on a curve
    # through five equal keys) would be noise shown as a kink
    w_rounding = wj <= ROUNDING_OMEGA / dt_local
    a_rounding = aj <= ROUNDING_ALPHA / dt_local**2
    scale_w = np.maximum(seg_w[left], seg_w[right])
    scale_a = np.maximum(seg_a[left], seg_a[right])
    wjr = np.where(w_rounding, 0.0, _relative(wj, _reference(wl, wr, scale_w)))
    ajr = np.where(a_rounding, 0.0, _relative(aj, _reference(al, ar, scale_a)))
    c1 = (wjr <= rtol) | w_rounding
    c2 = c1 & ((ajr <= rtol) | a_rounding)
    return wl, wr, al, ar, wj, aj, wjr, ajr, c1, c2


def knot_smoothness(
    keys: ArrayLike | Curve,
    method: str | None = None,
    rtol: float = SMOOTH_RTOL,
    *,
    times: ArrayLike | None = None,
    hold_tol: float | None = None,
    **options,
) -> SmoothnessReport:
    r"""Measure the smoothness of a planned curve at each interior knot, and its holds.

    Parameters
    ----------
    keys : array-like, shape (n, 4), or Curve
        Unit key quaternions, ``n >= 2`` (with 2 keys there is no interior knot), or a curve.
    method : str, optional
        A name in :data:`quatplan.METHODS` (default ``"squad"``).
    rtol : float, default :data:`SMOOTH_RTOL`
        A knot is C1 when the jump of angular velocity is at most ``rtol`` times its reference
        (see the module docstring: the larger one-sided value, or the curve's scale where the
        motion nearly stops), or at the level of rounding; C2 when also the same holds for the
        angular acceleration.
    times, **options
        As in :func:`quatplan.interpolate`. With ``times`` the jumps are in real time (rad/s,
        rad/s^2) and the knots are the interior key times.
    hold_tol : float, optional
        The holds' tolerance (rad), as in :func:`hold_excursions` (default the curve's own,
        else :data:`quatplan.HOLD_TOL`).

    Returns
    -------
    SmoothnessReport
        With ``holds``: for each pair of equal consecutive keys, how far the curve leaves the
        held pose (see :func:`hold_excursions`).

    Examples
    --------
    >>> import quatplan as qp
    >>> keys = qp.keys_from_axis_angles([([1, 0, 0], 45), ([0, 0, 1], 60), ([1, 2, 3], 15)])
    >>> rep = qp.knot_smoothness(keys, "slerp")
    >>> rep.c1, round(rep[0].omega_jump, 3), rep.verdict
    (False, 2.038, 'kinks (not C1) at knot(s) 1')
    """
    _check_rtol(rtol)
    curve = as_curve(keys, method, times, **options)
    holds = hold_excursions(curve, hold_tol=hold_tol)
    peaks = segment_peaks(curve)
    scale_w, scale_a = curve_scales(curve, peaks=peaks)
    return SmoothnessReport(
        method=curve.method,
        knots=_knot_records(curve, float(rtol), peaks) if curve.n_keys >= 3 else [],
        rtol=float(rtol),
        param=curve.param,
        holds=holds,
        scale_omega=scale_w,
        scale_alpha=scale_a,
    )


def _check_rtol(rtol):
    if (
        isinstance(rtol, bool)
        or not isinstance(rtol, (int, float))
        or not (np.isfinite(rtol) and rtol >= 0)
    ):
        raise ValueError(f"Expected rtol to be a finite number >= 0, got {rtol!r}")


def _hopf_tangent_angles(curve, wl: np.ndarray, wr: np.ndarray) -> np.ndarray:
    """The angle between the incoming and outgoing tangents of the Hopf image at each
    interior knot, from the one-sided world angular velocities ``wl, wr`` there (the Hopf
    image's velocity is the relabelled velocity of the body y axis, omega x R(q) e_y); NaN
    where the image is stationary on one side."""
    m = curve.n_keys - 2
    left = np.arange(m)
    ql = curve.on_segments(left, np.ones(m), 0)
    qr = curve.on_segments(left + 1, np.zeros(m), 0)
    ey = np.array([0.0, 1.0, 0.0])
    hl = _relabel(_cross(wl, _rotate(ql, ey)))
    hr = _relabel(_cross(wr, _rotate(qr, ey)))
    return vector_angle(
        hl, hr, np.maximum(np.linalg.norm(wl, axis=-1), np.linalg.norm(wr, axis=-1))
    )


def _knot_records(curve, rtol: float, peaks) -> list:
    """:class:`KnotSmoothness` of every interior knot of ``curve`` (n >= 3 keys): its jumps
    and verdicts (:func:`knot_jumps`), its Hopf tangent angle and its kind
    (:func:`quatplan.knot_kinds` of its one-sided angular velocities and its C1 verdict, a
    speed at the level of rounding at rest)."""
    wl, wr, al, ar, wj, aj, wjr, ajr, c1, c2 = knot_jumps(curve, rtol, peaks)
    ang = _hopf_tangent_angles(curve, wl, wr)
    kinds = knot_kinds(wl, wr, c1, ROUNDING_OMEGA / np.minimum(curve.dt[:-1], curve.dt[1:]))
    u = curve.knots[1:-1]
    return [
        KnotSmoothness(
            knot=int(m + 1),
            u=float(u[m]),
            omega_left=wl[m],
            omega_right=wr[m],
            omega_jump=float(wj[m]),
            omega_jump_rel=float(wjr[m]),
            alpha_left=al[m],
            alpha_right=ar[m],
            alpha_jump=float(aj[m]),
            alpha_jump_rel=float(ajr[m]),
            hopf_tangent_angle=float(ang[m]),
            c1=bool(c1[m]),
            c2=bool(c2[m]),
            rtol=rtol,
            kind=str(kinds[m]),
        )
        for m in range(len(u))
    ]
