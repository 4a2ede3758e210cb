"""Properties of every method on the families of keys readers bring (hypothesis).

Families: random poses; half turns; opposite pairs (a key followed by its negative, the same
pose); steps of 179.999 deg; near-identical keys; holds (a key repeated); turns about the body
y axis only (the Hopf fibre); full turns (q = -1); with uniform times, and with times whose
neighbouring intervals differ up to 1000 times. For every method: unit norm to 1e-12, the keys
passed through, the same rotations whichever sign each key is given with, angular velocity and
acceleration against finite differences, and C1/C2 verdicts that do not change when every time
is multiplied by k in 1e-3..1e3. A method may refuse an input only with a ValueError that says
why: scipy's spline where its solver fails (naming ``times``).
"""

import numpy as np
import pytest
from conftest import assert_same_rotation
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import quatplan as qp

METHODS = list(qp.METHODS)
PROFILE = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _axis(draw):
    v = draw(st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3))
    v = np.asarray(v)
    return v / np.linalg.norm(v) if np.linalg.norm(v) > 0.1 else np.array([0.0, 0.0, 1.0])


@st.composite
def key_families(draw):
    """(family name, keys (n, 4), times or None)."""
    family = draw(
        st.sampled_from(
            [
                "random",
                "half turns",
                "opposite pairs",
                "179.999 deg",
                "near-identical",
                "holds",
                "about body y",
                "full turns",
            ]
        )
    )
    n = draw(st.integers(2, 12))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    q0 = _unit(rng.normal(size=4))
    if family == "random":
        keys = _unit(rng.normal(size=(n, 4)))
    elif family in ("half turns", "179.999 deg", "near-identical"):
        angle = {"half turns": np.pi, "179.999 deg": np.radians(179.999), "near-identical": 1e-6}[
            family
        ]
        steps = qp.from_axis_angle(_unit(rng.normal(size=(n - 1, 3))), angle)
        keys = [q0]
        for s in steps:
            keys.append(qp.multiply(keys[-1], s))
        keys = np.array(keys)
    elif family == "opposite pairs":
        base = _unit(rng.normal(size=(n, 4)))
        keys = base.copy()
        keys[1::2] = -base[:-1:2][: len(keys[1::2])]
    elif family == "holds":
        base = _unit(rng.normal(size=(n, 4)))
        repeat = rng.integers(0, 2, n).astype(bool)
        keys = base.copy()
        for j in range(1, n):
            if repeat[j]:
                keys[j] = keys[j - 1]
    elif family == "about body y":
        angles = np.cumsum(rng.uniform(-2.5, 2.5, n))
        keys = qp.multiply(q0, qp.from_axis_angle([0, 1, 0], angles))
    else:  # full turns: keys at multiples of 360 deg about some axis, mixed with others
        axis = _axis(draw)
        angles = rng.choice([0.0, 2 * np.pi, np.pi / 3, 4 * np.pi], size=n)
        keys = qp.from_axis_angle(axis, angles)
    keys = qp.normalize(keys)
    timing = draw(st.sampled_from(["none", "uniform", "uneven"]))
    if timing == "none":
        times = None
    elif timing == "uniform":
        times = 0.25 * np.arange(n)
    else:
        times = np.concatenate(([0.0], np.cumsum(10.0 ** rng.uniform(-1.5, 1.5, n - 1))))
    return family, keys, times


def build(keys, method, times):
    """The curve, or None where the method refuses with a reason (spline's solver only)."""
    try:
        return qp.Curve(keys, method, times=times)
    except ValueError as exc:
        assert method == "spline" and "times" in str(exc), f"{method} refused: {exc}"
        return None


def samples(curve, per=17):
    n = curve.n_keys - 1
    h = np.linspace(0.0, 1.0, per)[1:-1]
    i = np.repeat(np.arange(n), h.size)
    hh = np.tile(h, n)
    return i, hh, curve.knots[i] + hh * curve.dt[i]


@pytest.mark.slow
@PROFILE
@given(key_families())
def test_unit_and_through_the_keys(case):
    family, keys, times = case
    for method in METHODS:
        curve = build(keys, method, times)
        if curve is None:
            continue
        _, _, u = samples(curve)
        q = curve(u)
        np.testing.assert_allclose(
            np.linalg.norm(q, axis=-1), 1.0, atol=1e-12, err_msg=f"{method}, {family}"
        )
        for side in ("left", "right"):
            assert_same_rotation(
                curve(curve.knots, side=side),
                keys,
                atol=1e-12,
                err_msg=f"{method}, {side}, {family}",
            )
        assert np.all(np.isfinite(curve(u, 1))) and np.all(np.isfinite(curve(u, 2)))
        rep = qp.knot_smoothness(curve)
        if method in ("spline", "c2", "log_bspline"):
            assert rep.c2, f"{method}, {family}: {rep.verdict}"
        if method == "squad_timed" or (method == "squad" and times is None):
            assert rep.c1, f"{method}, {family}: {rep.verdict}"
        if method == "c2":
            np.testing.assert_allclose(curve(np.array(curve.domain), 1), 0, atol=1e-12)


@pytest.mark.slow
@PROFILE
@given(key_families(), st.integers(0, 2**31 - 1))
def test_the_sign_of_a_key_does_not_matter(case, seed):
    family, keys, times = case
    flips = np.where(np.random.default_rng(seed).random(len(keys)) < 0.5, -1.0, 1.0)
    for method in METHODS:
        a = build(keys, method, times)
        b = build(keys * flips[:, None], method, times)
        if a is None or b is None:
            assert a is None and b is None, f"{method}: refused one sign only ({family})"
            continue
        _, _, u = samples(a)
        assert_same_rotation(a(u), b(u), atol=1e-9)
        np.testing.assert_allclose(a(u, 1), b(u, 1), atol=1e-7 * (1 + np.abs(a(u, 1)).max()))


def _central(curve, i, h, e, order):
    """d/dt of ``curve.on_segments(i, h, order)`` by the fourth-order central difference with
    step ``e`` in ``h`` (error O(e^4))."""

    def at(k):
        return curve.on_segments(i, h + k * e, order)

    return (8.0 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12.0 * e * curve.dt[i])[:, None]


@pytest.mark.slow
@PROFILE
@given(key_families())
def test_rates_are_derivatives(case):
    family, keys, times = case
    for method in METHODS:
        curve = build(keys, method, times)
        if curve is None:
            continue
        i, h, u = samples(curve, per=7)
        w = curve(u, 1)
        # a step that turns the curve by at most ~1e-3 rad, in a fourth-order central
        # difference: accurate on fast segments (uneven times can make a C2 curve turn
        # thousands of rad in one segment, where the values themselves carry 1e-11 of
        # rounding: a second-order difference over 1e-6 rad then errs by 1e-5)
        e = 1e-3 / (1.0 + np.linalg.norm(w, axis=1) * curve.dt[i])
        q = curve.on_segments(i, h, 0)
        dq = _central(curve, i, h, e, 0)
        fd = 2 * qp.multiply(dq, qp.conjugate(q))[:, 1:]
        scale = 1.0 + np.abs(w).max()
        np.testing.assert_allclose(w, fd, atol=1e-6 * scale, err_msg=f"{method}, {family}")
        fda = _central(curve, i, h, e, 1)
        if not curve.analytic_acceleration:  # one-sided differences inside the segment
            e = 1e-4
            h = np.clip(h, 2e-4, 1 - 2e-4)
            u = curve.knots[i] + h * curve.dt[i]
            wp, wm = curve.on_segments(i, h + e, 1), curve.on_segments(i, h - e, 1)
            fda = (wp - wm) / (2 * e * curve.dt[i])[:, None]
        a = curve(u, 2)
        np.testing.assert_allclose(
            a, fda, atol=1e-5 * (1.0 + np.abs(a).max()), err_msg=f"{method}, {family}"
        )


@pytest.mark.slow
@PROFILE
@given(key_families(), st.sampled_from([1e-3, 1e-1, 10.0, 1e3]))
def test_verdicts_do_not_depend_on_the_unit_of_time(case, k):
    family, keys, times = case
    times = np.arange(len(keys), dtype=float) if times is None else times
    for method in METHODS:
        a = build(keys, method, times)
        b = build(keys, method, times * k)
        if a is None or b is None:
            continue
        ra, rb = qp.knot_smoothness(a), qp.knot_smoothness(b)
        assert [(x.c1, x.c2) for x in ra] == [(x.c1, x.c2) for x in rb], f"{method}, {family}"
        real = [x.omega_jump_rel > 1e-6 for x in ra]  # jumps above rounding scale exactly
        np.testing.assert_allclose(
            [x.omega_jump_rel for x, r in zip(ra, real, strict=True) if r],
            [x.omega_jump_rel for x, r in zip(rb, real, strict=True) if r],
            rtol=1e-6,
        )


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
    expected = {
        "slerp": (False, False),
        "squad": (False, False),
        "squad_timed": (True, False),
        "spline": (True, True),
        "c2": (True, True),
        "log_bspline": (True, True),
    }
    for method, (c1, c2) in expected.items():
        rep = qp.knot_smoothness(keys, method, times=[0, 1, 1.5, 3, 3.2, 4])
        assert (rep.c1, rep.c2) == (c1, c2), (method, scale, rep)


@pytest.mark.slow
@PROFILE
@given(key_families())
def test_centripetal_times_keep_c2_close_to_slerp(case):
    # Issue 15: c2 on times far from the geometry detours (12.7 rad against 2.25); on the keys'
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
