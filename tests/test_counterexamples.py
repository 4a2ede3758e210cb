"""Each Hopf blind spot of notebook 06, asserted: what the picture shows, what really happens."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import counterexamples as cx

Q0 = qp.from_axis_angle([1, 1, 0], 0.7)


def test_a_fibre_motion_collapses_to_one_point():
    keys = cx.fibre_motion(Q0, [0.0, 1.0, 2.5])
    u = np.linspace(0, 2, 401)
    for method in ("slerp", "squad"):
        p = qp.hopf_curve(keys, u, method)
        assert np.ptp(p, axis=0).max() < 1e-12  # one point on the sphere
        speed = np.linalg.norm(qp.angular_velocity(keys, u, method), axis=1)
        assert speed.min() > 0.5  # while the arm turns
    # the other body axes do move
    axes = qp.body_axes(qp.interpolate(keys, u, "squad"))
    assert np.ptp(axes[:, 0, :], axis=0).max() > 0.5


def test_b_hidden_kink_fools_the_eye():
    keys = cx.hidden_kink(Q0, [0.6, 0.0, 0.4], extra_about_y=0.9)
    rep = qp.knot_smoothness(keys, "slerp")
    assert rep[0].omega_jump == pytest.approx(0.9, rel=1e-12)  # a real kink, 0.9 rad/u
    assert rep[0].hopf_tangent_angle < 1e-12  # invisible in the picture
    # the Hopf image's velocity is the same on both sides (speed included)
    left = qp.hopf_velocity(keys, 1.0, "slerp", side="left")
    right = qp.hopf_velocity(keys, 1.0, "slerp", side="right")
    np.testing.assert_allclose(left, right, atol=1e-14)
    # the body x and z traces expose it; the y trace (the Hopf image) does not
    ang = np.degrees(qp.axis_tangent_angles(keys, "slerp"))[0]
    assert ang[0] > 30 and ang[2] > 30 and ang[1] < 1e-10


def test_c_smooth_motion_with_a_folding_image_is_a_false_alarm():
    u = np.linspace(-1, 1, 2001)
    q, w = cx.folding_motion(u, beta=0.8, spin=1.5)
    # smooth: the closed-form angular velocity matches finite differences and never stops
    dq = np.gradient(q, u, axis=0)
    fd = 2 * qp.multiply(qp.conjugate(q), dq)[:, 1:]
    np.testing.assert_allclose(fd[5:-5], w[5:-5], atol=2e-6)
    assert np.linalg.norm(w, axis=1).min() >= 1.5 - 1e-12
    # its Hopf image folds back at u = 0 (turning angle 180 deg) ...
    e = 1e-3
    qs, _ = cx.folding_motion(np.array([-e, 0.0, e]))
    p = qp.hopf(qs)
    assert np.degrees(qp.turning_angle(p[0], p[1], p[2])) == pytest.approx(180.0, abs=1e-6)
    # ... while the body x and z traces go straight on
    axes = qp.body_axes(qs)
    for j in (0, 2):
        assert np.degrees(qp.turning_angle(*axes[:, j, :])) < 0.2


def test_d_short_and_long_way_end_at_the_same_pose():
    q1 = qp.from_axis_angle([0, 0, 1], 1.0)
    t = np.linspace(0, 1, 101)
    short, long_ = cx.short_and_long_way(Q0, qp.multiply(q1, Q0), t)
    np.testing.assert_allclose(
        qp.rotate(short[-1], np.eye(3)), qp.rotate(long_[-1], np.eye(3)), atol=1e-12
    )
    np.testing.assert_allclose(short[-1], -long_[-1], atol=1e-12)  # q and -q
    np.testing.assert_allclose(qp.hopf(short[-1]), qp.hopf(long_[-1]), atol=1e-12)
    # the long way turns by 2 pi - 1 instead of 1 rad, and its image leaves the short arc
    ang_short = 2 * np.arccos(np.clip(abs(short[0] @ short[-1]), -1, 1))
    step_long = 2 * np.arcsin(np.linalg.norm(np.diff(long_, axis=0), axis=1) / 2).sum()
    assert ang_short == pytest.approx(1.0, abs=1e-9)
    assert 2 * step_long == pytest.approx(2 * np.pi - 1.0, abs=1e-3)
    gap = np.linalg.norm(qp.hopf(short) - qp.hopf(long_), axis=1).max()
    assert gap > 0.5


def test_e_speed_jump_is_invisible_in_every_picture():
    keys = cx.speed_jump([0, 0, 1], [0.0, 0.3, 1.5])
    rep = qp.knot_smoothness(keys, "slerp")
    assert rep[0].omega_jump == pytest.approx(0.9, rel=1e-12)
    assert rep[0].hopf_tangent_angle < 1e-12
    ang = qp.axis_tangent_angles(keys, "slerp")[0]
    assert ang[0] < 1e-12 and ang[1] < 1e-12 and np.isnan(ang[2])  # z axis does not move


def test_body_axes_and_turning_angle_validation():
    axes = qp.body_axes(qp.from_axis_angle([0, 0, 1], np.pi / 2))
    np.testing.assert_allclose(axes[0], [0, 1, 0], atol=1e-15)
    assert qp.turning_angle([0, 0, 0], [1, 0, 0], [2, 0, 0]) == 0
    with pytest.raises(ValueError, match=r"at with shape \(\.\.\., 3\)"):
        qp.turning_angle([0, 0, 0], [1, 0], [2, 0, 0])
