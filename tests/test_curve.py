"""quatplan.Curve: one object per method, its registry, and the functions that use it."""

import re

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples
from quatplan.app.paper import paper_key_poses
from quatplan.testing import assert_same_rotation, methods_defined_here

KEYS = paper_key_poses()


#: quatplan's own methods, in the order reports list them (quatplan/__init__.py imports them
#: in this order; a method added after them comes after them)
BUILT_IN = ["slerp", "squad", "squad_timed", "spline", "c2", "log_bspline"]


def test_registry_lists_every_method_once_and_curve_dispatches():
    assert list(qp.METHODS)[: len(BUILT_IN)] == BUILT_IN
    for name, cls in qp.METHODS.items():
        curve = qp.Curve(KEYS, name)
        assert type(curve) is cls and isinstance(curve, qp.Curve) and curve.method == name
        assert cls(KEYS).method == name  # the class can be used directly
    with pytest.raises(TypeError):
        qp.METHODS["cubic"] = qp.SlerpCurve  # read-only


def test_a_subclass_registers_itself_under_its_own_name_only():
    class Nudged(qp.SlerpCurve):  # inherits "slerp": not a method of its own
        pass

    assert qp.METHODS["slerp"] is qp.SlerpCurve and type(Nudged(KEYS)) is Nudged
    with methods_defined_here():

        class Reversed(qp.SlerpCurve):
            method = "reversed_slerp_for_this_test"

        assert qp.METHODS["reversed_slerp_for_this_test"] is Reversed
        assert type(qp.Curve(KEYS, "reversed_slerp_for_this_test")) is Reversed
        assert list(qp.METHODS)[-1] == "reversed_slerp_for_this_test"  # after the others
        with pytest.raises(TypeError, match="'slerp' is already registered by quatplan._slerp"):

            class Another(qp.Curve):
                method = "slerp"

        with pytest.raises(TypeError, match="method must be a name like 'my_method'"):

            class Spaced(qp.Curve):
                method = "my method"

        with pytest.raises(TypeError, match=r"not one of all\), got 'all'"):

            class Everything(qp.Curve):  # check --method all means every method
                method = "all"

        with pytest.raises(TypeError, match=r"continuity must be one of \('C0', 'C1', 'C2'\)"):

            class Lowercase(qp.Curve):
                method = "lowercase_for_this_test"
                continuity = "c2"

        # a class of the same name in another module does not replace the built-in
        imposter = type("SlerpCurve", (qp.Curve,), {"__module__": "elsewhere"})
        with pytest.raises(TypeError, match="'slerp' is already registered"):
            type("SlerpCurve", (qp.Curve,), {"__module__": "elsewhere", "method": "slerp"})
        assert imposter not in qp.METHODS.values() and qp.METHODS["slerp"] is qp.SlerpCurve

    assert "reversed_slerp_for_this_test" not in qp.METHODS


def test_unknown_method_and_option_are_refused_with_the_list():
    with pytest.raises(ValueError, match=re.escape(f"method to be one of {sorted(qp.METHODS)}")):
        qp.Curve(KEYS, "cubic")
    with pytest.raises(
        ValueError,
        match=r"Unknown option\(s\) ends for method 'squad' "
        r"\(its options: controls\)",
    ):
        qp.Curve(KEYS, "squad", ends="rest")
    with pytest.raises(ValueError, match=r"SlerpCurve is method 'slerp', not 'squad'"):
        qp.SlerpCurve(KEYS, "squad")
    with pytest.raises(ValueError, match="shortest_path to be True or False"):
        qp.Curve(KEYS, "slerp", shortest_path="yes")


def test_call_orders_frames_sides_and_shapes():
    curve = qp.Curve(KEYS, "squad")
    assert curve(0.5).shape == (4,) and curve(np.zeros((2, 3)), 1).shape == (2, 3, 3)
    assert curve([0.5, 1.5], 2, "body").shape == (2, 3)
    for order in (3, -1, 1.5, True, "1"):
        with pytest.raises(ValueError, match="order to be 0, 1 or 2"):
            curve(0.5, order)
    with pytest.raises(ValueError, match="frame to be one of"):
        curve(0.5, 1, "tool")
    with pytest.raises(ValueError, match="side to be one of"):
        curve(0.5, 1, side="both")
    with pytest.raises(
        ValueError,
        match=r"u = 2\.5 is outside \[0, 2\] \(one unit of u per "
        r"segment\)",
    ):
        curve(2.5)
    w = curve([0.3, 1.7], 1, "world")
    b = curve([0.3, 1.7], 1, "body")
    np.testing.assert_allclose(qp.rotate(curve([0.3, 1.7]), b), w, atol=1e-14)


def test_attributes_and_repr():
    curve = qp.Curve(KEYS, "c2", times=[0.0, 2.0, 5.0])
    assert curve.domain == (0.0, 5.0) and curve.param == "t" and curve.n_keys == 3
    np.testing.assert_array_equal(curve.knots, [0.0, 2.0, 5.0])
    np.testing.assert_array_equal(curve.dt, [2.0, 3.0])
    assert repr(curve) == "C2Curve(method='c2', 3 keys, t in [0, 5])"
    assert qp.Curve(KEYS).method == "squad"  # the default method


def test_functions_are_thin_users_of_one_curve():
    u = np.linspace(0, 2, 11)
    for method in qp.METHODS:
        curve = qp.Curve(KEYS, method)
        np.testing.assert_array_equal(qp.interpolate(KEYS, u, method), curve(u))
        np.testing.assert_array_equal(qp.interpolate(curve, u), curve(u))
        np.testing.assert_array_equal(
            qp.angular_velocity(curve, u, frame="body"), curve(u, 1, "body")
        )
        np.testing.assert_array_equal(qp.angular_acceleration(KEYS, u, method), curve(u, 2))
        assert qp.knot_smoothness(curve).verdict == qp.knot_smoothness(KEYS, method).verdict
    with pytest.raises(ValueError, match="A Curve was given: times cannot be changed here"):
        qp.interpolate(qp.Curve(KEYS), 0.5, times=[0, 1, 2])
    with pytest.raises(ValueError, match="A Curve was given: method cannot be changed"):
        qp.interpolate(qp.Curve(KEYS), 0.5, "slerp")


def test_curve_is_built_once(monkeypatch):
    # knot_smoothness used to rebuild the curve (and scipy's spline) nine times per call
    built = []
    original = qp.SquadCurve._setup

    def counting(self, *args, **kwargs):
        built.append(1)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(qp.SquadCurve, "_setup", counting)
    qp.knot_smoothness(KEYS, "squad")
    qp.path_metrics(KEYS, "squad")
    qp.compare_methods(KEYS, ["squad"])
    assert len(built) == 3


def test_one_sided_values_and_segment_samples():
    curve = qp.Curve(KEYS, "slerp")
    left, right = curve(1.0, 1, side="left"), curve(1.0, 1, side="right")
    assert np.linalg.norm(right - left) == pytest.approx(2.0376, abs=1e-4)
    segs = curve.segment_samples(5, order=1)
    assert len(segs) == 2 and segs[0][0][-1] == 1.0 and segs[1][0][0] == 1.0
    np.testing.assert_allclose(segs[0][1][-1], left)
    np.testing.assert_allclose(segs[1][1][0], right)
    with pytest.raises(ValueError, match="per_segment to be >= 2"):
        curve.segment_samples(1)


@pytest.mark.parametrize("method", list(qp.METHODS))
def test_many_samples_are_evaluated_in_blocks(method):
    # 100,001 samples cross several blocks of 32768; the result is the same as one by one
    keys = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
    curve = qp.Curve(keys, method)
    u = np.linspace(0, 6, 100_001)
    q = curve(u)
    pick = np.array([0, 32767, 32768, 65536, 100_000])
    assert_same_rotation(q[pick], np.array([curve(x) for x in u[pick]]), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1, atol=1e-14)


@pytest.mark.parametrize("method", list(qp.METHODS))
@pytest.mark.parametrize("frame", ["world", "body"])
def test_rates_on_segments_are_the_velocity_and_acceleration_on_segments(method, frame):
    keys = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
    curve = qp.Curve(keys, method, times=examples.WELD_SEAM_TIMES)
    i = np.repeat(np.arange(len(keys) - 1), 9)
    h = np.tile(np.linspace(0.0, 1.0, 9), len(keys) - 1)  # both one-sided ends of each
    w, a = curve.rates_on_segments(i, h, frame)
    np.testing.assert_array_equal(w, curve.on_segments(i, h, 1, frame))
    np.testing.assert_array_equal(a, curve.on_segments(i, h, 2, frame))
