"""Properties of every method on the families of keys readers bring (hypothesis).

The properties themselves are public, in :mod:`quatplan.testing` (a new method's author runs
the same ones: ``check_method``); here hypothesis draws the family (random poses; half turns;
opposite pairs; steps of 179.999 deg; near-identical keys; holds; turns about the body y axis
only; full turns), the number of keys, the seed and the key times (none, uniform, intervals
up to 1000 times apart), and every method is checked on each draw: unit norm to 1e-12, the keys
passed through, the same rotations whichever sign each key is given with, angular velocity and
acceleration against finite differences, the continuity each class declares, and C1/C2
verdicts that do not change when every time is multiplied by k in 1e-3..1e3. A method may
refuse an input only with a ValueError that names ``keys`` or ``times``.

The inner loop (``-m "not slow"``) runs these with hypothesis's "fast" profile (a few examples
each, tests/conftest.py), the full run with the "full" one.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import quatplan as qp
from quatplan import testing
from quatplan.testing import FAMILIES, TIMINGS, build

METHODS = list(qp.METHODS)
# 40 examples each in the full run, the "fast" profile's few in the inner loop
PROFILE = settings(
    max_examples=min(40, settings.default.max_examples),
    suppress_health_check=[HealthCheck.too_slow],
)


@st.composite
def key_families(draw):
    """(family name, keys (n, 4), times or None), from quatplan.testing.key_family."""
    family = draw(st.sampled_from(FAMILIES))
    n = draw(st.integers(2, 12))
    seed = draw(st.integers(0, 2**31 - 1))
    timing = draw(st.sampled_from(TIMINGS))
    keys, times = testing.key_family(family, n, seed, timing)
    return family, keys, times


@PROFILE
@given(key_families())
def test_unit_and_through_the_keys(case):
    family, keys, times = case
    for method in METHODS:
        curve = build(keys, method, times)
        if curve is not None:
            testing.check_values(curve, keys, f"{method}, {family}")
            testing.check_continuity(curve, f"{method}, {family}")
            if method == "c2":  # from rest to rest
                np.testing.assert_allclose(curve(np.array(curve.domain), 1), 0, atol=1e-12)


@PROFILE
@given(key_families(), st.integers(0, 2**31 - 1))
def test_the_sign_of_a_key_does_not_matter(case, seed):
    family, keys, times = case
    flips = np.where(np.random.default_rng(seed).random(len(keys)) < 0.5, -1.0, 1.0)
    for method in METHODS:
        testing.check_sign_invariance(method, keys, times, flips, f"{method}, {family}")


@PROFILE
@given(key_families())
def test_rates_are_derivatives(case):
    family, keys, times = case
    for method in METHODS:
        curve = build(keys, method, times)
        if curve is not None:
            testing.check_rates(curve, f"{method}, {family}")


@PROFILE
@given(key_families(), st.sampled_from([1e-3, 1e-1, 10.0, 1e3]))
def test_verdicts_do_not_depend_on_the_unit_of_time(case, k):
    family, keys, times = case
    for method in METHODS:
        testing.check_time_unit(method, keys, times, k, f"{method}, {family}")


@pytest.mark.slow
@PROFILE
@given(key_families(), st.sampled_from([1e-6, 1e-3, 1e3, 1e6]), st.data())
def test_a_knots_verdict_does_not_depend_on_a_segment_that_does_not_touch_it(case, k, data):
    # one interval scaled by k (the later times shifted): every knot that is not one of its two
    # ends keeps its C1 and C2 verdicts (issue 15: a 1e-7 s first interval made the kinks of
    # slerp's knots 2 and 3 look like rounding against the path's peak speed)
    family, keys, times = case
    if len(keys) < 5:
        return
    times = np.arange(len(keys), dtype=float) if times is None else np.asarray(times, float)
    j = data.draw(st.integers(0, len(keys) - 2), label="scaled interval")
    dt = np.diff(times)
    dt[j] *= k
    scaled = np.concatenate([[times[0]], times[0] + np.cumsum(dt)])
    for method in METHODS:
        a, b = build(keys, method, times), build(keys, method, scaled)
        if a is None or b is None:
            continue
        ra, rb = qp.knot_smoothness(a), qp.knot_smoothness(b)
        # knot m (1-based) joins intervals m - 1 and m; squad_timed's accelerations at knot m
        # also depend on intervals m - 2 and m + 1 (through its controls S_(m-1), S_(m+1))
        reach = 2 if method == "squad_timed" else 1
        for x, y in zip(ra, rb, strict=True):
            if x.knot - reach <= j <= x.knot - 1 + reach:
                continue
            assert (x.c1, x.c2) == (y.c1, y.c2), (method, family, x.knot, j, k)


@pytest.mark.parametrize("scale", [1e-5, 1e-3, 0.1, 1.0])
def test_verdicts_do_not_depend_on_the_size_of_the_motion(scale):
    # The same shape of motion, every rotation scaled: a kinked SLERP stays kinked, the paper's
    # SQUAD (uniform in each segment) keeps its real-time kinks, the timed SQUAD stays C1 and not
    # C2, the splines stay C2, however small the motion.
    rng = np.random.default_rng(5)
    rotvecs = np.cumsum(rng.normal(size=(6, 3)), axis=0) * 0.5
    keys = qp.from_axis_angle(rotvecs, np.linalg.norm(rotvecs, axis=1) * scale)
    # what each class declares at any key times, exactly: a C0 method is kinked here
    level = {"C0": 0, "C1": 1, "C2": 2}
    expected = {
        m: (level[cls.continuity] >= 1, level[cls.continuity] >= 2) for m, cls in qp.METHODS.items()
    }
    for method, (c1, c2) in expected.items():
        rep = qp.knot_smoothness(keys, method, times=[0, 1, 1.5, 3, 3.2, 4])
        assert (rep.c1, rep.c2) == (c1, c2), (method, scale, rep)


@pytest.mark.slow
@PROFILE
@given(key_families())
def test_centripetal_times_keep_c2_close_to_slerp(case):
    # Issue 15: c2 on times far from the geometry detours; on the keys'
    # own centripetal times its path is within 10% of SLERP's, the shortest through the keys.
    # The family's times are replaced: this is about the times centripetal_times gives.
    family, keys, _ = case
    times = qp.centripetal_times(keys, float(len(keys) - 1))
    shortest = qp.path_metrics(keys, "slerp", times=times).path_length
    length = qp.path_metrics(keys, "c2", times=times).path_length
    if shortest == 0.0:  # every key one pose (opposite pairs, full turns): c2 holds still
        assert length <= 1e-12, family
    else:
        assert length <= 1.1 * shortest, (family, length, shortest)
