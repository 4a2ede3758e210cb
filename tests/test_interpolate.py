"""SLERP (eq. 8), SQUAD (eq. 9) and the piecewise curve, against independent oracles."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp
from support import unit_quaternions

import quatplan as qp
from quatplan.testing import assert_same_rotation, random_unit_quaternions

# ---- an independent, per-sample, pure-Python implementation of eqs. (8)-(9) -----------------


def _mul(p, q):
    # Hamilton product written as the 4x4 left-multiplication matrix of p.
    a, b, c, d = p
    L = [[a, -b, -c, -d], [b, a, -d, c], [c, d, a, -b], [d, -c, b, a]]
    return [sum(L[r][k] * q[k] for k in range(4)) for r in range(4)]


def _inv(q):
    return [q[0], -q[1], -q[2], -q[3]]


def _ln(q):
    s = math.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    if s == 0:
        return [0.0, 0.0, 0.0, 0.0]
    ang = math.acos(max(-1.0, min(1.0, q[0])))
    return [0.0] + [ang * c / s for c in q[1:]]


def _exp(v):
    s = math.sqrt(v[1] ** 2 + v[2] ** 2 + v[3] ** 2)
    if s == 0:
        return [1.0, 0.0, 0.0, 0.0]
    return [math.cos(s)] + [math.sin(s) * c / s for c in v[1:]]


def _slerp_ref(q1, q2, t):
    c = max(-1.0, min(1.0, sum(a * b for a, b in zip(q1, q2, strict=True))))
    th = math.acos(c)
    if th < 1e-9:
        return list(q1)
    return [
        (math.sin((1 - t) * th) * a + math.sin(t * th) * b) / math.sin(th)
        for a, b in zip(q1, q2, strict=True)
    ]


def _controls_ref(Q):
    n = len(Q)
    S = [list(Q[0])]
    for i in range(1, n - 1):
        qi = _inv(Q[i])
        l1, l2 = _ln(_mul(qi, Q[i - 1])), _ln(_mul(qi, Q[i + 1]))
        S.append(_mul(Q[i], _exp([-(a + b) / 4 for a, b in zip(l1, l2, strict=True)])))
    S.append(list(Q[-1]))
    return S


def _squad_ref(Q, S, u):
    n = len(Q)
    i = min(int(math.floor(u)), n - 2)
    h = u - i
    return _slerp_ref(_slerp_ref(Q[i], Q[i + 1], h), _slerp_ref(S[i], S[i + 1], h), 2 * h * (1 - h))


# ---- SLERP ----------------------------------------------------------------------------------


def test_slerp_matches_scipy(rng):
    q0, q1 = random_unit_quaternions(rng, 2)
    t = np.linspace(0, 1, 101)
    ours = qp.slerp(q0, q1, t)
    key_rots = Rotation.from_quat(np.roll(np.stack([q0, q1]), -1, axis=1))
    ref = np.roll(Slerp([0, 1], key_rots)(t).as_quat(), 1, axis=1)
    assert_same_rotation(ours, ref, atol=1e-12)


def test_slerp_shapes():
    q0 = qp.from_axis_angle([1, 0, 0], 0.3)
    q1 = qp.from_axis_angle([0, 1, 0], 0.7)
    assert qp.slerp(q0, q1, 0.5).shape == (4,)
    assert qp.slerp(q0, q1, np.linspace(0, 1, 7)).shape == (7, 4)
    assert qp.slerp(np.stack([q0, q1]), q1, 0.5).shape == (2, 4)
    assert qp.slerp(np.stack([q0, q1]), q1, [0.2, 0.9]).shape == (2, 4)


def test_slerp_batched_path_equals_pairwise_path(rng):
    q0, q1 = random_unit_quaternions(rng, 2)
    t = rng.uniform(0, 1, 100_000)  # several blocks
    many = qp.slerp(q0, q1, t)
    pairs = qp.slerp(np.tile(q0, (t.size, 1)), np.tile(q1, (t.size, 1)), t)
    np.testing.assert_allclose(many, pairs, atol=1e-15)


@given(unit_quaternions, unit_quaternions, st.floats(0, 1))
def test_slerp_is_unit_and_hits_endpoints(q0, q1, t):
    out = qp.slerp(q0, q1, t)
    np.testing.assert_allclose(np.linalg.norm(out), 1.0, atol=1e-12)
    assert_same_rotation(qp.slerp(q0, q1, 0.0), q0, atol=1e-12)
    assert_same_rotation(qp.slerp(q0, q1, 1.0), q1, atol=1e-12)


def test_slerp_constant_speed(rng):
    q0, q1 = random_unit_quaternions(rng, 2)
    out = qp.slerp(q0, q1, np.linspace(0, 1, 11))
    steps = np.linalg.norm(np.diff(out, axis=0), axis=1)
    np.testing.assert_allclose(steps, steps[0], rtol=1e-10)


def test_slerp_identical_and_nearly_identical_are_finite():
    # Identical quaternions gave 0/0 in eq. (8) as printed (sin(theta) = 0).
    q = qp.from_axis_angle([1, 2, 3], 0.4)
    np.testing.assert_allclose(qp.slerp(q, q, np.linspace(0, 1, 5)), np.tile(q, (5, 1)), atol=1e-15)
    q_near = qp.normalize(q + np.array([0, 1e-10, 0, 0]))
    out = qp.slerp(q, q_near, np.linspace(0, 1, 5))
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1, atol=1e-14)


def test_slerp_double_cover_shortest_and_literal():
    # Two poses 60 deg apart, the second given with the "wrong" sign (dot < 0).
    q0 = qp.from_axis_angle([0, 0, 1], 0.0, degrees=True)
    q1 = -qp.from_axis_angle([0, 0, 1], 60.0, degrees=True)
    mid_short = qp.slerp(q0, q1, 0.5)  # default: the short way, 30 deg
    assert_same_rotation(mid_short, qp.from_axis_angle([0, 0, 1], 30, degrees=True))
    mid_long = qp.slerp(q0, q1, 0.5, shortest_path=False)  # eq. (8) literally: 300 deg round
    assert_same_rotation(mid_long, qp.from_axis_angle([0, 0, 1], -150, degrees=True))
    # The short way returns -q1 at t = 1 (the same pose), the literal one q1 itself.
    np.testing.assert_allclose(qp.slerp(q0, q1, 1.0), -q1, atol=1e-15)
    np.testing.assert_allclose(qp.slerp(q0, q1, 1.0, shortest_path=False), q1, atol=1e-15)


def test_slerp_antipodal_literal_refused():
    q = qp.from_axis_angle([1, 0, 0], 0.3)
    with pytest.raises(ValueError, match="opposite"):
        qp.slerp(q, -q, 0.5, shortest_path=False)
    assert_same_rotation(qp.slerp(q, -q, 0.5), q)  # same pose: no motion at all


# ---- SQUAD ----------------------------------------------------------------------------------


def test_squad_controls_match_independent_implementation(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 7))
    ref = np.array(_controls_ref(keys.tolist()))
    np.testing.assert_allclose(qp.squad_controls(keys), ref, atol=1e-13)


def test_squad_controls_end_rule(paper_keys):
    s = qp.squad_controls(paper_keys)
    used = qp.Curve(paper_keys, "squad").keys  # the keys as the curve uses them (unit)
    np.testing.assert_array_equal(s[0], used[0])
    np.testing.assert_array_equal(s[-1], used[-1])


def test_squad_controls_two_keys_are_the_keys(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 2))
    np.testing.assert_array_equal(qp.squad_controls(keys), qp.Curve(keys, "squad").keys)


def test_interpolate_squad_matches_independent_implementation(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 6))
    u = np.concatenate((rng.uniform(0, 5, 200), np.arange(6.0)))
    S = _controls_ref(keys.tolist())
    ref = np.array([_squad_ref(keys.tolist(), S, x) for x in u])
    np.testing.assert_allclose(qp.interpolate(keys, u, "squad"), ref, atol=1e-12)


def test_squad_segment_matches_interpolate(paper_keys):
    s = qp.squad_controls(paper_keys)
    h = np.linspace(0, 1, 9)
    seg = qp.squad_segment(paper_keys[1], paper_keys[2], s[1], s[2], h)
    np.testing.assert_allclose(seg, qp.interpolate(paper_keys, 1 + h, "squad"), atol=1e-15)
    ref = [_squad_ref(paper_keys.tolist(), s.tolist(), 1 + x) for x in h]
    np.testing.assert_allclose(seg, ref, atol=1e-13)


def test_interpolate_slerp_matches_scipy_piecewise(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 8))
    u = np.linspace(0, 7, 701)
    rots = Rotation.from_quat(np.roll(keys, -1, axis=1))
    ref = np.roll(Slerp(np.arange(8.0), rots)(u).as_quat(), 1, axis=1)
    assert_same_rotation(qp.interpolate(keys, u, "slerp"), ref, atol=1e-12)


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_interpolate_passes_through_keys(method, rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    np.testing.assert_allclose(qp.interpolate(keys, np.arange(5.0), method), keys, atol=1e-14)


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_interpolate_segment_rule_and_shapes(method, paper_keys):
    assert qp.interpolate(paper_keys, 0.5, method).shape == (4,)
    assert qp.interpolate(paper_keys, np.zeros((3, 2)), method).shape == (3, 2, 4)
    # u = n - 1 belongs to the last segment and returns the last key.
    np.testing.assert_allclose(qp.interpolate(paper_keys, 2.0, method), paper_keys[2], atol=1e-15)


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_interpolate_is_unit_over_many_blocks(method, rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 50))
    out = qp.interpolate(keys, np.linspace(0, 49, 200_001), method)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1, atol=1e-13)


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_interpolate_makes_keys_hemisphere_consistent(method, rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    flipped = keys * np.array([1, -1, 1, -1, -1])[:, None]
    u = np.linspace(0, 4, 81)
    assert_same_rotation(qp.interpolate(flipped, u, method), qp.interpolate(keys, u, method))
    # Without it the flipped keys force long-way segments: a different motion.
    literal = qp.interpolate(flipped, u, method, shortest_path=False)
    dots = np.abs(np.einsum("ij,ij->i", literal, qp.interpolate(keys, u, method)))
    assert dots.min() < 0.9


def test_interpolate_repeated_key_is_finite():
    q = qp.from_axis_angle([0, 1, 0], 0.5)
    keys = np.stack([q, q, qp.from_axis_angle([1, 0, 0], 0.5)])
    for method in ("slerp", "squad"):
        out = qp.interpolate(keys, np.linspace(0, 2, 41), method)
        assert np.all(np.isfinite(out))
        np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1, atol=1e-14)


def test_interpolate_with_given_controls_equals_default(paper_keys):
    u = np.linspace(0, 2, 21)
    np.testing.assert_array_equal(
        qp.interpolate(paper_keys, u, controls=qp.squad_controls(paper_keys)),
        qp.interpolate(paper_keys, u),
    )


@pytest.mark.parametrize(
    "method, spaced", [("squad", False), ("squad", True), ("squad_timed", True)]
)
def test_squad_acceleration_in_closed_form_matches_differences_of_its_velocity(rng, method, spaced):
    # the closed form against the base class's 5-point one-sided differences of the closed-form
    # angular velocity (error O(step^4)), in both frames, one-sided at every knot (h = 0, 1)
    from quatplan._curve import Curve

    for n in (2, 3, 7):
        keys = qp.keys_from_axis_angles(
            [(rng.normal(size=3), rng.uniform(0.1, 2.8)) for _ in range(n)]
        )
        times = np.cumsum(np.r_[0.0, rng.uniform(0.01, 5.0, n - 1)]) if spaced else None
        curve = qp.Curve(keys, method, times=times)
        i = np.repeat(np.arange(n - 1), 41)
        h = np.tile(np.linspace(0.0, 1.0, 41), n - 1)
        for frame in ("world", "body"):
            a = curve.on_segments(i, h, 2, frame)
            fd = Curve._alpha(curve, i, h, frame)
            np.testing.assert_allclose(a, fd, atol=1e-8 * (1.0 + np.abs(a).max()))
