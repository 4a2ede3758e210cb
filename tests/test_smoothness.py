"""Knot smoothness: C1/C2 jumps, angular acceleration, and the Hopf tangent angle."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples
from quatplan.app.paper import paper_key_poses
from quatplan.testing import random_unit_quaternions


def test_paper_example_slerp_kinks_squad_is_c1(paper_keys):
    slerp = qp.knot_smoothness(paper_keys, "slerp")
    squad = qp.knot_smoothness(paper_keys, "squad")
    assert len(slerp) == len(squad) == 1
    assert not slerp.c1 and slerp[0].omega_jump > 2.0
    assert squad.c1 and squad[0].omega_jump < 1e-13
    # SQUAD is only C1: its angular acceleration jumps at K.
    assert not squad.c2 and squad[0].alpha_jump_rel > 0.05
    # What the eye is asked to judge in Fig. 2: a 153.5 deg turn for SLERP, none for SQUAD.
    assert slerp[0].hopf_tangent_angle_deg == pytest.approx(153.47, abs=0.01)
    assert squad[0].hopf_tangent_angle_deg < 1e-5


def test_omega_jump_matches_one_sided_values(paper_keys):
    rep = qp.knot_smoothness(paper_keys, "slerp")
    wl = qp.angular_velocity(paper_keys, 1.0, "slerp", side="left")
    wr = qp.angular_velocity(paper_keys, 1.0, "slerp", side="right")
    np.testing.assert_allclose(rep[0].omega_left, wl)
    np.testing.assert_allclose(rep[0].omega_jump, np.linalg.norm(wr - wl))


@pytest.mark.parametrize("method", ["slerp", "squad"])
@pytest.mark.parametrize("frame", ["world", "body"])
def test_angular_acceleration_matches_central_difference(method, frame, rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    u = np.array([0.3, 1.45, 2.7, 3.2])
    e = 1e-5
    fd = (
        qp.angular_velocity(keys, u + e, method, frame=frame)
        - qp.angular_velocity(keys, u - e, method, frame=frame)
    ) / (2 * e)
    acc = qp.angular_acceleration(keys, u, method, frame=frame)
    scale = max(np.abs(fd).max(), 1.0)
    np.testing.assert_allclose(acc, fd, atol=1e-7 * scale)


def test_slerp_angular_acceleration_is_zero(paper_keys):
    acc = qp.angular_acceleration(paper_keys, np.linspace(0, 2, 9), "slerp")
    np.testing.assert_allclose(acc, 0, atol=1e-9)


def test_alpha_jump_same_in_both_frames(paper_keys):
    al = {
        f: qp.angular_acceleration(paper_keys, 1.0, "squad", frame=f, side="left")
        for f in ("world", "body")
    }
    ar = {
        f: qp.angular_acceleration(paper_keys, 1.0, "squad", frame=f, side="right")
        for f in ("world", "body")
    }
    np.testing.assert_allclose(
        np.linalg.norm(ar["world"] - al["world"]),
        np.linalg.norm(ar["body"] - al["body"]),
        rtol=1e-7,
    )


def test_hopf_velocity_matches_finite_difference(paper_keys):
    u = np.array([0.25, 0.9, 1.6])
    e = 1e-6
    for method in ("slerp", "squad"):
        fd = (
            qp.hopf_curve(paper_keys, u + e, method) - qp.hopf_curve(paper_keys, u - e, method)
        ) / (2 * e)
        np.testing.assert_allclose(qp.hopf_velocity(paper_keys, u, method), fd, atol=1e-8)


def test_hopf_tangent_angle_undefined_when_image_stops():
    # A motion about the body y-axis only: the Hopf image does not move, the angle is NaN.
    q0 = qp.from_axis_angle([1, 0, 0], 0.4)
    keys = np.stack([qp.multiply(q0, qp.from_axis_angle([0, 1, 0], a)) for a in (0, 0.5, 1.3)])
    rep = qp.knot_smoothness(keys, "slerp")
    assert np.isnan(rep[0].hopf_tangent_angle)
    assert "undefined" in repr(rep)


def test_two_keys_have_no_interior_knot(paper_keys):
    rep = qp.knot_smoothness(paper_keys[:2], "squad")
    assert len(rep) == 0 and rep.c1 and "no interior knots" in repr(rep)


def test_repr_is_a_table(paper_keys):
    text = repr(qp.knot_smoothness(paper_keys, "slerp"))
    assert "Knot smoothness of slerp" in text and "153.472" in text and " no " in text


def test_rows_and_rtol(paper_keys):
    rows = qp.knot_smoothness(paper_keys, "squad").rows()
    assert rows[0]["C1"] is True and rows[0]["knot"] == 1
    assert qp.knot_smoothness(paper_keys, "squad", rtol=0.1).c2  # 5.6% < 10%
    with pytest.raises(ValueError, match="rtol to be a finite number >= 0"):
        qp.knot_smoothness(paper_keys, rtol=-1)


def test_a_kink_beside_a_very_fast_segment_is_still_a_kink():
    # issue 15: KUKA A, B, C rows at 0, 1e-7, 1, 2, 3 s; against the path's peak speed (the
    # 1e-7 s segment's, 1.7e6 rad/s) slerp's corners of 139 and 90 deg at knots 2 and 3 looked
    # like rounding, and squad_timed's acceleration jump at knot 2 (1.86 -> 2.71) like none
    from scipy.spatial.transform import Rotation

    keys = qp.from_scipy(
        Rotation.from_euler(
            "ZYX", [[0, 0, 0], [10, 0, 0], [0, 0, 20], [0, 30, 0], [40, 0, 0]], degrees=True
        )
    )
    rep = qp.knot_smoothness(keys, "slerp", times=[0, 1e-7, 1, 2, 3])
    assert [k.c1 for k in rep] == [False, False, False]
    assert [round(k.omega_jump, 3) for k in rep[1:]] == [0.885, 1.29]
    assert rep[1].omega_jump_rel > 1 and rep[2].omega_jump_rel > 1
    rep = qp.knot_smoothness(keys, "squad_timed", times=[0, 1e-4, 1, 2, 3])
    assert [k.c1 for k in rep] == [True, True, True]
    assert [k.c2 for k in rep] == [False, False, False]
    left, right = np.linalg.norm(rep[1].alpha_left), np.linalg.norm(rep[1].alpha_right)
    assert (round(left, 2), round(right, 2)) == (1.86, 2.71)


def _kuka(*rows):
    from scipy.spatial.transform import Rotation

    return qp.from_scipy(Rotation.from_euler("ZYX", rows, degrees=True))


def test_a_swing_between_keys_that_barely_move_is_found_for_every_method_but_slerp():
    # two poses 1 deg apart between 90 deg turns: every smooth method swings 11-22 deg away
    keys = _kuka([0, 0, 0], [90, 0, 0], [91, 0, 0], [0, 0, 45])
    step = qp.rotation_angle(keys[1], keys[2])
    expected = {"squad": 11.0, "squad_timed": 11.0, "spline": 14.8, "c2": 22.4, "log_bspline": 13.4}
    for method in qp.METHODS:
        swings = qp.segment_swings(keys, method)
        if method == "slerp":
            assert swings == []
        if method in expected:
            assert [s.segment for s in swings] == [1]
            assert round(swings[0].max_angle_deg, 1) == expected[method]
        for s in swings:  # any method's record is where its curve is
            assert s.step == pytest.approx(qp.rotation_angle(keys[s.segment], keys[s.segment + 1]))
            q = qp.Curve(keys, method)(np.array([s.at]))
            a, b = (qp.rotation_angle(q, keys[s.segment + j])[0] for j in (0, 1))
            assert min(a, b) == pytest.approx(s.max_angle, rel=1e-12)
    assert step == pytest.approx(np.radians(1.0))


def test_no_swing_where_the_keys_are_far_apart_or_a_hold():
    for keys, times in (
        (paper_key_poses(), None),
        (qp.keys_from_axis_angles(examples.WELD_SEAM_POSES), examples.WELD_SEAM_TIMES),
    ):
        for method in qp.METHODS:
            assert qp.segment_swings(keys, method, times=times) == []
    held = _kuka([0, 0, 0], [90, 0, 0], [90.0001, 0, 0], [0, 0, 45])
    assert qp.segment_swings(held, "squad") == []  # a hold: hold_excursions's
    assert qp.segment_swings(held, "squad", hold_tol=0.0)[0].segment == 1


def test_knots_clearly_c2_never_contradicts_the_verdict():
    # the spline's construction check trusts knots_clearly_c2 instead of the full verdict:
    # it may only say True where knot_jumps calls every knot C2 (for C1 methods it must say
    # False, for C2 ones it should say True)
    from quatplan.smoothness import knot_jumps, knots_clearly_c2

    rng = np.random.default_rng(2020)
    for trial in range(12):
        n = int(rng.integers(3, 9))
        keys = qp.hemisphere_consistent(qp.normalize(rng.normal(size=(n, 4))))
        times = None if trial % 2 else np.cumsum(rng.uniform(0.1, 5.0, n))
        for method in qp.METHODS:
            try:
                curve = qp.Curve(keys, method, times)
            except ValueError:
                continue
            clear = knots_clearly_c2(curve)
            assert not clear or bool(knot_jumps(curve)[-1].all()), (trial, method)
            if method in ("c2", "log_bspline"):
                assert clear, (trial, method)
