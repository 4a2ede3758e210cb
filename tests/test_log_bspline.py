"""Pu et al. (2020), the log-quaternion B-spline, audited as the report audits the Hopf paper."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import quatplan as qp
from quatplan.app import c2paper, examples
from quatplan.testing import assert_same_rotation, random_unit_quaternions

SEAM = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)


def test_is_the_natural_cubic_spline_of_the_logs_exponentiated():
    times = np.array(examples.WELD_SEAM_TIMES)
    curve = qp.Curve(SEAM, "log_bspline", times=times)
    t = np.linspace(times[0], times[-1], 301)
    logs = np.array([qp.log(k)[1:] for k in curve.keys])
    p = CubicSpline(times, logs, bc_type="natural")(t)
    ref = qp.exp(np.concatenate((np.zeros((t.size, 1)), p), axis=1))
    assert_same_rotation(curve(t), ref, atol=1e-13)


def test_its_own_solve_is_scipys_natural_spline_on_random_keys_and_times():
    # quatplan solves the natural spline itself (one banded solve): the same spline as scipy's
    # make_interp_spline, values and both derivatives, on 200 random key sets and times
    from scipy.interpolate import make_interp_spline

    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(200):
        n = int(rng.integers(3, 12))
        keys = random_unit_quaternions(rng, n)
        t = np.concatenate([[0.0], np.cumsum(10.0 ** rng.uniform(-1, 1, n - 1))])
        curve = qp.Curve(keys, "log_bspline", times=t)
        ref = make_interp_spline(curve.knots, curve.logs, k=3, bc_type="natural")
        u = np.linspace(t[0], t[-1], 333)
        for nu in (0, 1, 2):
            r = ref(u, nu)
            worst = max(
                worst, np.abs(curve.rotation_vectors(u, nu) / 2 - r).max() / (1 + np.abs(r).max())
            )
    assert worst < 1e-13


def test_a_knot_beside_a_very_short_interval_is_judged_c2():
    # four equal keys after a 1e-6 s interval: the curve turns at 1e5-1e6 rad/s at the knots,
    # where a value at the knot from the segment's start (Horner's rule over the whole
    # segment) was 3e-11 off and made acceleration jumps of 1.4e-7 (these keys) to 1.1e-6 (the
    # keys hypothesis found: judged not C2) of the acceleration; each segment is now evaluated
    # from its nearer key, and both sides give the knot's value exactly
    k1 = qp.from_axis_angle([-0.37, 0.25, 0.9], np.radians(60.0))
    keys = np.array([[1.0, 0.0, 0.0, 0.0], k1, k1, k1, k1])
    times = np.array([0.0, 1e-6, 1.000001, 2.000001, 3.000001])
    rep = qp.knot_smoothness(keys, "log_bspline", times=times)
    assert rep.c2, rep.verdict
    assert max(k.alpha_jump_rel for k in rep) < 1e-12
    assert max(np.linalg.norm(k.omega_left) for k in rep) > 1e5  # the fast turn


def test_c2_and_exact_at_the_keys_but_not_at_rest_at_the_ends(rng):
    curve = qp.Curve(SEAM, "log_bspline")
    assert qp.knot_smoothness(curve).c2
    assert_same_rotation(curve(curve.knots), SEAM, atol=1e-13)
    assert np.linalg.norm(curve(0.0, 1)) > 0.01  # it starts moving: not from rest
    # "zero curvature at the end points" is p'' = 0 in log space, not zero angular
    # acceleration: alpha = Jr(2p) 2p'' + dJr/dt 2p' keeps the second term
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    curve = qp.Curve(keys, "log_bspline")
    peak = qp.path_metrics(curve).peak_acceleration
    assert np.linalg.norm(curve(curve.domain[1], 2)) > 1e-3 * peak


def test_changes_shape_under_a_change_of_world_frame(rng):
    r = qp.from_axis_angle([0.3, -1, 0.5], 2.0)
    u = np.linspace(0, 6, 301)
    base = qp.Curve(SEAM, "log_bspline")(u)
    moved = qp.Curve(qp.multiply(r, SEAM), "log_bspline")(u)
    # not a rigid rotation of the same curve: the rotation angle between them varies
    diff = qp.multiply(moved, qp.conjugate(qp.multiply(r, base)))
    angle = 2 * np.arctan2(np.linalg.norm(diff[:, 1:], axis=1), np.abs(diff[:, 0]))
    assert angle.max() > np.radians(0.3)  # 0.47 deg on the seam, more for larger turns
    for method in ("slerp", "squad", "c2"):  # left-invariant methods
        a = qp.Curve(SEAM, method)(u)
        b = qp.Curve(qp.multiply(r, SEAM), method)(u)
        assert_same_rotation(b, qp.multiply(r, a), atol=1e-12)


def test_detours_where_the_logarithm_wraps_past_a_full_turn():
    # keys turning 50 deg at a time about z, 450 deg in all: between 350 and 400 deg the
    # quaternion passes -1 and its logarithm jumps from 175 deg about +z to 160 deg about -z
    keys = qp.from_axis_angle([0, 0, 1], np.radians(np.arange(0, 451, 50)))
    wrap = qp.path_metrics(keys, "log_bspline").path_length
    slerp = qp.path_metrics(keys, "slerp").path_length
    assert slerp == pytest.approx(np.radians(450), rel=1e-9)
    assert wrap > 1.3 * slerp
    # the same poses given as the other sign of the last keys, with shortest_path=False
    flipped = keys * np.where(np.arange(len(keys)) >= 8, -1.0, 1.0)[:, None]
    other = qp.path_metrics(flipped, "log_bspline", shortest_path=False).path_length
    assert abs(other - wrap) > 0.1


def test_sign_of_a_key_matters_without_shortest_path(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    u = np.linspace(0, 4, 101)
    a = qp.Curve(keys, "log_bspline", shortest_path=False)(u)
    flipped = keys.copy()
    flipped[2] *= -1
    b = qp.Curve(flipped, "log_bspline", shortest_path=False)(u)
    dots = np.abs(np.einsum("ij,ij->i", a, b))
    assert dots.min() < 0.99  # a different motion through the same poses
    # quatplan's default fixes the signs first: the same curve whichever sign a key has
    assert_same_rotation(
        qp.Curve(flipped, "log_bspline")(u), qp.Curve(keys, "log_bspline")(u), atol=1e-12
    )


def test_minus_one_has_no_logarithm():
    keys = np.array([[1.0, 0, 0, 0], [0.0, 1, 0, 0], [-1.0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"keys\[2\] is \(numerically\) -1"):
        qp.Curve(keys, "log_bspline", shortest_path=False)


def test_a_half_turn_step_takes_the_sign_that_has_a_logarithm():
    # there and back by a half turn: the tie-break of hemisphere_consistent gives the last key
    # -1 (no logarithm); both signs are as short a way, so the log spline takes +1
    keys = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [1.0, 0, 0, 0]])
    curve = qp.Curve(keys, "log_bspline")
    np.testing.assert_array_equal(curve.keys[2], [1.0, 0, 0, 0])
    u = np.linspace(0.0, 2.0, 41)
    assert qp.rotation_angle(curve(u), qp.Curve(-keys, "log_bspline")(u)).max() < 1e-12
    assert qp.rotation_angle(curve(np.arange(3.0)), keys).max() < 1e-12
    # a full turn in steps shorter than a half turn still reaches -1: refused, named
    z = qp.from_axis_angle([0.0, 0.0, 1.0], np.radians([120.0, 240.0, 360.0]))
    with pytest.raises(ValueError, match=r"keys\[5\] is \(numerically\) -1"):
        qp.Curve(np.concatenate((keys, z)), "log_bspline")


# ---- ends="repeated": the end condition of the paper's worked example (notebook 10) ---------

PU_KEYS = c2paper.key_poses()  # the four keys of Pu et al.'s example


def test_ends_default_is_natural_and_unchanged():
    u = np.linspace(0.0, 6.0, 121)
    default = qp.Curve(SEAM, "log_bspline")
    assert default.ends == "natural"
    np.testing.assert_array_equal(default(u), qp.Curve(SEAM, "log_bspline", ends="natural")(u))
    # the natural spline: zero second derivative of the logarithms' spline at both ends
    np.testing.assert_allclose(default.rotation_vectors([0.0, 6.0], 2), 0.0, atol=1e-12)


@pytest.mark.parametrize("bad", ["rest", "Repeated", "", None, 1])
def test_ends_refuses_other_values_by_name(bad):
    with pytest.raises(ValueError, match=r"Expected ends to be one of \['natural', 'repeated'\]"):
        qp.Curve(SEAM, "log_bspline", ends=bad)


def test_repeated_interpolates_the_keys_and_is_c2(rng):
    for keys, times in (
        (SEAM, None),
        (SEAM, np.array(examples.WELD_SEAM_TIMES)),
        (qp.hemisphere_consistent(random_unit_quaternions(rng, 6)), None),
    ):
        curve = qp.Curve(keys, "log_bspline", times=times, ends="repeated")
        assert_same_rotation(curve(curve.knots), curve.keys, atol=1e-13)
        assert qp.knot_smoothness(curve).c2
        # the spline in R^3 itself: value, slope and second derivative continuous at the knots
        inner = curve.knots[1:-1]
        for order in (0, 1, 2):
            left = curve.rotation_vectors(inner, order, side="left")
            right = curve.rotation_vectors(inner, order, side="right")
            scale = np.abs(curve.rotation_vectors(curve.knots, order)).max()
            np.testing.assert_allclose(left, right, atol=1e-12 * max(scale, 1.0))
        # and its angular velocity and acceleration too, one-sided at each knot
        for order in (1, 2):
            np.testing.assert_allclose(
                curve(inner, order, side="left"), curve(inner, order, side="right"), atol=1e-10
            )


def test_repeated_end_condition_unit_knots():
    # d0 = d1 makes p''(0) = d2 - d1 = 2 p'(0); d5 = d4 makes p''(3) = -2 p'(3)
    curve = qp.Curve(PU_KEYS, "log_bspline", ends="repeated")
    dp = curve.rotation_vectors([0.0, 3.0], 1)
    ddp = curve.rotation_vectors([0.0, 3.0], 2)
    np.testing.assert_allclose(ddp[0], 2.0 * dp[0], atol=1e-13)
    np.testing.assert_allclose(ddp[1], -2.0 * dp[1], atol=1e-13)
    # so the curvature of the R^3 curve is zero at both ends, but its second derivative is not
    np.testing.assert_allclose(c2paper.curvature(dp, ddp), 0.0, atol=1e-14)
    assert np.linalg.norm(ddp, axis=1).min() > 1.0


def test_repeated_end_condition_with_times():
    # with key times: p'' = 2 p' / dt0 at the first key and -2 p' / dt_last at the last
    times = np.array([0.0, 0.5, 2.0, 2.4, 4.0, 5.5, 7.0])
    curve = qp.Curve(SEAM, "log_bspline", times=times, ends="repeated")
    dp = curve.rotation_vectors(times[[0, -1]], 1)
    ddp = curve.rotation_vectors(times[[0, -1]], 2)
    np.testing.assert_allclose(ddp[0], 2.0 * dp[0] / (times[1] - times[0]), atol=1e-12)
    np.testing.assert_allclose(ddp[1], -2.0 * dp[1] / (times[-1] - times[-2]), atol=1e-12)
    # a C2 cubic spline through the logarithms is fixed by its end slopes: scipy's spline with
    # the same end slopes is the same curve
    from scipy.interpolate import make_interp_spline

    ref = make_interp_spline(times, 2.0 * curve.logs, k=3, bc_type=([(1, dp[0])], [(1, dp[1])]))
    t = np.linspace(times[0], times[-1], 301)
    np.testing.assert_allclose(curve.rotation_vectors(t), ref(t), atol=1e-12)
    # equally spaced times: the uniform curve, retimed
    uniform = qp.Curve(SEAM, "log_bspline", ends="repeated")
    timed = qp.Curve(SEAM, "log_bspline", times=2.0 * np.arange(7.0), ends="repeated")
    u = np.linspace(0.0, 6.0, 61)
    np.testing.assert_allclose(
        timed.rotation_vectors(2.0 * u), uniform.rotation_vectors(u), atol=1e-13
    )
    np.testing.assert_allclose(timed(2.0 * u, 1), uniform(u, 1) / 2.0, atol=1e-12)


def test_repeated_is_the_uniform_bspline_with_repeated_end_control_points():
    curve = qp.Curve(PU_KEYS, "log_bspline", ends="repeated")
    points = c2paper.logarithm_points(PU_KEYS)
    d = c2paper.control_points(points, "repeated")
    assert d.shape == (6, 3)
    np.testing.assert_allclose(d[0], d[1], atol=1e-15)  # one solve: to rounding
    np.testing.assert_allclose(d[-1], d[-2], atol=1e-15)
    u = np.linspace(0.0, 1.0, 21)
    for seg in range(3):
        for order in (0, 1, 2):
            np.testing.assert_allclose(
                curve.rotation_vectors(seg + u, order, side="left"),
                c2paper.bspline_points(d, seg, u, order),
                atol=1e-13,
            )
    # the print's control points (Table 2), within its rounding, but for d0 and d1's z
    # (printed 0.307 for 1.307: notebook 10)
    diff = np.abs(d - c2paper.PRINTED_CONTROL_POINTS)
    assert diff[2:].max() <= 0.0005 and diff[:2, :2].max() <= 0.0005
    np.testing.assert_allclose(d[:2, 2], 1.307, atol=0.0005)
    # the natural end condition is the default curve
    natural = c2paper.control_points(points, "natural")
    for seg in range(3):
        np.testing.assert_allclose(
            qp.Curve(PU_KEYS, "log_bspline").rotation_vectors(seg + u),
            c2paper.bspline_points(natural, seg, u),
            atol=1e-13,
        )


def test_repeated_through_two_keys():
    keys = SEAM[:2]
    curve = qp.Curve(keys, "log_bspline", ends="repeated")
    assert_same_rotation(curve(curve.knots), curve.keys, atol=1e-13)
    dp, ddp = curve.rotation_vectors([0.0, 1.0], 1), curve.rotation_vectors([0.0, 1.0], 2)
    np.testing.assert_allclose(ddp, np.array([[2.0], [-2.0]]) * dp, atol=1e-13)


def test_ends_reaches_every_function_that_takes_a_method():
    u = np.linspace(0.0, 3.0, 31)
    curve = qp.Curve(PU_KEYS, "log_bspline", ends="repeated")
    natural = qp.Curve(PU_KEYS, "log_bspline")
    assert np.abs(curve(u) - natural(u)).max() > 1e-3  # a different curve
    np.testing.assert_array_equal(
        qp.interpolate(PU_KEYS, u, "log_bspline", ends="repeated"), curve(u)
    )
    np.testing.assert_array_equal(
        qp.angular_velocity(PU_KEYS, u, "log_bspline", ends="repeated"), curve(u, 1)
    )
    np.testing.assert_array_equal(
        qp.angular_acceleration(PU_KEYS, u, "log_bspline", ends="repeated"), curve(u, 2)
    )
    assert qp.knot_smoothness(PU_KEYS, "log_bspline", ends="repeated").c2
    assert qp.path_metrics(PU_KEYS, "log_bspline", ends="repeated") == qp.path_metrics(curve)
    from quatplan.metrics import compare_methods, compare_timings

    both = compare_methods(
        PU_KEYS, ["log_bspline"], method_options={"log_bspline": {"ends": "repeated"}}
    )
    assert both["log_bspline"].metrics == qp.path_metrics(curve, per_segment=201)
    timed = compare_timings(
        PU_KEYS, ["log_bspline"], 1.0, 2.0, method_options={"log_bspline": {"ends": "repeated"}}
    )
    assert timed["log_bspline"].duration == qp.time_optimal(curve, 1.0, 2.0).duration


def test_rotation_vectors_refuses_bad_arguments():
    curve = qp.Curve(PU_KEYS, "log_bspline", ends="repeated")
    with pytest.raises(ValueError, match="order"):
        curve.rotation_vectors(0.5, 3)
    with pytest.raises(ValueError, match="side"):
        curve.rotation_vectors(0.5, 0, side="middle")
    with pytest.raises(ValueError, match="u"):
        curve.rotation_vectors(3.5)
