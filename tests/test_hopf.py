"""Hopf map (eq. 10), its fibre, and the construction curve (eqs. 12-13)."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from support import unit_quaternions

import quatplan as qp
from quatplan.app import symbolic
from quatplan.testing import random_unit_quaternions


@given(unit_quaternions)
def test_hopf_image_on_unit_sphere(q):
    np.testing.assert_allclose(np.linalg.norm(qp.hopf(q)), 1.0, atol=1e-12)


@given(unit_quaternions, st.floats(-10, 10))
def test_hopf_invariant_under_sign_and_along_fibre(q, phi):
    p = qp.hopf(q)
    np.testing.assert_allclose(qp.hopf(-q), p, atol=1e-14)
    np.testing.assert_allclose(qp.hopf(qp.hopf_fibre(q, phi)), p, atol=1e-12)


def test_hopf_fibre_reaches_minus_q_at_two_pi(rng):
    q = random_unit_quaternions(rng, 5)
    np.testing.assert_allclose(qp.hopf_fibre(q, 2 * np.pi), -q, atol=1e-14)
    np.testing.assert_allclose(qp.hopf_fibre(q, 0.0), q, atol=0)


def test_hopf_is_relabelled_body_y_axis(rng):
    q = random_unit_quaternions(rng, 100)
    v = qp.rotate(q, [0.0, 1.0, 0.0])
    np.testing.assert_allclose(
        qp.hopf(q), np.stack([v[:, 2], -v[:, 0], v[:, 1]], axis=1), atol=1e-14
    )


def test_hopf_separates_points_off_the_fibre(rng):
    # Rotating about an axis other than body y moves the image: the map is not constant.
    q = random_unit_quaternions(rng, 1)[0]
    r = qp.multiply(q, qp.from_axis_angle([1, 0, 0], 0.3))
    assert np.linalg.norm(qp.hopf(r) - qp.hopf(q)) > 0.1


def test_hopf_equals_symbolic_derivation(rng):
    syms = symbolic.quaternion_symbols("q")
    f = sp.lambdify(syms, symbolic.hopf_map(), "numpy")
    q = random_unit_quaternions(rng, 50)
    np.testing.assert_allclose(np.stack(f(*q.T), axis=1), qp.hopf(q), atol=1e-14)


def test_symbolic_hopf_equals_reading_of_eq10():
    derived = symbolic.hopf_map()
    printed = symbolic.printed_hopf_map_reading()
    assert all(sp.expand(a - b) == 0 for a, b in zip(derived, printed, strict=True))


def test_symbolic_hopf_norm_identity():
    w, x, y, z = symbolic.quaternion_symbols("q")
    X, Y, Z = symbolic.hopf_map()
    assert sp.expand(X**2 + Y**2 + Z**2 - (w**2 + x**2 + y**2 + z**2) ** 2) == 0


def test_construction_curve_equals_symbolic_expansion(rng):
    a = symbolic.quaternion_symbols("a")
    b = symbolic.quaternion_symbols("b")
    c = sp.symbols("c1:4", real=True)
    f = sp.lambdify((*a, *b, *c), symbolic.construction_curve_expansion(), "numpy")
    p0 = random_unit_quaternions(rng, 40)
    p = random_unit_quaternions(rng, 40)
    s0 = rng.normal(size=(40, 3))
    ours = qp.construction_curve(p0, p, s0)
    ref = np.stack(f(*p0.T, *p.T, *s0.T), axis=1)
    np.testing.assert_allclose(ours, ref, atol=1e-13)


def test_printed_eq13_equals_derivation():
    derived = symbolic.construction_curve_expansion()
    printed = symbolic.printed_construction_curve()
    assert all(sp.expand(a - b) == 0 for a, b in zip(derived, printed, strict=True))


def test_construction_curve_w_zero_iff_s0_orthogonal_to_axis():
    p0 = qp.from_axis_angle([1, 0, 0], 0.2)
    axis = np.array([0.0, 0.0, 1.0])  # body-frame axis of Q(t) = P0^-1 P(t)
    p = qp.multiply(p0, qp.from_axis_angle(axis, np.linspace(0.1, 1.0, 10)))
    w_orth = qp.construction_curve(p0, p, [1.0, 0.0, 0.0])[:, 0]
    w_skew = qp.construction_curve(p0, p, [0.0, 0.6, 0.8])[:, 0]
    np.testing.assert_allclose(w_orth, 0, atol=1e-15)
    np.testing.assert_allclose(w_skew, -0.8 * np.sin(np.linspace(0.1, 1.0, 10) / 2), atol=1e-14)


def test_construction_curve_accepts_pure_quaternion_s0():
    p0 = qp.from_axis_angle([1, 0, 0], 0.2)
    p = qp.from_axis_angle([0, 1, 0], 0.5)
    np.testing.assert_array_equal(
        qp.construction_curve(p0, p, [0, 1, 2, 3]), qp.construction_curve(p0, p, [1, 2, 3])
    )
    with pytest.raises(ValueError, match="must be pure"):
        qp.construction_curve(p0, p, [0.5, 1, 2, 3])
    with pytest.raises(ValueError, match=r"s0 with shape \(\.\.\., 3\) or \(\.\.\., 4\)"):
        qp.construction_curve(p0, p, [1, 2])
