"""quatplan.kinks: one rule for the kinds of knots (smooth, speed jump, corner, rest), as the
knot reports, the check page and the timing use it."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import quatplan as qp
from quatplan.app import examples
from quatplan.kinks import KINDS, KINK_ANGLE, REST_RTOL, knot_kinds
from quatplan.timing.channels import orientation_channel
from quatplan.timing.path import PathGeometry

SEAM = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
SEAM_TIMES = np.array(examples.WELD_SEAM_TIMES)


def _steps(rng, degrees, n=6):
    steps = qp.from_axis_angle(rng.normal(size=(n - 1, 3)), np.radians(degrees))
    keys = [qp.normalize(rng.normal(size=4))]
    for s in steps:
        keys.append(qp.multiply(keys[-1], s))
    return np.array(keys)


def _with_holds(rng, n=7):
    keys = qp.normalize(rng.normal(size=(n, 4)))
    repeat = rng.integers(0, 2, n).astype(bool)
    for j in range(1, n):
        if repeat[j]:
            keys[j] = keys[j - 1]
    return keys


def families():
    """(name, keys, times): the paper's keys, the seam, holds, cusps, 179.9 deg steps and
    uneven times, each without and with key times."""
    rng = np.random.default_rng(26)
    paper = qp.keys_from_axis_angles(examples.PAPER)
    held = np.concatenate((SEAM[:4], SEAM[3:]))
    out_and_back = qp.from_axis_angle([0, 0, 1], np.radians([0, 60, 0, 40, 90]))
    fold = qp.multiply(
        qp.from_axis_angle([1, 0, 0], 0.4),
        qp.from_axis_angle([0, 1, 0], np.radians([0, 30, 80, 30, 0, -50])),
    )
    near_hold = qp.from_scipy(
        Rotation.from_euler(
            "ZYX", [[0, 0, 0], [90, 0, 0], [90.0001, 0, 0], [0, 0, 45]], degrees=True
        )
    )
    line_hold = qp.from_axis_angle([0, 0, 1], np.radians([0, 10, 10, 30, 50]))
    keys = {
        "paper": paper,
        "seam": SEAM,
        "seam held": held,
        "holds 1": _with_holds(rng),
        "holds 2": _with_holds(rng),
        "near hold": near_hold,
        "hold on a line": line_hold,
        "cusps": out_and_back,
        "fold": fold,
        "179.9 deg 1": _steps(rng, 179.9),
        "179.9 deg 2": _steps(rng, 179.9),
        "random": qp.normalize(rng.normal(size=(6, 4))),
    }
    for name, k in keys.items():
        yield name, k, None
        n = len(k)
        times = SEAM_TIMES if name == "seam" else np.r_[0, np.cumsum(rng.uniform(0.2, 3, n - 1))]
        yield name + ", times", k, times
        spread = np.r_[0, np.cumsum(10.0 ** rng.uniform(-3, 3, n - 1))]
        yield name + ", uneven times", k, spread


def _curves():
    for name, keys, times in families():
        for method in qp.METHODS:
            try:
                yield name, method, qp.Curve(keys, method, times=times)
            except ValueError:  # scipy's spline refuses some keys (named elsewhere)
                assert method == "spline"


def test_the_rule():
    e = np.array([1.0, 0.0, 0.0])
    turned = np.array([np.cos(2 * KINK_ANGLE), np.sin(2 * KINK_ANGLE), 0.0])
    nearly = np.array([np.cos(0.5 * KINK_ANGLE), np.sin(0.5 * KINK_ANGLE), 0.0])
    left = [e, e, e, e, e, 1e-7 * e, 0 * e, e]
    right = [turned, 3 * nearly, nearly, -e, 0.5 * REST_RTOL * e, e, 0 * e, 2 * REST_RTOL * e]
    assert knot_kinds(left, right).tolist() == [
        "corner",  # turns by more than KINK_ANGLE
        "smooth",  # turns by less: with no C1 verdict, only the direction is judged
        "smooth",
        "corner",  # reverses
        "corner",  # at rest on the right only (below REST_RTOL of the left)
        "corner",  # at rest on the left only
        "rest",
        "smooth",  # slow, not at rest (above REST_RTOL): the direction is continuous
    ]
    c1 = [False, False, True, False, False, False, True, False]
    assert knot_kinds(left, right, c1).tolist() == [
        "corner",
        "speed jump",
        "smooth",
        "corner",
        "corner",
        "corner",
        "rest",
        "speed jump",
    ]
    # any dimension (a tool path's two channels stacked), and every kind is one of KINDS
    six = knot_kinds(np.eye(6)[:2], np.eye(6)[[0, 2]], [False, False])
    assert six.tolist() == ["speed jump", "corner"] and set(six) <= set(KINDS)


def test_a_speed_at_the_level_of_rounding_is_at_rest():
    # SQUAD out and back about one axis stops at the key where it turns back: its speed there
    # is rounding on one side and exactly 0 on the other, and the report calls the knot at
    # rest (relative to the knot's own speeds alone, the rounding would be a motion)
    keys = qp.from_axis_angle([0, 0, 1], np.radians([0, 60, 0, 40, 90]))
    knot = qp.knot_smoothness(keys, "squad")[0]
    speeds = np.linalg.norm([knot.omega_left, knot.omega_right], axis=1)
    assert speeds.max() > 0 and speeds.max() <= 1e-15 and speeds.min() == 0
    assert knot.kind == "rest" and knot.c1
    both = [knot.omega_left], [knot.omega_right]
    assert knot_kinds(*both).tolist() == ["corner"]
    assert knot_kinds(*both, floor=1e-12).tolist() == ["rest"]


@pytest.mark.parametrize(
    "left, right, c1, message",
    [
        ([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], None, "left and right"),
        ([[1.0, 0.0, 0.0]], [[1.0, 0.0]], None, "left and right"),
        ([[1.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]], [True, False], "c1"),
    ],
)
def test_bad_input_is_named(left, right, c1, message):
    with pytest.raises(ValueError, match=message):
        knot_kinds(left, right, c1)


def _former_check_page_rule(report):
    """The check page's own rule before it took the core's (its kink_kinds, kept here as an
    independent statement of the rule): of the knots that are not C1, a corner where the
    direction of the angular velocity jumps by more than KINK_ANGLE, or where it is zero (below
    1e-6 of the knot's larger one-sided speed) on one side only; else a speed jump."""
    from quatplan._geometry import vector_angle
    from quatplan.timing import KINK_ANGLE

    bad = [k for k in report if not k.c1]
    if not bad:
        return [], []
    wl = np.array([k.omega_left for k in bad])
    wr = np.array([k.omega_right for k in bad])
    nl, nr = np.linalg.norm(wl, axis=-1), np.linalg.norm(wr, axis=-1)
    zero = 1e-6 * np.maximum(nl, nr)
    zl, zr = nl <= zero, nr <= zero
    angle = np.nan_to_num(vector_angle(wl, wr), nan=0.0)
    corner = (zl != zr) | (~zl & ~zr & (angle > KINK_ANGLE))
    return (
        [k for k, c in zip(bad, corner, strict=True) if c],
        [k for k, c in zip(bad, corner, strict=True) if not c],
    )


@pytest.mark.slow
def test_the_reports_kinds_are_the_check_pages_kink_kinds_on_every_family():
    # the check page's kink_kinds (corners and speed jumps of the knots that are not C1) is
    # what SmoothnessReport.corners and .speed_jumps give, for every method on every family
    seen = set()
    for name, method, curve in _curves():
        rep = qp.knot_smoothness(curve)
        corners, speed = _former_check_page_rule(rep)
        assert [k.knot for k in rep.corners] == [k.knot for k in corners], (name, method)
        assert [k.knot for k in rep.speed_jumps] == [k.knot for k in speed], (name, method)
        assert all(k.c1 == (k.kind in ("smooth", "rest")) for k in rep), (name, method)
        seen |= {k.kind for k in rep}
    assert seen == set(KINDS)  # the families show every kind


@pytest.mark.slow
def test_the_timing_stops_at_the_corners():
    # the timing judges each knot by the same rule, on the directions of travel through any
    # held stretch (and a little inside a side that is at rest): where no segment beside a
    # knot is held, its stops are the report's corners, and the knots at rest where the
    # direction of travel turns (SQUAD going out and back through a key)
    checked = 0
    for name, method, curve in _curves():
        path = PathGeometry([orientation_channel(curve, curve.knots)], curve.knots)
        rep = qp.knot_smoothness(curve)
        if path.still_segments.any() or rep.holds:
            continue
        stops = set(path.stop_knots.tolist())
        assert {k.knot for k in rep.corners} <= stops, (name, method)
        assert stops <= {k.knot for k in rep if k.kind in ("corner", "rest")}, (name, method)
        checked += 1
    assert checked > 100
