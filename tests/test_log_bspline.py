"""Pu et al. (2020), the log-quaternion B-spline, audited as the report audits the Hopf paper."""

import numpy as np
import pytest
from conftest import assert_same_rotation, random_unit_quaternions
from scipy.interpolate import CubicSpline

import quatplan as qp

SEAM = qp.keys_from_axis_angles(qp.examples.WELD_SEAM_POSES)


def test_is_the_natural_cubic_spline_of_the_logs_exponentiated():
    times = np.array(qp.examples.WELD_SEAM_TIMES)
    curve = qp.Curve(SEAM, "log_bspline", times=times)
    t = np.linspace(times[0], times[-1], 301)
    logs = np.array([qp.log(k)[1:] for k in curve.keys])
    p = CubicSpline(times, logs, bc_type="natural")(t)
    ref = qp.exp(np.concatenate((np.zeros((t.size, 1)), p), axis=1))
    assert_same_rotation(curve(t), ref, atol=1e-13)


def test_c2_and_exact_at_the_keys_but_not_at_rest_at_the_ends(rng):
    curve = qp.Curve(SEAM, "log_bspline")
    assert qp.knot_smoothness(curve).c2
    assert_same_rotation(curve(curve.knots), SEAM, atol=1e-13)
    assert np.linalg.norm(curve(0.0, 1)) > 0.01          # it starts moving: not from rest
    # "zero curvature at the end points" is p'' = 0 in log space, not zero angular
    # acceleration: alpha = Jr(2p) 2p'' + dJr/dt 2p' keeps the second term
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    curve = qp.Curve(keys, "log_bspline")
    peak = qp.path_metrics(curve).peak_acceleration
    assert np.linalg.norm(curve(curve.domain[1], 2)) > 1e-3 * peak


def test_changes_shape_under_a_change_of_world_frame(rng):
    r = qp.from_axis_angle([0.3, -1, 0.5], 2.0)
    u = np.linspace(0, 6, 301)
    base = qp.Curve(SEAM, "log_bspline")(u)
    moved = qp.Curve(qp.multiply(r, SEAM), "log_bspline")(u)
    # not a rigid rotation of the same curve: the rotation angle between them varies
    diff = qp.multiply(moved, qp.conjugate(qp.multiply(r, base)))
    angle = 2 * np.arctan2(np.linalg.norm(diff[:, 1:], axis=1), np.abs(diff[:, 0]))
    assert angle.max() > np.radians(0.3)   # 0.47 deg on the seam, more for larger turns
    for method in ("slerp", "squad", "c2"):        # left-invariant methods
        a = qp.Curve(SEAM, method)(u)
        b = qp.Curve(qp.multiply(r, SEAM), method)(u)
        assert_same_rotation(b, qp.multiply(r, a), atol=1e-12)


def test_detours_where_the_logarithm_wraps_past_a_full_turn():
    # keys turning 50 deg at a time about z, 450 deg in all: between 350 and 400 deg the
    # quaternion passes -1 and its logarithm jumps from 175 deg about +z to 160 deg about -z
    keys = qp.from_axis_angle([0, 0, 1], np.radians(np.arange(0, 451, 50)))
    wrap = qp.path_metrics(keys, "log_bspline").path_length
    slerp = qp.path_metrics(keys, "slerp").path_length
    assert slerp == pytest.approx(np.radians(450), rel=1e-9)
    assert wrap > 1.3 * slerp
    # the same poses given as the other sign of the last keys, with shortest_path=False
    flipped = keys * np.where(np.arange(len(keys)) >= 8, -1.0, 1.0)[:, None]
    other = qp.path_metrics(flipped, "log_bspline", shortest_path=False).path_length
    assert abs(other - wrap) > 0.1


def test_sign_of_a_key_matters_without_shortest_path(rng):
    keys = qp.hemisphere_consistent(random_unit_quaternions(rng, 5))
    u = np.linspace(0, 4, 101)
    a = qp.Curve(keys, "log_bspline", shortest_path=False)(u)
    flipped = keys.copy()
    flipped[2] *= -1
    b = qp.Curve(flipped, "log_bspline", shortest_path=False)(u)
    dots = np.abs(np.einsum("ij,ij->i", a, b))
    assert dots.min() < 0.99                     # a different motion through the same poses
    # quatplan's default fixes the signs first: the same curve whichever sign a key has
    assert_same_rotation(qp.Curve(flipped, "log_bspline")(u), qp.Curve(keys, "log_bspline")(u),
                         atol=1e-12)


def test_minus_one_has_no_logarithm():
    keys = np.array([[1.0, 0, 0, 0], [0.0, 1, 0, 0], [-1.0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"keys\[2\] is \(numerically\) -1"):
        qp.Curve(keys, "log_bspline", shortest_path=False)


def test_a_half_turn_step_takes_the_sign_that_has_a_logarithm():
    # there and back by a half turn: the tie-break of hemisphere_consistent gives the last key
    # -1 (no logarithm); both signs are as short a way, so the log spline takes +1
    keys = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [1.0, 0, 0, 0]])
    curve = qp.Curve(keys, "log_bspline")
    np.testing.assert_array_equal(curve.keys[2], [1.0, 0, 0, 0])
    u = np.linspace(0.0, 2.0, 41)
    assert qp.rotation_angle(curve(u), qp.Curve(-keys, "log_bspline")(u)).max() < 1e-12
    assert qp.rotation_angle(curve(np.arange(3.0)), keys).max() < 1e-12
    # a full turn in steps shorter than a half turn still reaches -1: refused, named
    z = qp.from_axis_angle([0.0, 0.0, 1.0], np.radians([120.0, 240.0, 360.0]))
    with pytest.raises(ValueError, match=r"keys\[5\] is \(numerically\) -1"):
        qp.Curve(np.concatenate((keys, z)), "log_bspline")
