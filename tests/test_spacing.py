"""quatplan.centripetal_times: key times from the geometry (uniform, centripetal, chord length)."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples

# turns of 10, 40 and 90 degrees about z: hand-computable intervals
ANGLES_DEG = [0.0, 10.0, 50.0, 140.0]
KEYS = qp.from_axis_angle([0, 0, 1], ANGLES_DEG, degrees=True)
STEPS = np.radians([10.0, 40.0, 90.0])


def test_in_the_public_api():
    assert "centripetal_times" in qp.__all__
    assert qp.centripetal_times.__doc__ and "-q" in qp.centripetal_times.__doc__


@pytest.mark.parametrize(
    "exponent, expected",
    [
        (0.0, [0.0, 1.0, 2.0, 3.0]),
        # chord length: 10 : 40 : 90 degrees of 140
        (1.0, [0.0, 3 * 10 / 140, 3 * 50 / 140, 3.0]),
        # centripetal: sqrt(10) : sqrt(40) : sqrt(90) = 1 : 2 : 3 (of 6)
        (0.5, [0.0, 0.5, 1.5, 3.0]),
    ],
)
def test_hand_computed(exponent, expected):
    t = qp.centripetal_times(KEYS, duration=3.0, exponent=exponent)
    np.testing.assert_allclose(t, expected, rtol=0, atol=1e-14)
    assert t[0] == 0.0 and t[-1] == 3.0


def test_default_is_centripetal_over_one():
    t = qp.centripetal_times(KEYS)
    np.testing.assert_allclose(t, [0.0, 1 / 6, 3 / 6, 1.0], atol=1e-15)


def test_intermediate_exponent_and_scaling():
    e = 0.3
    d = STEPS**e
    expected = np.concatenate(([0.0], np.cumsum(d))) / d.sum()
    for duration in (1e-6, 1.0, 7.5, 1e6):
        t = qp.centripetal_times(KEYS, duration, e)
        np.testing.assert_allclose(t, duration * expected, rtol=1e-14, atol=0)
        assert t[-1] == duration


def test_angle_is_the_shortest_one_and_the_sign_does_not_matter():
    rng = np.random.default_rng(5)
    keys = qp.normalize(rng.normal(size=(9, 4)))
    flipped = keys * np.where(rng.integers(0, 2, 9) == 1, -1.0, 1.0)[:, None]
    for e in (0.0, 0.5, 1.0):
        np.testing.assert_allclose(
            qp.centripetal_times(flipped, 2.0, e),
            qp.centripetal_times(keys, 2.0, e),
            rtol=0,
            atol=1e-13,
        )
    # a 350 degree turn is a 10 degree one the other way
    keys = qp.from_axis_angle([0, 0, 1], [0.0, 350.0, 310.0], degrees=True)
    np.testing.assert_allclose(qp.centripetal_times(keys, 3.0, 1.0), [0.0, 0.6, 3.0], atol=1e-13)


def test_holds_get_the_mean_moving_interval():
    # keys 1 and 2 are the same pose (also given with the other sign): a hold
    keys = qp.from_axis_angle([0, 0, 1], [0.0, 10.0, 10.0, 50.0], degrees=True)
    keys[2] = -keys[2]
    t = qp.centripetal_times(keys, 3.0, 0.5)
    # moving intervals 1 and 2 (sqrt 10 : sqrt 40), the hold their mean 1.5: of 4.5
    np.testing.assert_allclose(t, [0.0, 3 / 4.5, 3 * 2.5 / 4.5, 3.0], atol=1e-14)
    assert np.all(np.diff(t) > 0)
    qp.Curve(keys, "c2", t)  # a curve takes these times


def test_a_hold_within_the_tolerance_and_a_near_hold_beyond_it():
    base = qp.from_axis_angle([0, 0, 1], 0.3)
    # 1e-6 rad (below 0.001 deg): a pose repeated to an export's rounding; 1e-4 rad: a move
    for small, is_hold in ((0.5 * qp.HOLD_TOL, True), (1e-6, True), (1e-4, False)):
        keys = np.array(
            [[1.0, 0, 0, 0], base, qp.multiply(base, qp.from_axis_angle([1, 0, 0], small))]
        )
        t = qp.centripetal_times(keys, 1.0, 1.0)
        share = (t[2] - t[1]) / (t[1] - t[0])
        if is_hold:
            assert share == pytest.approx(1.0, rel=1e-12)
        else:
            assert share == pytest.approx(small / 0.3, rel=1e-6)


def test_no_interval_below_a_billionth_of_the_duration():
    # a turn of 2e-5 rad (just beyond a hold) beside 20,000 half turns: its chord share,
    # 3.2e-10 of the duration, is held at 1e-9
    half = qp.from_axis_angle([0, 0, 1], np.pi * np.arange(20001))
    keys = np.vstack([half, qp.multiply(half[-1], qp.from_axis_angle([1, 0, 0], 2e-5))])
    t = qp.centripetal_times(keys, 1.0, 1.0)
    assert (t[-1] - t[-2]) == pytest.approx(1e-9, rel=1e-6)
    qp.Curve(keys, "slerp", t)


def test_all_keys_one_pose_gives_uniform_times():
    keys = np.tile([0.6, 0.8, 0.0, 0.0], (4, 1))
    np.testing.assert_allclose(qp.centripetal_times(keys, 3.0), [0, 1, 2, 3], atol=1e-15)


def test_two_keys():
    np.testing.assert_array_equal(qp.centripetal_times(KEYS[:2], 2.5), [0.0, 2.5])


def test_times_shape_a_path_close_to_slerps():
    # the first five keys of the weld seam, with a 10 ms first interval, and centripetal
    keys = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)[:5]
    slerp = qp.path_metrics(keys, "slerp").path_length
    bad = qp.path_metrics(keys, "c2", times=[0, 0.01, 1, 2, 3]).path_length
    good = qp.path_metrics(keys, "c2", times=qp.centripetal_times(keys, 3.0)).path_length
    assert bad > 3 * slerp
    assert good < 1.1 * slerp
    # the README's numbers (check --spacing)
    assert (round(bad, 2), round(good, 2), round(slerp, 2)) == (5.81, 1.48, 1.44)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(keys=[[1.0, 0, 0, 0]]), "at least 2 key quaternions in keys"),
        (dict(keys=[[1.0, 0, 0, 0], [1.0, 1, 0, 0]]), r"keys\[1\] has norm"),
        (dict(keys=[1.0, 0, 0, 0]), "keys with shape"),
        (dict(keys=KEYS, duration=0.0), "duration to be > 0"),
        (dict(keys=KEYS, duration=-1.0), "duration to be > 0"),
        (dict(keys=KEYS, duration=np.inf), "duration to be finite"),
        (dict(keys=KEYS, duration="1"), "duration to be a number"),
        (dict(keys=KEYS, exponent=1.5), r"exponent = 1.5 is outside \[0, 1\]"),
        (dict(keys=KEYS, exponent=-0.1), "exponent = -0.1 is outside"),
        (dict(keys=KEYS, exponent=np.nan), "exponent contains NaN"),
        (dict(keys=KEYS, exponent=[0.5, 0.5]), "exponent to be a number"),
    ],
)
def test_refusals(kwargs, match):
    with pytest.raises(ValueError, match=match):
        qp.centripetal_times(**kwargs)
    with pytest.raises(ValueError, match="exponent"):
        qp.centripetal_times(KEYS, exponent="0.5")
