"""method "spline": scipy's RotationSpline, evaluated per segment and checked."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, RotationSpline

import quatplan as qp
from quatplan.app import examples
from quatplan.testing import assert_same_rotation, random_unit_quaternions


def scipy_spline(keys, times, max_iter):
    class Iterated(RotationSpline):
        MAX_ITER = max_iter

    return Iterated(times, Rotation.from_quat(np.roll(keys, -1, axis=1)))


def test_same_curve_as_scipy_and_its_rate_is_body_frame(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 6))
    times = np.cumsum(rng.uniform(0.5, 2.0, 6))
    curve = qp.Curve(keys, "spline", times=times)
    ref = scipy_spline(curve.keys, times, 100)
    t = np.linspace(times[0], times[-1], 203)[1:-1]
    assert_same_rotation(curve(t), np.roll(ref(t).as_quat(), 1, axis=1), atol=1e-13)
    np.testing.assert_allclose(curve(t, 1, "body"), ref(t, 1), atol=1e-12)
    np.testing.assert_allclose(curve(t, 2, "body"), ref(t, 2), atol=1e-10)
    # the end conditions: the chord rate of the end segments (body frame), not rest
    first = (
        2
        * qp.log(qp.multiply(qp.conjugate(curve.keys[0]), curve.keys[1]))[1:]
        / (times[1] - times[0])
    )
    np.testing.assert_allclose(curve(times[0], 1, "body"), first, atol=1e-12)


@pytest.mark.parametrize("n", [2, 3, 7, 60])
def test_own_solver_gives_scipys_coefficients_to_the_last_bit(n):
    # quatplan runs scipy's iteration itself (the matrix factored once): the same coefficients,
    # with unit knots and with uneven times, with keys that turn far (the iteration's work)
    rng = np.random.default_rng(20 + n)
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, n))
    for times in (np.arange(float(n)), np.cumsum(rng.uniform(0.2, 3.0, n))):
        curve = qp.Curve(keys, "spline", times=times)
        ref = np.moveaxis(scipy_spline(curve.keys, times, 100).interpolator.c, 0, 1)
        np.testing.assert_array_equal(curve._coef, ref)


def test_one_sided_values_at_knots_come_from_each_segment():
    # scipy evaluates a knot on the right-hand segment only; quatplan evaluates each side
    keys = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
    curve = qp.Curve(keys, "spline")
    eps = 1e-7
    left = curve(3.0, 2, side="left")
    np.testing.assert_allclose(left, curve(3.0 - eps, 2), atol=1e-5)
    np.testing.assert_allclose(curve(3.0, 2, side="right"), curve(3.0 + eps, 2), atol=1e-5)


@pytest.mark.slow
def test_scipy_default_iterations_are_often_too_few():
    # The finding behind SPLINE_MAX_ITER (the figures quatplan._spline's docstring quotes):
    # on 200 sets of 6 random keys (half with random times), scipy's 10 iterations leave an
    # acceleration jump above 1e-6 of the scale on 76 of them, 30 iterations on 1, 100 on
    # none (the nearest of the 200 to that threshold is 4% from it after 10 iterations)
    rng = np.random.default_rng(1)
    failed = {10: 0, 30: 0, 100: 0}
    for trial in range(200):
        keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 6))
        times = np.cumsum(rng.uniform(0.2, 3, 6)) if trial % 2 else np.arange(6.0)
        for it in failed:
            sp = scipy_spline(keys, times, it)
            c = np.moveaxis(sp.interpolator.c, 0, 1)
            dt = np.diff(times)
            # rotvec acceleration jump at interior knots: C2 of the rotation vector pieces is
            # what the solver iterates for (up to the nonlinear term, which is continuous)
            curve = qp.SplineCurve.__new__(qp.SplineCurve)
            curve.keys, curve.dt, curve.n_keys = keys, dt, 6
            curve._coef, curve.knots, curve._inv_dt = c, times, 1 / dt
            n = 6
            left = curve.on_segments(np.arange(n - 2), np.ones(n - 2), 2, "body")
            right = curve.on_segments(np.arange(1, n - 1), np.zeros(n - 2), 2, "body")
            mid = curve.on_segments(np.arange(n - 1), np.full(n - 1, 0.5), 2, "body")
            scale = max(np.abs(left).max(), np.abs(right).max(), np.abs(mid).max())
            if np.linalg.norm(right - left, axis=1).max() > 1e-6 * scale:
                failed[it] += 1
    assert failed == {10: 76, 30: 1, 100: 0}


def test_refused_with_a_message_naming_times_when_scipy_fails(monkeypatch):
    import quatplan._spline as sp

    keys = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
    monkeypatch.setattr(sp, "SPLINE_MAX_ITER", 1)  # an unconverged solve, on purpose
    with pytest.raises(
        ValueError,
        match=r"times: scipy's RotationSpline did not converge .* "
        r"not C2 here; use method='c2'",
    ):
        qp.Curve(keys, "spline", times=[0, 0.01, 2, 2.01, 7, 7.05, 30])
