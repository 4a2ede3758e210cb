"""Angular velocity in closed form, against finite differences; continuity at the knots."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.testing import random_unit_quaternions


def central_difference_omega(keys, u, method, frame, eps=1e-6, **kw):
    dq = (
        qp.interpolate(keys, u + eps, method, **kw) - qp.interpolate(keys, u - eps, method, **kw)
    ) / (2 * eps)
    q = qp.interpolate(keys, u, method, **kw)
    prod = (
        qp.multiply(dq, qp.conjugate(q)) if frame == "world" else qp.multiply(qp.conjugate(q), dq)
    )
    return 2 * prod[..., 1:]


@pytest.mark.parametrize("method", ["slerp", "squad"])
@pytest.mark.parametrize("frame", ["world", "body"])
def test_matches_central_difference_away_from_knots(method, frame, rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 6))
    i = rng.integers(0, 5, 300)
    u = i + rng.uniform(0.01, 0.99, 300)  # away from knots, where the curve is smooth
    om = qp.angular_velocity(keys, u, method, frame=frame)
    fd = central_difference_omega(keys, u, method, frame)
    # Truncation + rounding of the central difference is ~1e-10 here; 1e-8 relative is the
    # accuracy the closed form promises.
    np.testing.assert_allclose(om, fd, rtol=0, atol=1e-8 * np.abs(om).max())


@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_matches_central_difference_near_end_knots(method, paper_keys):
    # At h -> 0 on the first segment the two inner SLERPs of SQUAD coincide (S0 = Q0):
    # the Jacobian series branch is exercised here.
    u = np.array([1e-5, 1e-3, 2.0 - 1e-3, 2.0 - 1e-5])
    om = qp.angular_velocity(paper_keys, u, method)
    fd = central_difference_omega(paper_keys, u, method, "world", eps=1e-7)
    np.testing.assert_allclose(om, fd, atol=1e-7 * np.abs(om).max())


def test_world_and_body_related_by_rotation(paper_keys):
    u = np.linspace(0, 2, 41)
    for method in ("slerp", "squad"):
        w = qp.angular_velocity(paper_keys, u, method, frame="world")
        b = qp.angular_velocity(paper_keys, u, method, frame="body")
        q = qp.interpolate(paper_keys, u, method)
        np.testing.assert_allclose(qp.rotate(q, b), w, atol=1e-13)


def test_slerp_body_rate_is_twice_the_log(paper_keys):
    w = qp.angular_velocity(paper_keys, 0.4, "slerp", frame="body")
    expected = 2 * qp.log(qp.multiply(qp.conjugate(paper_keys[0]), paper_keys[1]))[1:]
    np.testing.assert_allclose(w, expected, atol=1e-15)
    # The magnitude is the rotation angle of the segment, per unit of u.
    dot = paper_keys[0] @ paper_keys[1]
    np.testing.assert_allclose(np.linalg.norm(w), 2 * np.arccos(dot), rtol=1e-12)


def test_one_sided_values_at_knots(paper_keys, rng):
    # SLERP: a real jump at the interior knot (Fig. 3a). SQUAD: continuous (Fig. 3b).
    for frame in ("world", "body"):
        r = qp.angular_velocity(paper_keys, 1.0, "slerp", frame=frame, side="right")
        left = qp.angular_velocity(paper_keys, 1.0, "slerp", frame=frame, side="left")
        assert np.linalg.norm(r - left) > 1.0
        r = qp.angular_velocity(paper_keys, 1.0, "squad", frame=frame, side="right")
        left = qp.angular_velocity(paper_keys, 1.0, "squad", frame=frame, side="left")
        np.testing.assert_allclose(r, left, atol=1e-14)
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 7))
    knots = np.arange(1.0, 6.0)
    r = qp.angular_velocity(keys, knots, "squad", side="right")
    left = qp.angular_velocity(keys, knots, "squad", side="left")
    np.testing.assert_allclose(r, left, atol=1e-12)


def test_one_sided_values_are_the_limits(paper_keys):
    eps = 1e-9
    for method in ("slerp", "squad"):
        left = qp.angular_velocity(paper_keys, 1.0, method, side="left")
        r = qp.angular_velocity(paper_keys, 1.0, method, side="right")
        np.testing.assert_allclose(
            qp.angular_velocity(paper_keys, 1.0 - eps, method), left, atol=1e-7
        )
        np.testing.assert_allclose(qp.angular_velocity(paper_keys, 1.0 + eps, method), r, atol=1e-7)


def test_side_irrelevant_at_end_knots(paper_keys):
    for u in (0.0, 2.0):
        np.testing.assert_array_equal(
            qp.angular_velocity(paper_keys, u, side="left"),
            qp.angular_velocity(paper_keys, u, side="right"),
        )


def test_shape(paper_keys):
    assert qp.angular_velocity(paper_keys, 0.5).shape == (3,)
    assert qp.angular_velocity(paper_keys, np.zeros((2, 5))).shape == (2, 5, 3)
