"""Quaternion algebra, eqs. (1)-(7)."""

import numpy as np
from hypothesis import given
from scipy.spatial.transform import Rotation
from support import unit_quaternions

import quatplan as qp
from quatplan.testing import assert_same_rotation, random_unit_quaternions


def to_scipy(q):
    """quatplan (w, x, y, z) -> scipy Rotation (scalar-last)."""
    return Rotation.from_quat(np.roll(np.asarray(q), -1, axis=-1))


def test_from_axis_angle_paper_keys():
    # Eq. (6) on the paper's statements; the printed values are these rounded to 3 decimals.
    np.testing.assert_allclose(
        qp.from_axis_angle([1, 0, 0], 45, degrees=True),
        [np.cos(np.pi / 8), np.sin(np.pi / 8), 0, 0],
        atol=1e-15,
    )
    q3 = qp.from_axis_angle([1, 2, 3], 15, degrees=True)
    axis = np.array([1, 2, 3]) / np.sqrt(14)
    np.testing.assert_allclose(q3, np.r_[np.cos(np.radians(7.5)), np.sin(np.radians(7.5)) * axis])


def test_from_axis_angle_matches_scipy_rotvec(rng):
    axes = rng.normal(size=(50, 3)) * 3  # not unit length on purpose
    angles = rng.uniform(-np.pi, np.pi, 50)
    q = qp.from_axis_angle(axes, angles)
    rotvec = axes / np.linalg.norm(axes, axis=1, keepdims=True) * angles[:, None]
    assert_same_rotation(q, np.roll(Rotation.from_rotvec(rotvec).as_quat(), 1, axis=-1))


def test_from_axis_angle_broadcasts_one_axis_many_angles():
    q = qp.from_axis_angle([0, 0, 2], np.radians([0, 90, 180]))
    assert q.shape == (3, 4)
    np.testing.assert_allclose(q[2], [0, 0, 0, 1], atol=1e-15)


def test_multiply_matches_scipy_composition(rng):
    p = random_unit_quaternions(rng, 100)
    q = random_unit_quaternions(rng, 100)
    # Hamilton: p * q rotates by q first, then by p; scipy's (P * Q) means the same.
    expected = (to_scipy(p) * to_scipy(q)).as_quat()
    assert_same_rotation(qp.multiply(p, q), np.roll(expected, 1, axis=-1))


def test_multiply_basis_units_hamilton():
    i, j, k = np.eye(4)[1:]
    np.testing.assert_array_equal(qp.multiply(i, j), k)
    np.testing.assert_array_equal(qp.multiply(j, k), i)
    np.testing.assert_array_equal(qp.multiply(k, i), j)
    np.testing.assert_array_equal(qp.multiply(i, i), [-1, 0, 0, 0])


def test_conjugate_inverse_norm(rng):
    q = rng.normal(size=(20, 4)) * 2.5  # not unit
    qinv = qp.inverse(q)
    np.testing.assert_allclose(qp.multiply(q, qinv), np.tile([1, 0, 0, 0], (20, 1)), atol=1e-14)
    np.testing.assert_allclose(qp.norm(q) ** 2, qp.multiply(q, qp.conjugate(q))[:, 0], rtol=1e-14)
    np.testing.assert_allclose(qp.norm(qp.normalize(q)), 1, rtol=1e-15)


def test_rotate_matches_scipy_and_preserves_length(rng):
    q = random_unit_quaternions(rng, 100)
    v = rng.normal(size=(100, 3))
    out = qp.rotate(q, v)
    np.testing.assert_allclose(out, to_scipy(q).apply(v), atol=1e-13)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), np.linalg.norm(v, axis=1), rtol=1e-13)
    np.testing.assert_allclose(qp.rotate(-q, v), out, atol=1e-13)  # double cover


def test_rotate_is_eq7_product(rng):
    q = random_unit_quaternions(rng, 10)
    v = rng.normal(size=(10, 3))
    v0 = np.concatenate((np.zeros((10, 1)), v), axis=1)
    v1 = qp.multiply(qp.multiply(q, v0), qp.inverse(q))
    np.testing.assert_allclose(v1[:, 0], 0, atol=1e-14)
    np.testing.assert_allclose(qp.rotate(q, v), v1[:, 1:], atol=1e-14)


@given(unit_quaternions)
def test_exp_log_roundtrip(q):
    q = q if q[0] >= 0 else -q  # principal branch
    assert_same_rotation(qp.exp(qp.log(q)), q, atol=1e-12)
    np.testing.assert_allclose(qp.exp(qp.log(q)), q, atol=1e-12)


def test_log_near_identity_is_finite_and_accurate():
    # Nearly identical quaternions once give 0/0 in a naive log (|v| = 0).
    for eps in [0.0, 1e-300, 1e-17, 1e-12, 1e-9, 1e-6]:
        q = qp.normalize([1.0, eps, 0.0, 0.0])
        lq = qp.log(q)
        assert np.all(np.isfinite(lq))
        np.testing.assert_allclose(lq, [0, np.arctan2(eps, 1.0), 0, 0], rtol=1e-12, atol=1e-300)


def test_log_angle_is_accurate_near_pi():
    theta = np.pi - 1e-9
    q = np.array([np.cos(theta), np.sin(theta), 0, 0])
    np.testing.assert_allclose(qp.log(q), [0, theta, 0, 0], rtol=1e-15)


def test_exp_of_zero_is_identity():
    np.testing.assert_array_equal(qp.exp([0, 0, 0, 0]), [1, 0, 0, 0])


def test_hemisphere_consistent_flips_only_signs(rng):
    keys = random_unit_quaternions(rng, 30)
    out = qp.hemisphere_consistent(keys)
    assert np.all(np.einsum("ij,ij->i", out[1:], out[:-1]) >= 0)
    assert_same_rotation(out, keys, atol=0)
    np.testing.assert_array_equal(out[0], keys[0])
