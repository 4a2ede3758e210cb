"""quatplan.testing: the checks every method must pass pass on every built-in method, and fail
on a method that breaks each property."""

import numpy as np
import pytest

import quatplan as qp
from quatplan import testing


@pytest.mark.slow
@pytest.mark.parametrize("method", list(qp.METHODS))
def test_every_method_passes_every_check_on_every_family(method):
    # 8 families x 3 timings x 2 sizes x 2 seeds; a refusal must name keys or times
    assert testing.check_method(method) >= 8


def _keys():
    return testing.key_family("random", 5, 3, "uneven")


def test_a_wrong_velocity_is_caught():
    class Fast(qp.SlerpCurve):  # no method of its own: not registered
        def _omega(self, i, h, frame):
            return 1.0001 * super()._omega(i, h, frame)

    keys, times = _keys()
    testing.check_rates(qp.SlerpCurve(keys, times=times))
    with pytest.raises(AssertionError, match="velocity"):
        testing.check_rates(Fast(keys, times=times))


def test_a_wrong_acceleration_is_caught():
    class Off(qp.C2Curve):
        def _alpha(self, i, h, frame):
            return super()._alpha(i, h, frame) + 1e-3

    keys, times = _keys()
    with pytest.raises(AssertionError, match="acceleration"):
        testing.check_rates(Off(keys, times=times))


def test_values_off_the_sphere_or_the_keys_are_caught():
    class Long(qp.SlerpCurve):
        def _values(self, i, h):
            return 1.001 * super()._values(i, h)

    class Shifted(qp.SlerpCurve):
        def _values(self, i, h):
            return super()._values(i, np.clip(h + 1e-3, 0.0, 1.0))

    keys, times = _keys()
    for cls in (Long, Shifted):
        with pytest.raises(AssertionError):
            testing.check_values(cls(keys, times=times), keys)


def test_a_continuity_claim_that_does_not_hold_is_caught():
    class Boastful(qp.SlerpCurve):
        continuity = "C2"

    keys, times = _keys()
    for t in (times, None):  # with key times, and without (one unit of u per segment)
        testing.check_continuity(qp.SlerpCurve(keys, times=t))
        with pytest.raises(AssertionError, match="declares C2"):
            testing.check_continuity(Boastful(keys, times=t))


def test_a_refusal_must_say_what_it_refuses():
    keys, _ = _keys()
    with testing.methods_defined_here():

        class Moody(qp.SlerpCurve):
            method = "moody_for_this_test"

            def _setup(self):
                raise ValueError("no")

        with pytest.raises(AssertionError, match="moody_for_this_test refused: no"):
            testing.build(keys, "moody_for_this_test")
    assert "moody_for_this_test" not in qp.METHODS


def test_families_are_reproducible_and_named():
    for family in testing.FAMILIES:
        for timing in testing.TIMINGS:
            a, ta = testing.key_family(family, 6, 11, timing)
            b, tb = testing.key_family(family, 6, 11, timing)
            np.testing.assert_array_equal(a, b)
            assert a.shape == (6, 4) and np.allclose(np.linalg.norm(a, axis=1), 1.0)
            assert (ta is None) == (timing == "none") and (ta is None or np.all(np.diff(ta) > 0))
            assert ta is None or np.array_equal(ta, tb)
    with pytest.raises(ValueError, match="family to be one of"):
        testing.key_family("spirals", 4, 0)
    with pytest.raises(ValueError, match="timing to be one of"):
        testing.key_family("random", 4, 0, "random")
    with pytest.raises(ValueError, match="n to be an integer >= 2"):
        testing.key_family("random", 1, 0)
    with pytest.raises(ValueError, match="method to be one of"):
        testing.check_method("cubic")
