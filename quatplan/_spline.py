r"""scipy's ``RotationSpline`` as a quatplan curve (``method="spline"``), checked.

scipy builds, on each segment, a cubic rotation vector :math:`\varphi_i(\tau)` (``tau`` = time
since the segment's first key) with :math:`q = Q_i \exp(\varphi_i/2)`; it solves a nonlinear
system (at most 10 fixed-point iterations) for the angular rates at the interior knots so that
rate and acceleration are continuous. What scipy leaves unsaid, stated here:

- its rate (``spline(t, 1)``) is the **body-frame** angular velocity
  :math:`J_r(\varphi)\dot\varphi`;
- its **end conditions** fix the angular rate at the first and last key to the chord rate of the
  first and last segment (the segment's rotation vector over its duration, body frame): the arm
  starts and stops moving, it does not start or stop at rest; the acceleration there is free;
- its solver stops after ``MAX_ITER = 10`` fixed-point iterations whether or not it has
  converged, and raises nothing. On random keys with large rotations that is often too few: in
  a seeded test of 200 sets of 6 random keys (``tests/test_spline.py``), 75 left an angular
  acceleration jump above 1e-6 of the curve's scale after 10 iterations, 1 after 30, none after
  100. quatplan runs scipy's own construction with :data:`SPLINE_MAX_ITER` iterations (a
  subclass that changes nothing else), and still checks the result.

quatplan evaluates scipy's coefficients itself, segment by segment (so a value at a knot is the
one-sided value of the segment asked for: scipy's own evaluation at a knot always takes the
right-hand segment), with the closed-form rates of :mod:`quatplan._so3`. At construction it
checks what ``knot_smoothness`` would otherwise take on trust: the coefficients are finite, the
curve passes through every key, and the rate and acceleration are continuous at every interior
knot. Where one fails, the curve is refused with a ``ValueError`` naming ``times``.
"""

from __future__ import annotations

import numpy as np

from ._algebra import _multiply, _rotation_angle
from ._curve import ChartCurve
from ._so3 import rotvec_to_quaternion

#: The smoothness tolerance of the check (that of :func:`quatplan.knot_smoothness`): a converged
#: scipy spline is continuous to ~1e-9 relative (its solver tolerance), a failed one by O(1).
SPLINE_CHECK_RTOL = 1e-6
#: Fixed-point iterations allowed to scipy's solver (scipy's default is 10; see above).
SPLINE_MAX_ITER = 100
#: Largest accepted rotation angle (radians) between the curve at a knot and the key.
SPLINE_KEY_TOL = 1e-9


def slope_system(s: np.ndarray, dt: np.ndarray):
    """The banded matrix (``scipy.linalg.solve_banded`` layout: upper, main, lower diagonal)
    and right-hand side of a C2 cubic spline's conditions on its slopes ``m`` at the n knots,
    from the chords' slopes ``s`` (n - 1, 3) over the intervals ``dt``: at each interior knot
    ``dt_j m_(j-1) + 2 (dt_(j-1) + dt_j) m_j + dt_(j-1) m_(j+1) = 3 (dt_j s_(j-1) + dt_(j-1)
    s_j)``. The two end rows are zero: the caller's end conditions."""
    n = len(dt) + 1
    ab = np.zeros((3, n))
    rhs = np.zeros((n, 3))
    j = np.arange(1, n - 1)
    ab[1, j] = 2.0 * (dt[j - 1] + dt[j])
    ab[0, j + 1] = dt[j - 1]              # coefficient of m_(j+1) in row j
    ab[2, j - 1] = dt[j]                  # coefficient of m_(j-1) in row j
    rhs[j] = 3.0 * (dt[j, None] * s[j - 1] + dt[j - 1, None] * s[j])
    return ab, rhs


def tridiagonal_solve(ab: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``scipy.linalg.solve_banded((1, 1), ab, rhs)`` for finite ``ab`` (3, n) and ``rhs``
    (n, k) built here: the same LAPACK ``gtsv`` call (so the same result to the last bit)
    without solve_banded's checks and copies, which are most of its time at 50 keys.
    ``ab`` and ``rhs`` are overwritten. ``LinAlgError`` if the matrix is singular."""
    from scipy.linalg import LinAlgError
    from scipy.linalg.lapack import dgtsv

    _, _, _, x, info = dgtsv(ab[2, :-1], ab[1], ab[0, 1:], rhs, 1, 1, 1, 1)
    if info > 0:
        raise LinAlgError("singular matrix")
    return x


def cubic_pieces(coef: np.ndarray, i: np.ndarray, tau: np.ndarray):
    """Value and first two derivatives of piecewise cubics: ``coef`` (m, 4, 3) in powers
    ``tau^3 .. tau^0`` of each piece ``i`` at local ``tau``. No validation."""
    c = np.take(coef, i, axis=0)
    x = tau[:, None]
    p = ((c[:, 0] * x + c[:, 1]) * x + c[:, 2]) * x + c[:, 3]
    dp = (3.0 * c[:, 0] * x + 2.0 * c[:, 1]) * x + c[:, 2]
    ddp = 6.0 * c[:, 0] * x + 2.0 * c[:, 1]
    return p, dp, ddp


def _rotation_spline_class():
    """scipy's RotationSpline with :data:`SPLINE_MAX_ITER` solver iterations."""
    from scipy.spatial.transform import RotationSpline

    class _IteratedRotationSpline(RotationSpline):
        MAX_ITER = SPLINE_MAX_ITER

    return _IteratedRotationSpline


class SplineCurve(ChartCurve):
    r"""scipy's ``RotationSpline``: cubic rotation vectors per segment, C2 at interior knots.

    End conditions: the rate at the first and last key is the chord rate of the end segment
    (not zero: the motion does not start or end at rest); see :mod:`quatplan._spline`. Refused
    with a ``ValueError`` naming ``times`` where scipy's solver fails, misses a key or leaves a
    jump at a knot. Rates and accelerations in closed form.
    """

    method = "spline"
    analytic_acceleration = True

    def _setup(self):
        from scipy.spatial.transform import Rotation

        k = self.keys
        try:
            with np.errstate(all="ignore"):
                spline = _rotation_spline_class()(self.knots,
                                                  Rotation.from_quat(np.roll(k, -1, axis=1)))
            coef = np.asarray(spline.interpolator.c, dtype=float)  # (4, n - 1, 3), powers 3..0
        except Exception as exc:  # scipy's messages name no argument
            raise ValueError(f"times: scipy's RotationSpline cannot be built for these keys and "
                             f"key times ({type(exc).__name__}: {exc}); use method='c2'") from None
        self._coef = np.ascontiguousarray(np.moveaxis(coef, 0, 1))  # (n - 1, 4, 3)
        if not np.all(np.isfinite(self._coef)):
            raise ValueError("times: scipy's RotationSpline solver produced non-finite "
                             "coefficients for these keys and key times; use method='c2'")
        self._check()

    def _phi(self, i, h):
        """Rotation vector and its first two time derivatives on segments ``i`` at ``h``."""
        return cubic_pieces(self._coef, i, h * np.take(self.dt, i))

    def _values(self, i, h):
        p, _, _ = self._phi(i, h)
        return _multiply(np.take(self.keys, i, axis=0), rotvec_to_quaternion(p))

    def _chart(self, i, h, derivatives):
        p, dp, ddp = self._phi(i, h)
        return np.take(self.keys, i, axis=0), p, dp, ddp, None

    def _check(self):
        """Refuse a spline that misses a key or is not C2 at an interior knot."""
        n = self.n_keys
        ends = np.arange(n - 1)
        ones = np.ones(n - 1)
        at_end = self._values(ends, ones)
        err = _rotation_angle(at_end, self.keys[1:])
        if not np.all(err <= SPLINE_KEY_TOL):
            j = int(np.argmax(~(err <= SPLINE_KEY_TOL))) + 1
            raise ValueError(
                f"times: scipy's RotationSpline misses keys[{j}] by "
                f"{np.degrees(err[j - 1]):.3g} deg with these keys and key times; use "
                "method='c2'")
        if n < 3:
            return
        # C2 by the same verdict knot_smoothness gives, so a spline that is accepted is one
        # that knot_smoothness calls C2
        from .smoothness import knot_smoothness

        report = knot_smoothness(self, rtol=SPLINE_CHECK_RTOL)
        for k in report:
            if not k.c2:
                name, jump, rel = (("angular velocity", k.omega_jump, k.omega_jump_rel)
                                   if not k.c1 else
                                   ("angular acceleration", k.alpha_jump, k.alpha_jump_rel))
                raise ValueError(
                    f"times: scipy's RotationSpline did not converge for these keys and key "
                    f"times: its {name} jumps by {jump:.3g} at keys[{k.knot}] (relative "
                    f"{rel:.2g}); it is not C2 here; use method='c2'")
