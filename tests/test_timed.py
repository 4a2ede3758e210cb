"""Key poses at non-uniform times: SQUAD is not C1 in real time; the time-weighted variant is."""

import numpy as np
import pytest

import quatplan as qp

KEYS = np.array(
    [
        qp.from_axis_angle(a, d, degrees=True)
        for a, d in [
            ((1, 0, 0), 0),
            ((1, 0, 0), 40),
            ((1, 1, 0), 70),
            ((0, 1, 1), 90),
            ((0, 0, 1), 110),
            ((1, 0, 1), 120),
        ]
    ]
)
TIMES = np.array([0.0, 0.5, 2.0, 2.4, 4.0, 5.0])


def fd_omega(method, t, e=1e-6, **kw):
    q = lambda x: qp.interpolate(KEYS, x, method, times=TIMES, **kw)  # noqa: E731
    dq = (q(t + e) - q(t - e)) / (2 * e)
    return 2 * qp.multiply(dq, qp.conjugate(q(t)))[:, 1:]


@pytest.mark.parametrize("method", ["slerp", "squad", "squad_timed", "spline"])
def test_real_time_angular_velocity_matches_finite_difference(method):
    t = np.array([0.3, 1.1, 2.2, 3.3, 4.5])
    om = qp.angular_velocity(KEYS, t, method, times=TIMES)
    np.testing.assert_allclose(om, fd_omega(method, t), atol=1e-8 * np.abs(om).max())


def test_uniform_squad_is_not_c1_in_real_time_the_timed_one_is():
    plain = qp.knot_smoothness(KEYS, "squad", times=TIMES)
    timed = qp.knot_smoothness(KEYS, "squad_timed", times=TIMES)
    assert min(k.omega_jump_rel for k in plain) > 0.3
    assert timed.c1 and max(k.omega_jump_rel for k in timed) < 1e-12
    assert not timed.c2  # still only C1
    spline = qp.knot_smoothness(KEYS, "spline", times=TIMES)
    assert spline.c2  # scipy's RotationSpline is C2
    assert "rad/t" in repr(timed)


def test_timed_controls_reduce_to_eq9_for_uniform_times():
    a, b = qp.squad_timed_controls(KEYS, np.arange(6.0) * 2.5)
    s = qp.squad_controls(KEYS)
    np.testing.assert_allclose(a, s, atol=1e-14)
    np.testing.assert_allclose(b, s, atol=1e-14)
    u = np.linspace(0, 5, 51)
    np.testing.assert_allclose(
        qp.interpolate(KEYS, u, "squad_timed"), qp.interpolate(KEYS, u), atol=1e-14
    )


@pytest.mark.parametrize("method", ["slerp", "squad", "squad_timed", "spline"])
def test_timed_curves_pass_through_keys_at_their_times(method):
    q = qp.interpolate(KEYS, TIMES, method, times=TIMES)
    dots = np.abs(np.einsum("ij,ij->i", q, KEYS))
    np.testing.assert_allclose(dots, 1, atol=1e-12)


def test_times_scale_rates():
    # Doubling every time halves the angular velocity and quarters the acceleration.
    for method in ("squad", "squad_timed", "spline"):
        w1 = qp.angular_velocity(KEYS, 1.7, method, times=TIMES)
        w2 = qp.angular_velocity(KEYS, 3.4, method, times=2 * TIMES)
        np.testing.assert_allclose(w2, w1 / 2, rtol=1e-9, atol=1e-12)
        a1 = qp.angular_acceleration(KEYS, 1.7, method, times=TIMES)
        a2 = qp.angular_acceleration(KEYS, 3.4, method, times=2 * TIMES)
        np.testing.assert_allclose(a2, a1 / 4, rtol=1e-6, atol=1e-9)


def test_spline_acceleration_matches_finite_difference():
    t = np.array([0.7, 2.2, 4.4])
    e = 1e-5
    fd = (
        qp.angular_velocity(KEYS, t + e, "spline", times=TIMES)
        - qp.angular_velocity(KEYS, t - e, "spline", times=TIMES)
    ) / (2 * e)
    np.testing.assert_allclose(
        qp.angular_acceleration(KEYS, t, "spline", times=TIMES), fd, atol=1e-6 * np.abs(fd).max()
    )


@pytest.mark.parametrize(
    "times, match",
    [
        ([0, 1, 1, 2, 3, 4], r"times\[2\] = 1\.0 is not greater than times\[1\] = 1\.0"),
        ([0, 2, 1, 3, 4, 5], r"times\[2\] = 1\.0 is not greater than times\[1\] = 2\.0"),
        ([0, 1, 2], r"times with shape \(6,\), one per key, got \(3,\)"),
        ([0, 1, np.nan, 3, 4, 5], r"times\[2\] contains NaN or inf"),
    ],
)
def test_bad_times(times, match):
    with pytest.raises(ValueError, match=match):
        qp.interpolate(KEYS, 0.5, "squad_timed", times=times)


def test_time_outside_range_names_the_argument_u():
    # The argument is u (a time here): the message names it and says the range is the times.
    with pytest.raises(ValueError, match=r"u = 5\.5 is outside \[0, 5\] \(the key times\)"):
        qp.angular_velocity(KEYS, 5.5, "squad", times=TIMES)


def test_controls_only_with_squad():
    with pytest.raises(ValueError, match=r"Unknown option\(s\) controls for method 'squad_timed'"):
        qp.interpolate(KEYS, 0.5, "squad_timed", controls=KEYS)


def test_path_metrics_show_the_impulse_of_slerp(paper_keys):
    slerp = qp.path_metrics(paper_keys, "slerp")
    squad = qp.path_metrics(paper_keys, "squad")
    assert slerp.peak_acceleration < 1e-9
    assert slerp.max_velocity_jump == pytest.approx(2.0376, abs=1e-4)
    assert squad.max_velocity_jump < 1e-12 and squad.peak_acceleration > 1
    # path length: SLERP is the shortest path through the keys (geodesic segments)
    assert slerp.path_length < squad.path_length
    theta = [2 * np.arccos(abs(paper_keys[i] @ paper_keys[i + 1])) for i in range(2)]
    assert slerp.path_length == pytest.approx(sum(theta), rel=1e-9)
    assert "largest |w| jump" in repr(slerp)


@pytest.mark.parametrize("ratio", [1e-3, 1e-2, 0.1, 12.0, 25.0, 100.0, 1e3])
def test_timed_squad_is_c1_at_every_interval_ratio(ratio, rng):
    # Large rotations (random keys) and neighbouring intervals in the ratio 1:ratio
    from quatplan.testing import random_unit_quaternions

    for _ in range(5):
        keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 6))
        times = np.cumsum([0, 1, ratio, 1, ratio, 1])
        rep = qp.knot_smoothness(keys, "squad_timed", times=times)
        assert rep.c1, rep
        a, b = qp.squad_timed_controls(keys, times)
        k = qp.hemisphere_consistent(keys)
        # every control within pi/4 (4-D angle) of its key: no exponent near pi, no wrap
        for c in (a, b):
            ang = 2 * np.arctan2(np.linalg.norm(c - k, axis=1), np.linalg.norm(c + k, axis=1))
            assert ang.max() <= np.pi / 4 + 1e-12


def test_the_mean_rate_weighting_of_numpy_quaternion_wraps_and_loses_c1():
    # The weighting quatplan does not use: T_i = (L_(i-1)/dt_(i-1) + L_i/dt_i)/2. Its exponent
    # (L_(i-1) r - L_i)/4 with r = dt_i/dt_(i-1) passes pi for large ratios: C1 is lost.
    from quatplan._algebra import _conjugate, _exp_vec, _log_vec, _multiply

    keys = qp.keys_from_axis_angles(
        [((1, 0, 0), 0), ((0, 0, 1), 150), ((1, 0, 0), 160), ((0, 1, 0), 170)]
    )
    k = qp.hemisphere_consistent(keys)
    for ratio, c1 in ((2.0, True), (30.0, False)):
        times = np.array([0.0, 1.0, 1.0 + ratio, 2.0 + ratio])
        L = _log_vec(_multiply(_conjugate(k[:-1]), k[1:]))
        dt = np.diff(times)
        a, b = k.copy(), k.copy()
        r_out = (dt[1:] / dt[:-1])[:, None]
        r_in = (dt[:-1] / dt[1:])[:, None]
        a[1:-1] = _multiply(k[1:-1], _exp_vec(0.25 * (-L[1:] + L[:-1] * r_out)))
        b[1:-1] = _multiply(k[1:-1], _exp_vec(-0.25 * (L[1:] * r_in - L[:-1])))
        curve = qp.SquadCurve(k, times=times, shortest_path=False)
        curve._build(a, b)  # the same SQUAD kernel with the other controls
        assert qp.knot_smoothness(curve).c1 is c1
        assert qp.knot_smoothness(keys, "squad_timed", times=times).c1
