"""The timing grid's refinement (quatplan.timing.grid): cuts into equal parts, and grading
towards a point where the motion's law is singular (a sharp turn where it meets an acceleration
limit's speed)."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import examples
from quatplan.timing.channels import orientation_channel
from quatplan.timing.grid import Grid, merged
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


def close(a, b, err_msg=""):
    # the same points, evaluated in another batch: numpy's vector loops may round the last
    # bit of a transcendental by its place in the batch
    np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-15, err_msg=err_msg)


def test_a_graded_cut_evaluates_the_geometry_at_its_points(grid):
    p = np.ones(len(grid.delta), int)
    p[[3, 11]] = [4, 2]
    graded = np.zeros(len(grid.delta), int)
    graded[[3, 11, 20]] = [6, -4, 2]
    new = grid.split(p, graded)
    fresh = Grid(grid.path, new.s, new.seg)
    np.testing.assert_array_equal(new.s, fresh.s)
    close(new.speed_r, fresh.speed_r)
    close(new.speed_m, fresh.speed_m)
    for name in new.names:
        close(new.points[name].w_right, fresh.points[name].w_right)
        close(new.points[name].a_left, fresh.points[name].a_left)
        close(new.mids[name].a, fresh.mids[name].a)
    close(new.delta, fresh.delta)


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


def test_merging_a_halved_grid_back_is_halving_only_there(grid):
    # the refinement halves every interval for its error estimate, then keeps the halving
    # where it wants it: the same grid as halving only there
    n = len(grid.delta)
    halved = grid.split(np.full(n, 2))
    chosen = np.zeros(n, bool)
    chosen[[0, 4, 5, 17, n - 1]] = True
    owner = np.clip(np.searchsorted(grid.s, halved.s, side="right") - 1, 0, n - 1)
    inserted = ~np.isin(halved.s, grid.s)
    back = merged(halved, ~inserted | chosen[owner])
    direct = grid.split(chosen)
    np.testing.assert_array_equal(back.s, direct.s)
    np.testing.assert_array_equal(back.seg, direct.seg)
    for name in ("speed_r", "speed_l", "speed_m", "delta", "lam"):
        close(getattr(back, name), getattr(direct, name), err_msg=name)
    for name in grid.names:
        for field in ("w_right", "a_right", "w_left", "a_left"):
            close(getattr(back.points[name], field), getattr(direct.points[name], field))
        close(back.mids[name].w, direct.mids[name].w)
        close(back.mids[name].a, direct.mids[name].a)
    assert merged(halved, np.ones(len(halved.s), bool)) is halved
