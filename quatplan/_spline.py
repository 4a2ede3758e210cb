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
  a seeded test of 200 sets of 6 random keys (``tests/test_spline.py``), 76 left an angular
  acceleration jump above 1e-6 of the curve's scale after 10 iterations, 1 after 30, none after
  100. quatplan runs scipy's construction with :data:`SPLINE_MAX_ITER` iterations, and still
  checks the result. It runs it itself (:func:`rotation_spline_rates`): the same equations,
  rotation vectors and iteration, the coefficients equal to scipy's to the last bit
  (``tests/test_spline.py``), but the iteration's constant matrix factored once instead of at
  every iteration, which makes the whole construction (with the checks below) 1.3 to 1.4 times
  as fast as scipy's with as many iterations, at 50 to 20,000 keys (the "build spline" rows of
  ``benchmarks/results/interpolation.md``).

quatplan evaluates scipy's coefficients itself, segment by segment (so a value at a knot is the
one-sided value of the segment asked for: scipy's own evaluation at a knot always takes the
right-hand segment), with the closed-form rates of :mod:`quatplan.so3`. At construction it
checks what ``knot_smoothness`` would otherwise take on trust: the coefficients are finite, the
curve passes through every key, and the rate and acceleration are continuous at every interior
knot. Where one fails, the curve is refused with a ``ValueError`` naming ``times``.
"""

from __future__ import annotations

import numpy as np

from ._algebra import _cross, _rotation_angle
from ._chart import ChartCurve
from .smoothness import knot_jumps, knots_clearly_c2

#: The smoothness tolerance of the check (that of :func:`quatplan.knot_smoothness`): a converged
#: scipy spline is continuous to its solver's relative tolerance (:data:`SPLINE_TOL`).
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
    before, after = dt[:-1], dt[1:]  # dt_(j-1) and dt_j of the interior rows j = 1 .. n - 2
    np.add(before, after, out=ab[1, 1:-1])
    ab[1, 1:-1] *= 2.0
    ab[0, 2:] = before  # coefficient of m_(j+1) in row j
    ab[2, :-2] = after  # coefficient of m_(j-1) in row j
    inner = rhs[1:-1]
    np.multiply(after[:, None], s[:-1], out=inner)
    inner += before[:, None] * s[1:]
    inner *= 3.0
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


#: scipy's convergence test of the fixed-point iteration (``RotationSpline.TOL``).
SPLINE_TOL = 1e-9


def _rate_to_rotvec_dot(r: np.ndarray) -> np.ndarray:
    """scipy's ``_angular_rate_to_rotvec_dot_matrix``: :math:`J_r^{-1}(r)` as (m, 3, 3)
    matrices, with scipy's own series below 1e-4 rad and its order of operations."""
    norm = np.linalg.norm(r, axis=1)
    big = norm > 1e-4
    safe = np.where(big, norm, 1.0)
    k = np.where(big, (1 - 0.5 * safe / np.tan(0.5 * safe)) / safe**2, 1 / 12 + 1 / 720 * norm**2)
    skew = _skew(r)
    out = np.empty((len(r), 3, 3))
    out[:] = np.identity(3)
    out += 0.5 * skew
    out += k[:, None, None] * np.matmul(skew, skew)
    return out


def _rotvec_dot_to_rate(r: np.ndarray) -> np.ndarray:
    """scipy's ``_rotvec_dot_to_angular_rate_matrix``: :math:`J_r(r)` as (m, 3, 3)."""
    norm = np.linalg.norm(r, axis=1)
    big = norm > 1e-4
    safe = np.where(big, norm, 1.0)
    k1 = np.where(big, (1 - np.cos(safe)) / safe**2, 0.5 - norm**2 / 24)
    k2 = np.where(big, (safe - np.sin(safe)) / safe**3, 1 / 6 - norm**2 / 120)
    skew = _skew(r)
    out = np.empty((len(r), 3, 3))
    out[:] = np.identity(3)
    out -= k1[:, None, None] * skew
    out += k2[:, None, None] * np.matmul(skew, skew)
    return out


def _skew(x: np.ndarray) -> np.ndarray:
    out = np.zeros((len(x), 3, 3))
    out[:, 0, 1] = -x[:, 2]
    out[:, 0, 2] = x[:, 1]
    out[:, 1, 0] = x[:, 2]
    out[:, 1, 2] = -x[:, 0]
    out[:, 2, 0] = -x[:, 1]
    out[:, 2, 1] = x[:, 0]
    return out


def _nonlinear_coefficients(r: np.ndarray):
    """The three coefficients (m, 1) of scipy's ``_angular_acceleration_nonlinear_term``,
    which depend on the rotation vectors only (so on nothing the iteration changes)."""
    norm = np.linalg.norm(r, axis=1)
    big = norm > 1e-4
    nm = np.where(big, norm, 1.0)
    sin, cos = np.sin(nm), np.cos(nm)
    k1 = np.where(big, (-nm * sin - 2 * (cos - 1)) / nm**4, 1 / 12 - norm**2 / 180)
    k2 = np.where(big, (-2 * nm + 3 * sin - nm * cos) / nm**5, -1 / 60 + norm**2 / 12604)
    k3 = np.where(big, (nm - sin) / nm**3, 1 / 6 - norm**2 / 120)
    return k1[:, None], k2[:, None], k3[:, None]


def _nonlinear_term(r: np.ndarray, rd: np.ndarray, k) -> np.ndarray:
    """scipy's ``_angular_acceleration_nonlinear_term`` (the quadratic term of the angular
    acceleration in the rotation vector's derivative ``rd``), in its order of operations,
    with ``k`` from :func:`_nonlinear_coefficients`."""
    k1, k2, k3 = k
    dp = np.sum(r * rd, axis=1)
    cp = _cross(r, rd)
    return dp[:, None] * (k1 * cp + k2 * _cross(r, cp)) + k3 * _cross(rd, cp)


def _block_tridiagonal(lower: np.ndarray, upper: np.ndarray, d: np.ndarray) -> np.ndarray:
    """scipy's ``_create_block_3_diagonal_matrix`` in LAPACK's ``gbtrf`` layout (5 sub- and
    5 superdiagonals, 5 rows of room for the fill-in): blocks ``lower`` (m - 1, 3, 3) below
    the diagonal, ``upper`` above, and ``d`` (m,) times the identity on it."""
    m = len(d)
    shape = (m - 1, 3, 3)
    rows = np.broadcast_to(np.arange(3)[:, None], shape)
    cols = np.broadcast_to(np.arange(3), shape)
    offset = 3 * np.arange(m - 1)[:, None, None]
    i = np.concatenate(((rows + offset + 3).ravel(), (rows + offset).ravel(), np.arange(3 * m)))
    j = np.concatenate(((cols + offset).ravel(), (cols + offset + 3).ravel(), np.arange(3 * m)))
    values = np.concatenate((lower.ravel(), upper.ravel(), np.repeat(d, 3)))
    ab = np.zeros((16, 3 * m))
    ab[10 + i - j, j] = values
    return ab


def rotation_spline_rates(rotvecs: np.ndarray, dt: np.ndarray, max_iter: int):
    r"""scipy's ``RotationSpline`` solve, vectorised over the keys, its matrix factored once:
    the body angular rates at the segments' starts and the rotation vectors' derivatives at
    their ends, ``(rates, rotvecs_dot)`` (each (n - 1, 3)), from the segments' rotation
    vectors (n - 1, 3) and durations.

    The same equations and fixed-point iteration as scipy's ``_solve_for_angular_rates``
    (at most ``max_iter`` iterations, stopping at its ``TOL``): each iteration solves the
    block-tridiagonal system of the rate and acceleration continuity at the interior knots
    with the nonlinear term of the previous rates on the right. scipy refactors the
    (unchanging) matrix at every iteration (``solve_banded``, LAPACK ``gbsv``); here it is
    factored once (``gbtrf``) and each iteration only substitutes (``gbtrs``): ``gbsv`` is
    those two calls, so the rates agree with scipy's to the last bit. Returns also whether
    the iteration converged. ``LinAlgError`` if the matrix is singular."""
    from scipy.linalg import LinAlgError
    from scipy.linalg.lapack import dgbtrf, dgbtrs

    rates = rotvecs / dt[:, None]
    if len(rotvecs) == 1:
        return rates, rates.copy(), True
    first = rates[0].copy()
    to_dot = _rate_to_rotvec_dot(rotvecs)
    to_rate = _rotvec_dot_to_rate(rotvecs)
    ab = _block_tridiagonal(
        2 * to_rate[1:-1] / dt[1:-1, None, None],
        2 * to_dot[1:-1] / dt[1:-1, None, None],
        4 * (1 / dt[:-1] + 1 / dt[1:]),
    )
    lu, piv, info = dgbtrf(ab, 5, 5, overwrite_ab=1)
    if info > 0:
        raise LinAlgError("singular matrix")
    b0 = 6 * (rotvecs[:-1] * dt[:-1, None] ** -2 + rotvecs[1:] * dt[1:, None] ** -2)
    b0[0] -= 2 / dt[0] * to_rate[0].dot(first)
    b0[-1] -= 2 / dt[-1] * to_dot[-1].dot(rates[-1])
    inner = rotvecs[:-1]
    k = _nonlinear_coefficients(inner)
    converged = False
    for _ in range(max_iter):  # a loop over iterations; each is vectorised
        rotvecs_dot = np.einsum("ijk,ik->ij", to_dot, rates)
        b = b0 - _nonlinear_term(inner, rotvecs_dot[:-1], k)
        new, info = dgbtrs(lu, 5, 5, b.ravel(), piv)
        new = new.reshape((-1, 3))
        delta = np.abs(new - rates[:-1])
        rates[:-1] = new
        if np.all(delta < SPLINE_TOL * (1 + np.abs(new))):
            converged = True
            break
    rotvecs_dot = np.einsum("ijk,ik->ij", to_dot, rates)
    return np.vstack((first, rates[:-1])), rotvecs_dot, converged


def rotation_spline_coefficients(keys: np.ndarray, knots: np.ndarray, max_iter: int):
    """scipy's ``RotationSpline(knots, keys).interpolator.c`` as (n - 1, 4, 3): each segment's
    cubic rotation vector in powers ``tau^3 .. tau^0`` (``tau`` the time since its first key),
    from :func:`rotation_spline_rates`. The segments' rotation vectors are scipy's own
    (``Rotation``'s composition and ``as_rotvec``), so the coefficients are scipy's to the last
    bit. No validation."""
    from scipy.spatial.transform import Rotation

    rot = Rotation.from_quat(np.roll(keys, -1, axis=1))
    rotvecs = (rot[:-1].inv() * rot[1:]).as_rotvec()
    dt = np.diff(knots)
    rates, rotvecs_dot, _ = rotation_spline_rates(rotvecs, dt, max_iter)
    d = dt[:, None]
    coef = np.empty((len(dt), 4, 3))
    coef[:, 0] = (-2 * rotvecs + d * rates + d * rotvecs_dot) / d**3
    coef[:, 1] = (3 * rotvecs - 2 * d * rates - d * rotvecs_dot) / d**2
    coef[:, 2] = rates
    coef[:, 3] = 0
    return coef


class SplineCurve(ChartCurve):
    r"""scipy's ``RotationSpline``: cubic rotation vectors per segment, C2 at interior knots.

    End conditions: the rate at the first and last key is the chord rate of the end segment
    (not zero: the motion does not start or end at rest); see :mod:`quatplan._spline`. Refused
    with a ``ValueError`` naming ``times`` where scipy's solver fails, misses a key or leaves a
    jump at a knot. Rates and accelerations in closed form.
    """

    method = "spline"
    continuity = "C2"
    analytic_acceleration = True

    def _setup(self):
        try:
            with np.errstate(all="ignore"):
                self._coef = rotation_spline_coefficients(self.keys, self.knots, SPLINE_MAX_ITER)
        except Exception as exc:  # LAPACK's and scipy's messages name no argument
            raise ValueError(
                f"times: scipy's RotationSpline cannot be built for these keys and "
                f"key times ({type(exc).__name__}: {exc}); use method='c2'"
            ) from None
        if not np.all(np.isfinite(self._coef)):
            raise ValueError(
                "times: scipy's RotationSpline cannot be built for these keys and "
                "key times (its solver gives non-finite coefficients); use "
                "method='c2'"
            )
        self._check()

    def _chart(self, i, h, derivatives):
        """The chart of :class:`quatplan.ChartCurve`: scipy's rotation vector about each
        segment's first key and its first two derivatives in the time since that key."""
        p, dp, ddp = cubic_pieces(self._coef, i, h * np.take(self.dt, i))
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
                "method='c2'"
            )
        if n < 3:
            return
        # C2 by the verdict knot_smoothness gives (its own computation of it), so a spline
        # that is accepted is one that knot_smoothness calls C2
        if knots_clearly_c2(self, SPLINE_CHECK_RTOL):  # the knots' rates say so already
            return
        _, _, _, _, wj, aj, wjr, ajr, c1, c2 = knot_jumps(self, SPLINE_CHECK_RTOL)
        if not c2.all():
            m = int(np.argmax(~c2))
            name, jump, rel = (
                ("angular velocity", wj[m], wjr[m])
                if not c1[m]
                else ("angular acceleration", aj[m], ajr[m])
            )
            raise ValueError(
                f"times: scipy's RotationSpline did not converge for these keys and key "
                f"times: its {name} jumps by {jump:.3g} at keys[{m + 1}] (relative "
                f"{rel:.2g}); it is not C2 here; use method='c2'"
            )
