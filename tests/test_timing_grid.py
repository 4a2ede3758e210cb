"""The timing grid's refinement (quatplan.timing.grid): cuts into equal parts, and grading
towards a point where the motion's law is singular (a sharp turn where it meets an acceleration
limit's speed)."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples
from quatplan.timing.channels import orientation_channel
from quatplan.timing.grid import Grid
from quatplan.timing.path import PathGeometry

SEAM = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)


@pytest.fixture(scope="module")
def grid():
    curve = qp.Curve(SEAM, "squad_timed", times=examples.WELD_SEAM_TIMES)
    path = PathGeometry([orientation_channel(curve, curve.knots)], curve.knots)
    return Grid(path, *path.grid(40))


def _fractions(old, new, j):
    """The new points inside old interval j, as fractions of it."""
    a, b = old.s[j], old.s[j + 1]
    inside = new.s[(new.s > a) & (new.s < b)]
    return (inside - a) / (b - a)


@pytest.mark.parametrize("levels", [3, -3, 5, -1])
@pytest.mark.parametrize("pieces", [1, 2, 4])
def test_a_graded_cut_halves_its_end_part_towards_that_end(grid, pieces, levels):
    j = 7
    p = np.ones(len(grid.delta), int)
    p[j] = pieces
    graded = np.zeros(len(grid.delta), int)
    graded[j] = levels
    new = grid.split(p, graded)
    even = np.arange(1, pieces) / pieces
    towards = 0.5 ** np.arange(abs(levels), 0, -1) / pieces
    expect = np.sort(np.concatenate([even, towards if levels > 0 else 1.0 - towards]))
    np.testing.assert_allclose(_fractions(grid, new, j), expect, rtol=0, atol=1e-12)
    # the other intervals are as they were
    assert len(new.s) == len(grid.s) + len(expect)
    assert np.all(np.diff(new.s) > 0)


def test_a_graded_cut_evaluates_the_geometry_at_its_points(grid):
    p = np.ones(len(grid.delta), int)
    p[[3, 11]] = [4, 2]
    graded = np.zeros(len(grid.delta), int)
    graded[[3, 11, 20]] = [6, -4, 2]
    new = grid.split(p, graded)
    fresh = Grid(grid.path, new.s, new.seg)
    np.testing.assert_array_equal(new.speed_r, fresh.speed_r)
    np.testing.assert_array_equal(new.speed_m, fresh.speed_m)
    for name in new.names:
        np.testing.assert_array_equal(new.points[name].w_right, fresh.points[name].w_right)
        np.testing.assert_array_equal(new.points[name].a_left, fresh.points[name].a_left)
        np.testing.assert_array_equal(new.mids[name].a, fresh.mids[name].a)
    np.testing.assert_allclose(new.delta, fresh.delta, rtol=1e-15)


def test_no_graded_part_is_shorter_than_an_interval_that_can_be_cut_again(grid):
    j = 5
    graded = np.zeros(len(grid.delta), int)
    graded[j] = 60  # 2^-60 of the interval: below the parameter's floating point
    new = grid.split(np.ones(len(grid.delta), int), graded)
    a, b = grid.s[j], grid.s[j + 1]
    inside = new.s[(new.s >= a) & (new.s <= b)]
    assert len(inside) > 2 + 20  # graded down to what the parameter's floating point allows
    assert new.room()[(new.s[:-1] >= a) & (new.s[:-1] < b)].all()


def test_a_split_of_nothing_is_the_same_grid(grid):
    n = len(grid.delta)
    assert grid.split(np.ones(n, int), np.zeros(n, int)) is grid
    assert grid.split(np.zeros(n, bool)) is grid
