"""Method "c2": C2 through every key at its time, from rest to rest, frame-invariant."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples
from quatplan.testing import assert_same_rotation, random_unit_quaternions

SEAM = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
TIMES = np.array(examples.WELD_SEAM_TIMES)


def one_sided(curve, order):
    n = curve.n_keys
    left = curve.on_segments(np.arange(n - 2), np.ones(n - 2), order)
    right = curve.on_segments(np.arange(1, n - 1), np.zeros(n - 2), order)
    return left, right


@pytest.mark.parametrize("ends", ["rest", "natural"])
@pytest.mark.parametrize("times", [None, TIMES, np.array([0, 0.01, 3, 3.02, 10, 10.5, 400])])
def test_c2_at_every_knot_and_exact_at_the_keys(ends, times):
    curve = qp.Curve(SEAM, "c2", times=times, ends=ends)
    for order in (1, 2):
        left, right = one_sided(curve, order)
        scale = np.abs(right).max()
        np.testing.assert_allclose(left, right, atol=1e-12 * scale)
    for side in ("left", "right"):
        assert_same_rotation(curve(curve.knots, side=side), SEAM, atol=1e-14)
    assert qp.knot_smoothness(curve).c2


def test_rest_ends_and_natural_ends():
    rest = qp.Curve(SEAM, "c2", times=TIMES)
    ends = TIMES[[0, -1]]
    np.testing.assert_allclose(rest(ends, 1), 0, atol=1e-15)
    np.testing.assert_allclose(rest(ends, 2), 0, atol=1e-14)
    natural = qp.Curve(SEAM, "c2", times=TIMES, ends="natural")
    np.testing.assert_allclose(natural(ends, 2), 0, atol=1e-13)
    assert np.linalg.norm(natural(ends, 1), axis=1).min() > 0.01  # moving at the ends
    assert qp.path_metrics(rest).starts_and_ends_at_rest
    assert not qp.path_metrics(qp.Curve(SEAM, "spline", times=TIMES)).starts_and_ends_at_rest


def test_two_keys_rest_is_minimum_jerk_natural_is_slerp():
    keys = SEAM[[0, 3]]
    h = np.linspace(0, 1, 21)
    rest = qp.Curve(keys, "c2")(h)
    s = 10 * h**3 - 15 * h**4 + 6 * h**5
    assert_same_rotation(rest, qp.slerp(keys[0], keys[1], s), atol=1e-14)
    assert_same_rotation(
        qp.Curve(keys, "c2", ends="natural")(h), qp.slerp(keys[0], keys[1], h), atol=1e-14
    )


def test_invariant_under_a_change_of_world_or_body_frame(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 6))
    times = np.cumsum(rng.uniform(0.3, 2.0, 6))
    r = random_unit_quaternions(rng, 1)[0]
    u = np.linspace(times[0], times[-1], 97)
    base = qp.Curve(keys, "c2", times=times)(u)
    world = qp.Curve(qp.multiply(r, keys), "c2", times=times)(u)
    body = qp.Curve(qp.multiply(keys, r), "c2", times=times)(u)
    assert_same_rotation(world, qp.multiply(r, base), atol=1e-12)
    assert_same_rotation(body, qp.multiply(base, r), atol=1e-12)


def test_holds_stop_by_default_or_pass():
    keys = np.array([SEAM[0], SEAM[2], SEAM[2], SEAM[4]])
    stop = qp.knot_smoothness(keys, "c2")
    assert stop.c2 and stop.max_hold_excursion == 0.0
    curve = qp.Curve(keys, "c2")
    np.testing.assert_allclose(curve([1.0, 1.5, 2.0], 1), 0, atol=1e-15)
    passing = qp.knot_smoothness(keys, "c2", holds="pass")
    assert passing.c2 and passing.max_hold_excursion > np.radians(1)
    with pytest.raises(ValueError, match=r"holds to be one of \['pass', 'stop'\]"):
        qp.Curve(keys, "c2", holds="wait")
    with pytest.raises(ValueError, match=r"ends to be one of \['natural', 'rest'\]"):
        qp.Curve(keys, "c2", ends="free")


def test_half_turn_steps_are_fine():
    steps = qp.from_axis_angle([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0]], np.pi)
    keys = [np.array([1.0, 0, 0, 0])]
    for s in steps:
        keys.append(qp.multiply(keys[-1], s))
    curve = qp.Curve(np.array(keys), "c2")
    assert qp.knot_smoothness(curve).c2
    assert np.all(np.isfinite(curve(np.linspace(0, 4, 401), 2)))


def _near_hold():
    from scipy.spatial.transform import Rotation

    # KUKA A, B, C rows 0,0,0 / 90,0,0 / 90.0001,0,0 / 0,0,45: a held pose as a robot exports
    # it, rounded to 1e-4 deg
    return qp.from_scipy(
        Rotation.from_euler(
            "ZYX", [[0, 0, 0], [90, 0, 0], [90.0001, 0, 0], [0, 0, 45]], degrees=True
        )
    )


def test_a_hold_within_export_rounding_holds_still():
    keys = _near_hold()
    step = qp.rotation_angle(keys[1], keys[2])
    assert 1e-6 < step < qp.HOLD_TOL
    for times in (None, [0.0, 1.0, 1.5, 4.0]):
        curve = qp.Curve(keys, "c2", times=times)
        lo, hi = curve.knots[1], curve.knots[2]
        q = curve(np.linspace(lo, hi, 2001))
        away = np.minimum(qp.rotation_angle(q, keys[1]), qp.rotation_angle(q, keys[2]))
        assert away.max() <= step  # within the two poses' distance
        np.testing.assert_allclose(curve(np.array([lo, hi]), 1), 0.0, atol=1e-12)
        (h,) = qp.hold_excursions(curve)
        assert h.segment == 1 and h.step == pytest.approx(step) and h.max_angle <= step
    # holding only exact repeats (the former 1e-9 rad), c2 swings 22.7 deg between them
    swing = qp.hold_excursions(qp.Curve(keys, "c2", hold_tol=1e-9), hold_tol=step)
    assert round(swing[0].max_angle_deg, 1) == 22.7
    assert qp.hold_excursions(qp.Curve(keys, "c2", hold_tol=0.0)) == []


@pytest.mark.parametrize("bad", [-1e-6, float("nan"), float("inf"), "0.001", True])
def test_a_bad_hold_tolerance_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="hold_tol"):
        qp.Curve(_near_hold(), "c2", hold_tol=bad)
    with pytest.raises(ValueError, match="hold_tol"):
        qp.hold_excursions(_near_hold(), "squad", hold_tol=bad)
