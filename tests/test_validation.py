"""Bad input is refused with a ValueError that names the argument and what was wrong."""

import re

import numpy as np
import pytest

import quatplan as qp
from quatplan.app.paper import paper_key_poses

Q = qp.from_axis_angle([1, 0, 0], 0.3)
KEYS = paper_key_poses()


@pytest.mark.parametrize(
    "call, match",
    [
        (
            lambda: qp.slerp([1, 0, 0], Q, 0.5),
            r"q0 with shape \(\.\.\., 4\), got array with shape \(3,\)",
        ),
        (
            lambda: qp.hopf(np.ones((2, 5))),
            r"q with shape \(\.\.\., 4\), got array with shape \(2, 5\)",
        ),
        (lambda: qp.interpolate(KEYS[None], 0.5), r"keys with shape \(n, 4\)"),
        (lambda: qp.from_axis_angle([1, 0], 0.1), r"axis with shape \(\.\.\., 3\)"),
        (lambda: qp.rotate(Q, [1, 2]), r"v with shape \(\.\.\., 3\)"),
        (lambda: qp.slerp("abc", Q, 0.5), r"q0 to be a numeric array"),
    ],
)
def test_wrong_shape_or_type(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nan_and_inf_are_refused_with_index(bad):
    keys = KEYS.copy()
    keys[1, 2] = bad
    with pytest.raises(ValueError, match=r"keys\[1\] contains NaN or inf"):
        qp.interpolate(keys, 0.5)
    with pytest.raises(ValueError, match=r"u\[2\] contains NaN or inf"):
        qp.interpolate(KEYS, [0.1, 0.2, bad])
    with pytest.raises(ValueError, match=r"t contains NaN or inf"):
        qp.slerp(Q, Q, bad)
    with pytest.raises(ValueError, match=r"angle contains NaN or inf"):
        qp.from_axis_angle([1, 0, 0], bad)


def test_zero_quaternion():
    keys = KEYS.copy()
    keys[2] = 0
    with pytest.raises(ValueError, match=r"keys\[2\] is a zero quaternion"):
        qp.interpolate(keys, 0.5, normalize=True)
    with pytest.raises(ValueError, match=r"q is a zero quaternion"):
        qp.normalize([0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"q\[1\] is a zero quaternion"):
        qp.inverse([[1, 0, 0, 0], [0, 0, 0, 0]])


def test_zero_axis():
    with pytest.raises(ValueError, match=r"axis\[1\] is a zero vector"):
        qp.from_axis_angle([[1, 0, 0], [0, 0, 0]], 0.5)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: qp.slerp(Q, Q, 1.5), r"t = 1\.5 is outside \[0, 1\]"),
        (lambda: qp.slerp(Q, Q, [0.2, -0.1]), r"t\[1\] = -0\.1 is outside \[0, 1\]"),
        (lambda: qp.squad_segment(Q, Q, Q, Q, 2.0), r"h = 2\.0 is outside \[0, 1\]"),
        (lambda: qp.interpolate(KEYS, 2.0001), r"u = 2\.0001 is outside \[0, 2\]"),
        (lambda: qp.angular_velocity(KEYS, [0, -1e-9]), r"u\[1\] = -1e-09 is outside \[0, 2\]"),
    ],
)
def test_parameter_out_of_range(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize(
    "fn",
    [qp.squad_controls, lambda k: qp.interpolate(k, 0.0), lambda k: qp.angular_velocity(k, 0.0)],
)
def test_fewer_than_two_keys(fn):
    with pytest.raises(ValueError, match="at least 2 key quaternions in keys, got 1"):
        fn(KEYS[:1])


def test_non_unit_norm_names_index_norm_and_remedy():
    keys = KEYS.copy()
    keys[1] *= 1.001
    with pytest.raises(ValueError, match=r"keys\[1\] has norm 1\.001, not 1 .*normalize=True"):
        qp.squad_controls(keys)
    np.testing.assert_allclose(
        qp.squad_controls(keys, normalize=True), qp.squad_controls(KEYS), atol=1e-15
    )
    with pytest.raises(ValueError, match=r"q0 has norm 2, not 1"):
        qp.slerp(2 * Q, Q, 0.5)
    with pytest.raises(ValueError, match=r"q has norm"):
        qp.hopf([1, 1, 0, 0])


def test_unit_tolerance_is_documented_value():
    q = Q * (1 + 0.9 * qp.UNIT_NORM_TOL)
    qp.hopf(q)  # accepted
    with pytest.raises(ValueError, match="tolerance 1e-06"):
        qp.hopf(Q * (1 + 2 * qp.UNIT_NORM_TOL))


@pytest.mark.parametrize(
    "call, match",
    [
        (
            lambda: qp.interpolate(KEYS, 0.5, method="cubic"),
            re.escape(f"method to be one of {sorted(qp.METHODS)}, got 'cubic'"),
        ),
        (lambda: qp.angular_velocity(KEYS, 0.5, frame="tool"), r"frame to be one of"),
        (lambda: qp.angular_velocity(KEYS, 0.5, side="both"), r"side to be one of"),
        (
            lambda: qp.interpolate(KEYS, 0.5, method="slerp", controls=KEYS),
            r"Unknown option\(s\) controls for method 'slerp' \(its options: none\)",
        ),
        (
            lambda: qp.interpolate(KEYS, 0.5, controls=KEYS[:2]),
            r"controls with the shape of keys \(3, 4\), got \(2, 4\)",
        ),
    ],
)
def test_bad_options(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_log_and_exp_domain():
    with pytest.raises(ValueError, match=r"q is \(numerically\) -1"):
        qp.log([-1.0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"q\[1\] has scalar part 0\.5"):
        qp.exp([[0, 1, 0, 0], [0.5, 0, 0, 0]])


def test_inputs_are_not_modified():
    keys = KEYS.copy()
    keys[0] *= 1.0001
    before = keys.copy()
    qp.interpolate(keys, np.linspace(0, 2, 5), normalize=True)
    qp.squad_controls(keys, normalize=True)
    np.testing.assert_array_equal(keys, before)


@pytest.mark.parametrize(
    "times, match",
    [
        (
            [0, 1e-300, 2e-300],
            r"times span 2e-300 .* outside \[1e-50, 1e\+50\]: rates in that unit "
            r"would overflow",
        ),
        ([0, 1e300, 1.7e308], r"times span 1\.7e\+308 .* outside"),
        ([0, 1e-13, 1], r"times\[1\] - times\[0\] = 1e-13 is shorter than 1e-12 of the whole span"),
        ([0, 1, np.inf], r"times\[2\] contains NaN or inf"),
    ],
)
def test_times_that_would_overflow_the_rates_are_refused(times, match):
    # found by the pose-file fuzzing: such times reached scipy or numpy and crashed there
    for method in qp.METHODS:
        with pytest.raises(ValueError, match=match):
            qp.Curve(KEYS, method, times=times)


@pytest.mark.parametrize(
    "bad, match",
    [
        (None, r"Expected keys to be a numeric array, got None"),
        ("abc", r"Expected keys to be a numeric array, got the string 'abc'"),
        (np.array(KEYS, dtype=complex), r"Expected keys to be real, got complex values"),
        ([[1, 0, 0, 0], [1, 0, 0]], r"Expected keys to be a numeric array"),
        ([[1, 0, 0, "x"], [1, 0, 0, 0]], r"Expected keys to be a numeric array"),
    ],
)
def test_keys_that_are_not_real_arrays_are_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        qp.Curve(bad, "squad")


def test_overflow_is_not_a_zero_or_non_unit_quaternion():
    np.testing.assert_allclose(
        qp.from_axis_angle([1e155, 0, 0], 1.0), qp.from_axis_angle([1, 0, 0], 1.0), atol=1e-16
    )
    np.testing.assert_allclose(qp.normalize([1e200, 0, 0, 0]), [1, 0, 0, 0])
    assert qp.norm([1e200, 0, 0, 0]) == 1e200
    with pytest.raises(ValueError, match=r"angle contains NaN or inf \(or a value too large"):
        qp.from_axis_angle([1, 0, 0], 1e400)


@pytest.mark.parametrize(
    "call, match",
    [
        (
            lambda: qp.interpolate(KEYS, 0.5, method=["slerp"]),
            r"method to be one of .* got \['slerp'\]",
        ),
        (lambda: qp.angular_velocity(KEYS, 0.5, frame=None), r"frame to be one of .* got None"),
        (
            lambda: qp.slerp(np.ones((2, 4)) / 2, np.ones((3, 4)) / 2, 0.5),
            r"q0 \(2, 4\), q1 \(3, 4\) and t \(\) do not broadcast together",
        ),
        (lambda: qp.squad_segment(KEYS[:2], KEYS, KEYS[0], KEYS[0], 0.5), r"do not broadcast"),
        (lambda: qp.Curve(KEYS, "slerp", normalize=1), r"normalize to be True or False"),
        (lambda: qp.knot_smoothness(KEYS, "squad", rtol="1e-6"), r"rtol to be a finite number"),
        (lambda: qp.path_metrics(KEYS, "squad", per_segment=2.5), r"per_segment to be an integer"),
    ],
)
def test_wrong_kinds_of_arguments_name_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_check_times_names_file_lines_when_given():
    """Issue 15: with the file's lines (1-based, comments and blanks counted) the messages
    name them, not the array's 0-based indices."""
    from quatplan.validation import check_times

    lines = np.array([3, 5, 9])
    gap = re.escape(f"{1.0000000000001 - 1.0:g}")
    with pytest.raises(ValueError, match=rf"^times\[2\] - times\[1\] = {gap} is shorter"):
        check_times([0.0, 1.0, 1.0000000000001], 3)
    with pytest.raises(
        ValueError,
        match=rf"^line 9: time 1\.0000000000001 is {gap} after 1 on "
        r"line 5, less than 1e-12 of the whole span 1: ",
    ):
        check_times([0.0, 1.0, 1.0000000000001], 3, lines=lines)
    with pytest.raises(ValueError, match=r"^line 5: time 0\.0 is not greater than 0\.0 on line 3"):
        check_times([0.0, 0.0, 1.0], 3, lines=lines)
    with pytest.raises(ValueError, match=r"^lines 3 to 9: times span 1e\+60 "):
        check_times([0.0, 1.0, 1e60], 3, lines=lines)
    assert check_times([0.0, 1.0, 2.0], 3, lines=lines).tolist() == [0.0, 1.0, 2.0]


# ---- the checks other modules share (pose files, timing, peers): one rule, one place ----------


def test_scaled_rows_give_the_norm_and_the_unit_rows_without_overflow():
    from quatplan.validation import scaled_rows

    arr = np.array([[3e200, -4e200, 0, 0], [0, 0, 0, 0], [1e-300, 0, 0, 0], [1, 2, 2, 4]])
    scaled, m, s = scaled_rows(arr)
    assert m.tolist() == [4e200, 0.0, 1e-300, 4.0]
    np.testing.assert_allclose(s, [1.25, 0.0, 1.0, 1.25], rtol=1e-15)
    assert scaled[1].tolist() == [0.0] * 4  # a zero row divided by 1, not by 0
    np.testing.assert_allclose(
        scaled[[0, 2, 3]] / s[[0, 2, 3], None],
        [[0.6, -0.8, 0, 0], [1, 0, 0, 0], [0.2, 0.4, 0.4, 0.8]],
        rtol=1e-15,
    )
    # batched over leading axes
    assert scaled_rows(np.ones((2, 3, 4)))[2].shape == (2, 3)


def test_the_rules_of_zero_and_unit_norms():
    from quatplan.validation import UNIT_NORM_TOL, ZERO_NORM_TOL, off_unit_norm, zero_norm

    norms = np.array([0.0, 0.5 * ZERO_NORM_TOL, ZERO_NORM_TOL, 1.0, 1 + 0.5 * UNIT_NORM_TOL])
    assert zero_norm(norms).tolist() == [True, True, False, False, False]
    assert off_unit_norm(norms).tolist() == [True, True, True, False, False]
    assert off_unit_norm([1 - 2 * UNIT_NORM_TOL, np.inf, np.nan]).tolist() == [True, True, False]
    # the rules the array checks apply
    with pytest.raises(ValueError, match=r"q is a zero quaternion"):
        qp.normalize([0.5 * ZERO_NORM_TOL, 0, 0, 0])
    with pytest.raises(ValueError, match=r"q has norm"):
        qp.hopf([1 + 2 * UNIT_NORM_TOL, 0, 0, 0])


def test_first_not_increasing():
    from quatplan.validation import first_not_increasing

    assert first_not_increasing([0.0, 1.0, 2.0]) is None
    assert first_not_increasing([0.0, 1.0, 1.0, 0.5]) == 2
    assert first_not_increasing([3.0, 2.0]) == 1
    assert first_not_increasing([0.0, np.nan, 2.0]) == 1  # NaN is not greater
    assert first_not_increasing([-1.7e308, 1.7e308, 1.8e308]) is None  # steps that overflow
    assert first_not_increasing([5.0]) is None


def test_check_limit():
    from quatplan.validation import LIMIT_RANGE, check_limit

    assert check_limit(2, "omega_max", False).tolist() == 2.0
    assert check_limit(2.0, "omega_max", True).tolist() == [2.0, 2.0, 2.0]
    assert check_limit([1, 2, 3], "alpha_max", True).tolist() == [1.0, 2.0, 3.0]
    for bad, match in (
        (0.0, r"^Expected omega_max > 0, got 0\.0$"),
        ([1.0, 2.0], r"^Expected omega_max to be a number \(a limit on the norm; pass per_axis"),
        (np.nan, r"^omega_max contains NaN or inf"),
        (LIMIT_RANGE[1] * 10, r"^Expected omega_max between 1e-12 and 1e\+12 \(rad/s or rad/s"),
    ):
        with pytest.raises(ValueError, match=match):
            check_limit(bad, "omega_max", False)
    with pytest.raises(ValueError, match=r"a number or 3 numbers \(per axis\), got shape \(2,\)"):
        check_limit([1.0, 2.0], "alpha_max", True)
    with pytest.raises(ValueError, match=r"between 1e-12 and 1e\+12 \(mm/s\)"):
        check_limit(1e-13, "v_max", False, "mm/s")
    # the timing's own limits are these checks
    with pytest.raises(ValueError, match=r"^Expected alpha_max > 0, got -1"):
        qp.time_optimal(qp.Curve(KEYS, "slerp"), 1.0, -1)


def test_check_curve():
    from types import SimpleNamespace

    from quatplan.validation import check_curve

    curve = qp.Curve(KEYS, "squad", times=[0.0, 0.5, 2.0])
    lo, hi, knots = check_curve(curve)
    assert (lo, hi, knots.tolist()) == (0.0, 2.0, [0.0, 0.5, 2.0])

    def fake(domain, knots):
        return type("Fake", (), {"__call__": lambda *a: None, "domain": domain, "knots": knots})()

    for bad, match in (
        (KEYS, r"^Expected curve to be callable as curve\(u, order, \.\.\.\)"),
        (SimpleNamespace(__call__=None), r"^Expected curve to be callable"),
        (fake("ab", [0, 1]), r"^Expected curve.domain to be two numbers \(lo, hi\)"),
        (fake((1.0, 0.0), [0, 1]), r"^Expected curve.domain with finite lo < hi"),
        (fake((0.0, 1.0), [0.0]), r"^Expected curve.knots of shape \(n,\) with n >= 2"),
        (fake((0.0, 1.0), [0.0, 0.0, 1.0]), r"^Expected curve.knots to be strictly increasing"),
        (fake((0.0, 2.0), [0.0, 1.0]), r"^Expected curve.knots to start at curve.domain\[0\]"),
    ):
        with pytest.raises(ValueError, match=match):
            check_curve(bad)
    with pytest.raises(ValueError, match=r"^Expected curve to have a 'knots' attribute"):
        check_curve(type("NoKnots", (), {"__call__": lambda *a: None, "domain": (0, 1)})())


def test_flags_are_checked_alike_everywhere():
    curve = qp.Curve(KEYS, "slerp")
    for call in (
        lambda: qp.time_optimal(curve, 1.0, 2.0, per_axis="yes"),
        lambda: qp.uniform_scaling_duration(curve, 1.0, 2.0, per_axis="yes"),
    ):
        with pytest.raises(ValueError, match=r"^Expected per_axis to be True or False, got 'yes'$"):
            call()
    with pytest.raises(ValueError, match=r"^Expected normalize to be True or False, got 1$"):
        qp.keys_from_format([[0.0, 0.0, 0.0]], "kuka", normalize=1)
    with pytest.raises(ValueError, match=r"^Expected normalize to be True or False, got 'no'$"):
        qp.read_poses("unread.csv", normalize="no")
