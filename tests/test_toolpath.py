"""quatplan.ToolPath: the position curves beside the orientation, and their timing together
(against closed forms, an independent solver of another parametrisation, and toppra)."""

import numpy as np
import pytest
from _timing_reference import reference_tool_duration
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline
from test_timing import EXACT, WITHIN, bang_bang, random_keys, rot

import quatplan as qp
from quatplan.app import examples
from quatplan.testing import methods_defined_here
from quatplan.toolpath import BY_CONTINUITY, COUNTERPARTS, POSITION_KINDS

KINDS = POSITION_KINDS
UNEVEN = np.array([0.0, 0.4, 2.0, 2.3, 5.0, 5.5])


def seam_positions(n, rng):
    """A wandering seam: n positions (mm) with steps of 20 to 200 mm."""
    steps = rng.normal(size=(n - 1, 3)) * rng.uniform(20, 200, (n - 1, 1))
    return np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])


def tool(kind, times=None, n=6, seed=1, method="squad", **kw):
    rng = np.random.default_rng(seed)
    return qp.ToolPath(
        seam_positions(n, rng), random_keys(rng, n), method, times, position=kind, **kw
    )


# ------------------------------------------------------------- the position curves ----------


@pytest.mark.parametrize("times", [None, UNEVEN])
@pytest.mark.parametrize("kind", KINDS)
def test_the_position_passes_through_every_key_exactly(kind, times):
    path = tool(kind, times)
    assert np.array_equal(path.position(path.knots), path.positions)
    assert np.array_equal(path.position(path.knots[1:], side="left"), path.positions[1:])


@pytest.mark.parametrize("times", [None, UNEVEN])
@pytest.mark.parametrize("kind", KINDS)
def test_the_rates_are_the_derivatives_of_the_position(kind, times):
    path = tool(kind, times)
    k = path.knots
    u = np.concatenate([np.linspace(a, b, 7)[1:-1] for a, b in zip(k[:-1], k[1:], strict=True)])
    h = 1e-5 * np.min(np.diff(k))
    for order in (1, 2):
        fd = (path.position(u + h, order - 1) - path.position(u - h, order - 1)) / (2 * h)
        got = path.position(u, order)
        scale = max(np.abs(got).max(), np.abs(path.position(u, 1)).max())  # (linear: a = 0)
        assert np.allclose(got, fd, rtol=1e-6, atol=1e-6 * scale)


#: the order up to which each kind is continuous at the knots, in the curve parameter
CONTINUITY = {
    "linear": 0,
    "catmull_rom": 1,
    "catmull_rom_timed": 1,
    "chord_ends": 2,
    "natural": 2,
    "repeated": 2,
    "c2": 2,
}


@pytest.mark.parametrize("times", [None, UNEVEN])
@pytest.mark.parametrize("kind", KINDS)
def test_each_kind_is_as_smooth_as_it_says(kind, times):
    path = tool(kind, times)
    k = path.knots[1:-1]
    for order in (1, 2):
        left, right = path.position(k, order, "left"), path.position(k, order, "right")
        scale = np.abs(right).max()
        # SQUAD's counterpart is C1 in the local parameter h, so in time only at equal steps
        smooth = CONTINUITY[kind] >= order and not (
            kind == "catmull_rom" and times is not None and order == 1
        )
        if smooth:
            assert np.allclose(left, right, rtol=0, atol=1e-12 * scale)
        else:
            assert np.abs(left - right).max() > 1e-3 * scale


def test_squad_s_counterpart_is_eq_9_with_straight_lines():
    path = tool("catmull_rom")
    p = path.positions
    d = np.diff(p, axis=0)
    ctrl = np.zeros_like(p)  # S_i - P_i, with S_0 = P_0, S_n = P_n
    ctrl[1:-1] = (d[:-1] - d[1:]) / 4.0
    s = p + ctrl
    h = np.linspace(0, 1, 11)
    for i in range(len(d)):
        outer = p[i] + h[:, None] * d[i]
        inner = s[i] + h[:, None] * (s[i + 1] - s[i])
        want = outer + (2 * h * (1 - h))[:, None] * (inner - outer)
        assert np.allclose(path.position(i + h), want, atol=1e-12 * np.abs(p).max())


@pytest.mark.parametrize("times", [None, UNEVEN])
def test_the_cubic_splines_are_scipy_s(times):
    for kind, bc in (("natural", "natural"), ("chord_ends", None)):
        path = tool(kind, times)
        k, p = path.knots, path.positions
        if bc is None:
            bc = ((1, (p[1] - p[0]) / (k[1] - k[0])), (1, (p[-1] - p[-2]) / (k[-1] - k[-2])))
        ref = CubicSpline(k, p, bc_type=bc)
        u = np.linspace(k[0], k[-1], 301)
        for order in (0, 1, 2):
            assert np.allclose(
                path.position(u, order), ref(u, order), atol=1e-10 * np.abs(ref(u, order)).max()
            )


def test_the_repeated_ends_relate_acceleration_and_velocity():
    path = tool("repeated", UNEVEN)
    dt = np.diff(UNEVEN)
    v0, a0 = path.position(UNEVEN[0], 1), path.position(UNEVEN[0], 2)
    v1, a1 = path.position(UNEVEN[-1], 1), path.position(UNEVEN[-1], 2)
    assert np.allclose(a0, 2 * v0 / dt[0]) and np.allclose(a1, -2 * v1 / dt[-1])


@pytest.mark.parametrize("times", [None, UNEVEN])
def test_c2_positions_rest_at_the_ends_and_are_the_clamped_spline_inside(times):
    path = tool("c2", times, method="c2")
    k, p = path.knots, path.positions
    scale = np.abs(p).max() / np.diff(k).min() ** 2
    for end in (k[0], k[-1]):
        assert np.allclose(path.position(end, 1), 0, atol=1e-14 * scale)
        assert np.allclose(path.position(end, 2), 0, atol=1e-14 * scale)
    # a quintic Hermite with a cubic spline's data reproduces the cubic: inside, the segments
    # are the clamped spline's (the end segments differ: zero acceleration at the ends)
    ref = CubicSpline(k, p, bc_type="clamped")
    u = np.linspace(k[1], k[-2], 201)
    assert np.allclose(path.position(u), ref(u), atol=1e-10 * np.abs(p).max())


def test_c2_through_two_positions_is_the_minimum_jerk_line():
    keys = np.array([[1.0, 0, 0, 0], rot((0, 0, 1), 1.0)])
    path = qp.ToolPath([[0, 0, 0], [10.0, 20, 30]], keys, "c2")
    h = np.linspace(0, 1, 11)
    want = (10 * h**3 - 15 * h**4 + 6 * h**5)[:, None] * np.array([10.0, 20, 30])
    assert np.allclose(path.position(h), want, atol=1e-12)


def test_c2_positions_stop_at_a_held_position_and_stay_there():
    rng = np.random.default_rng(3)
    keys = random_keys(rng, 5)
    p = seam_positions(5, rng)
    p[2] = p[1]
    path = qp.ToolPath(p, keys, "c2")
    u = np.linspace(1, 2, 51)
    assert np.array_equal(path.position(u), np.broadcast_to(p[1], (51, 3)))
    assert np.abs(path.position(u, 1)).max() == 0
    swings = qp.ToolPath(p, keys, "c2", holds="pass").position(u)
    assert np.linalg.norm(swings - p[1], axis=1).max() > 1.0  # "pass" leaves the hold
    # a robot export's rounding (1e-3 mm) is a hold with hold_length: the position stops at
    # both keys and stays within their distance in between, instead of swinging away
    p2 = p.copy()
    p2[2] += 1e-3
    gap = np.linalg.norm(p2[2] - p2[1])
    held = qp.ToolPath(p2, keys, "c2", hold_length=0.01)
    assert np.abs(held.position([1.0, 2.0], 1)).max() == 0
    assert np.linalg.norm(held.position(u) - p2[1], axis=1).max() <= gap * (1 + 1e-9)
    loose = qp.ToolPath(p2, keys, "c2").position(u)
    assert np.linalg.norm(loose - p2[1], axis=1).max() > 1.0


def test_every_method_has_its_counterpart_and_any_kind_can_be_chosen():
    rng = np.random.default_rng(4)
    keys, p = random_keys(rng, 4), seam_positions(4, rng)
    built_in = {
        "slerp": "linear",
        "squad": "catmull_rom",
        "squad_timed": "catmull_rom_timed",
        "spline": "chord_ends",
        "c2": "c2",
        "log_bspline": "natural",
    }
    assert built_in == COUNTERPARTS
    for method, cls in qp.METHODS.items():
        path = qp.ToolPath(p, keys, method)
        assert path.orientation.method == method
        # a method added to the registry: a position curve as smooth as its orientation
        assert path.position_kind == built_in.get(method, BY_CONTINUITY[cls.continuity])
    assert qp.ToolPath(p, keys, "log_bspline", ends="repeated").position_kind == "repeated"
    assert qp.ToolPath(p, keys, "slerp", position="c2").position_kind == "c2"
    assert "position='c2'" in repr(qp.ToolPath(p, keys))


def test_a_method_without_a_counterpart_gets_a_position_curve_as_smooth_as_it():
    rng = np.random.default_rng(4)
    keys, p = random_keys(rng, 4), seam_positions(4, rng)
    with methods_defined_here():
        for base, kind in ((qp.SlerpCurve, "linear"), (qp.SquadTimedCurve, "catmull_rom_timed")):
            copy = type("Copy", (base,), {"method": f"{base.method}_copy_for_this_test"})
            assert qp.ToolPath(p, keys, copy.method).position_kind == kind
        copy = type("Copy", (qp.C2Curve,), {"method": "c2_copy_for_this_test"})
        path = qp.ToolPath(p, keys, copy.method, times=[0.0, 1.0, 1.5, 4.0])
        assert path.position_kind == "natural"
        np.testing.assert_array_equal(path.position(path.orientation.knots), p)


@pytest.mark.parametrize(
    "positions, kw, match",
    [
        (np.zeros((3, 3)), {}, r"positions of shape \(4, 3\)"),
        (np.zeros((4, 2)), {}, "positions"),
        (np.full((4, 3), np.nan), {}, "positions"),
        ("abc", {}, "positions"),
        (np.zeros((4, 3)), {"position": "bezier"}, "position"),
        (np.zeros((4, 3)), {"hold_length": -1.0}, "hold_length"),
        (np.zeros((4, 3)), {"ends": "loose"}, "ends"),
    ],
)
def test_bad_tool_paths_are_refused(positions, kw, match):
    keys = random_keys(np.random.default_rng(0), 4)
    with pytest.raises(ValueError, match=match):
        qp.ToolPath(positions, keys, "c2", **kw)


def test_bad_position_arguments_are_refused():
    path = tool("c2")
    with pytest.raises(ValueError, match="order"):
        path.position(0.5, 3)
    with pytest.raises(ValueError, match="side"):
        path.position(0.5, 1, "up")
    with pytest.raises(ValueError, match="u"):
        path.position(99.0)


# ------------------------------------------------------------------ the timing ----------


def line_and_turn(length, angle, **kw):
    """A straight line of ``length`` and a turn by ``angle`` about z, both linear in u."""
    keys = np.array([[1.0, 0, 0, 0], rot((0, 0, 1), angle)])
    return qp.ToolPath([[0, 0, 0], [length, 0, 0]], keys, "slerp", **kw)


@pytest.mark.parametrize(
    "length, angle, W, A, V, Acc",
    [
        (100.0, 1.0, 1.0, 2.0, 100.0, 1000.0),  # both velocities bind together
        (500.0, 0.5, 1.0, 2.0, 100.0, 1000.0),  # the linear velocity binds
        (50.0, 2.0, 0.5, 2.0, 250.0, 500.0),  # the angular velocity binds
        (300.0, 0.2, 3.0, 0.5, 500.0, 400.0),  # the linear acceleration and the angular ...
        (10.0, 3.0, 10.0, 1.0, 1000.0, 5000.0),  # a triangle: the angular acceleration alone
    ],
)
def test_a_line_with_a_turn_is_bang_bang_under_the_tighter_limits(length, angle, W, A, V, Acc):
    motion = qp.time_optimal(line_and_turn(length, angle), W, A, v_max=V, a_max=Acc)
    # in u in [0, 1] both move uniformly: u' <= min(V / L, W / phi), u'' <= min(Acc / L, A / phi)
    want = bang_bang(1.0, min(V / length, W / angle), min(Acc / length, A / angle))
    assert motion.duration == pytest.approx(want, rel=EXACT)
    assert motion.duration >= want * (1 - 1e-9)


def test_a_tool_path_that_does_not_turn_is_a_line():
    keys = np.tile([1.0, 0, 0, 0], (3, 1))
    path = qp.ToolPath([[0, 0, 0], [30.0, 40, 0], [60, 80, 0]], keys, "slerp")
    motion = qp.time_optimal(path, 1.0, 1.0, v_max=20.0, a_max=10.0)
    assert motion.duration == pytest.approx(bang_bang(100.0, 20.0, 10.0), rel=EXACT)
    assert np.array_equal(
        motion(np.linspace(0, motion.duration, 7)), np.tile([1.0, 0, 0, 0], (7, 1))
    )


@pytest.mark.parametrize("method", ["squad", "c2", "log_bspline"])
def test_a_tool_that_stays_put_is_timed_as_its_orientation(method):
    keys = random_keys(np.random.default_rng(5), 4)
    path = qp.ToolPath(np.ones((4, 3)), keys, method)
    alone = qp.time_optimal(path.orientation, 1.0, 2.0).duration
    both = qp.time_optimal(path, 1.0, 2.0, v_max=1.0, a_max=1.0).duration
    assert both == pytest.approx(alone, rel=EXACT)


def four_ratios(motion, W, A, V, Acc, n=100_001):
    t = np.union1d(
        np.linspace(0.0, motion.duration, n), np.clip(motion.grid_times, 0.0, motion.duration)
    )
    norms = [
        np.linalg.norm(f(t, k), axis=1).max() / lim
        for f, k, lim in (
            (motion, 1, W),
            (motion, 2, A),
            (motion.position, 1, V),
            (motion.position, 2, Acc),
        )
    ]
    return np.array(norms)


@pytest.mark.slow
@settings(max_examples=14, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(2, 6),
    timed=st.booleans(),
    method=st.sampled_from(["squad", "squad_timed", "spline", "c2", "log_bspline"]),
    W=st.sampled_from([0.1, 1.0, 5.0]),
    A=st.sampled_from([0.5, 2.0, 20.0]),
    V=st.sampled_from([10.0, 100.0, 2000.0]),
    Acc=st.sampled_from([50.0, 1000.0, 1e4]),
)
def test_a_tool_path_is_timed_to_the_converged_optimum_within_all_four_limits(
    seed, n, timed, method, W, A, V, Acc
):
    rng = np.random.default_rng(seed)
    keys, p = random_keys(rng, n), seam_positions(n, rng)
    times = np.cumsum(np.r_[0, rng.uniform(0.3, 3.0, n - 1)]) if timed else None
    try:
        path = qp.ToolPath(p, keys, method, times)
    except ValueError:  # scipy's spline refuses some keys: named elsewhere
        return
    motion = qp.time_optimal(path, W, A, v_max=V, a_max=Acc)
    ref, _, t2 = reference_tool_duration(path, W, A, V, Acc)
    spread = abs(t2 - ref)  # how far the reference itself is from converged
    assert spread < 1e-4 * ref
    assert abs(motion.duration / ref - 1) <= EXACT + spread / ref
    assert motion.duration >= ref - 2 * spread - 1e-6 * ref
    assert four_ratios(motion, W, A, V, Acc).max() <= 1 + WITHIN


@pytest.mark.parametrize("method", ["slerp", "squad", "c2"])
def test_the_tool_motion_is_consistent_and_rests_at_its_ends(method):
    rng = np.random.default_rng(7)
    path = qp.ToolPath(seam_positions(4, rng), random_keys(rng, 4), method, [0, 1, 1.5, 4])
    motion = qp.time_optimal(path, 1.0, 2.0, v_max=200.0, a_max=800.0)
    T = motion.duration
    assert np.allclose(motion.position([0.0, T], 1), 0, atol=1e-9)
    size = np.abs(path.positions).max()
    assert np.allclose(motion.position([0.0, T]), path.positions[[0, -1]], atol=1e-12 * size)
    # the key positions, at the times the motion passes the knots
    at = motion.grid_times[np.isin(motion.grid, path.knots)]
    assert np.allclose(motion.position(np.clip(at, 0, T)), path.positions, atol=1e-6)
    t = np.linspace(0.01, 0.99, 60) * T
    t = t[np.min(np.abs(t[:, None] - motion.grid_times[None, :]), axis=1) > 1e-4 * T]
    h = 1e-6 * T
    for order in (1, 2):
        fd = (motion.position(t + h, order - 1) - motion.position(t - h, order - 1)) / (2 * h)
        got = motion.position(t, order)
        assert np.allclose(got, fd, rtol=1e-4, atol=1e-4 * np.abs(got).max())
    assert np.array_equal(motion.orientation(t, 1), motion(t, 1))
    assert motion.tool is path and motion.curve is path.orientation


@pytest.mark.slow
@pytest.mark.parametrize("method", ["squad", "c2"])
def test_per_axis_tool_limits_agree_with_toppra(method):
    from test_timing_oracles import toppra_duration

    rng = np.random.default_rng(11)
    path = qp.ToolPath(seam_positions(4, rng), random_keys(rng, 4, big=1.5), method)
    W, A = np.array([1.0, 0.8, 1.2]), np.array([2.0, 1.5, 2.5])
    V, Acc = np.array([100.0, 80.0, 120.0]), np.array([300.0, 250.0, 400.0])
    motion = qp.time_optimal(path, W, A, v_max=V, a_max=Acc, per_axis=True)
    limits = (np.r_[W, V], np.r_[A, Acc])
    coarse, fine = (toppra_duration(path, *limits, n) for n in (2000, 4000))
    ref = 2 * fine - coarse
    assert abs(fine - ref) < 1e-3 * ref
    assert abs(motion.duration / ref - 1) <= EXACT + abs(fine - ref) / ref
    t = np.linspace(0, motion.duration, 50_001)
    for f, vel, acc in ((motion, W, A), (motion.position, V, Acc)):
        assert np.max(np.abs(f(t, 1)) / vel) <= 1 + WITHIN
        assert np.max(np.abs(f(t, 2)) / acc) <= 1 + WITHIN


def test_the_limits_of_a_tool_path_are_checked():
    path = tool("c2", method="c2")
    with pytest.raises(ValueError, match="v_max and a_max"):
        qp.time_optimal(path, 1.0, 2.0)
    with pytest.raises(ValueError, match="v_max and a_max"):
        qp.time_optimal(path, 1.0, 2.0, v_max=1.0)
    with pytest.raises(ValueError, match="a_max"):
        qp.time_optimal(path, 1.0, 2.0, v_max=1.0, a_max=-2.0)
    with pytest.raises(ValueError, match="v_max"):
        qp.time_optimal(path, 1.0, 2.0, v_max=[1.0, 2.0, 3.0], a_max=1.0)
    with pytest.raises(ValueError, match="Curve has none"):
        qp.time_optimal(path.orientation, 1.0, 2.0, v_max=1.0, a_max=1.0)
    with pytest.raises(ValueError, match="no positions"):
        qp.time_optimal(path.orientation, 1.0, 2.0).position(0.0)
    keys = np.tile([1.0, 0, 0, 0], (3, 1))
    with pytest.raises(ValueError, match="tool path does not move"):
        qp.time_optimal(
            qp.ToolPath(np.zeros((3, 3)), keys, "slerp"), 1.0, 1.0, v_max=1.0, a_max=1.0
        )


@pytest.mark.parametrize("seed", range(6))
def test_slerp_with_straight_lines_stops_at_every_key_and_is_bang_bang_between(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    keys, p = random_keys(rng, n), seam_positions(n, rng)
    W, A, V, Acc = (
        rng.choice([0.2, 1.0, 4.0]),
        rng.choice([0.5, 2.0, 10.0]),
        rng.choice([20.0, 200.0]),
        rng.choice([100.0, 2000.0]),
    )
    path = qp.ToolPath(p, keys, "slerp", np.cumsum(np.r_[0, rng.uniform(0.1, 5, n - 1)]))
    motion = qp.time_optimal(path, W, A, v_max=V, a_max=Acc)
    want = 0.0
    for j in range(n - 1):
        length = np.linalg.norm(p[j + 1] - p[j])
        angle = float(qp.rotation_angle(path.orientation.keys[j], path.orientation.keys[j + 1]))
        want += bang_bang(1.0, min(V / length, W / angle), min(Acc / length, A / angle))
    assert motion.duration == pytest.approx(want, rel=EXACT)
    assert motion.duration >= want * (1 - 1e-9)
    assert four_ratios(motion, W, A, V, Acc, 20_001).max() <= 1 + WITHIN


def test_the_motion_says_which_limit_binds_where():
    seam = qp.ToolPath(
        examples.WELD_SEAM_POSITIONS,
        qp.keys_from_axis_angles(examples.WELD_SEAM_POSES),
        "c2",
        examples.WELD_SEAM_TIMES,
    )
    motion = qp.time_optimal(seam, 1.0, 2.0, v_max=250.0, a_max=1000.0)
    t, sampled = motion.sampled_ratios(8)
    names = ["angular velocity", "angular acceleration", "linear velocity", "linear acceleration"]
    assert list(sampled) == names
    at = motion.limit_ratios(np.linspace(0, motion.duration, 5001))
    for name in names:
        assert sampled[name].shape == t.shape and at[name].shape == (5001,)
        # each binds somewhere on this seam (to the motion's accuracy), none is exceeded
        assert 1 - 1e-3 <= sampled[name].max() <= 1 + WITHIN
        assert at[name].max() <= 1 + WITHIN
    # a time-optimal motion rides one limit or another nearly all the time (here all but
    # where it turns from one to the next)
    binding = np.array([sampled[n] > 0.999 for n in names])
    assert binding.any(axis=0).mean() > 0.9
    curve_only = qp.time_optimal(seam.orientation, 1.0, 2.0)
    assert list(curve_only.limit_ratios([0.0, 1.0])) == names[:2]
    with pytest.raises(ValueError, match="channel"):
        curve_only.sampled(4, "position")


def test_chord_distances_measure_how_far_the_tcp_leaves_the_polyline():
    line = tool("linear")
    assert np.allclose(line.chord_distances(), 0.0, atol=1e-12 * np.abs(line.positions).max())
    # Catmull-Rom through (0,0), (1,0), (2,1): the first segment leaves (0,0) along its chord
    # (1, 0) and arrives at (1,0) with tangent (1, 0.5) per unit of h, so x = h and
    # y = (h^3 - h^2) / 2, farthest from the chord y = 0 at h = 2/3, |y| = 2/27
    keys = np.tile([1.0, 0, 0, 0], (3, 1))
    path = qp.ToolPath([[0, 0, 0], [1.0, 0, 0], [2.0, 1, 0]], keys, "squad")

    def y(h):  # the cubic's y on segment 0
        return 0.5 * (h**3 - h**2)

    assert path.position(np.array([1 / 3, 2 / 3]))[:, 1] == pytest.approx(
        y(np.array([1 / 3, 2 / 3]))
    )
    assert path.chord_distances(3000)[0] == pytest.approx(abs(y(2 / 3)), rel=1e-6)
    with pytest.raises(ValueError, match="per_segment"):
        path.chord_distances(1)


@pytest.mark.slow
def test_a_tool_path_that_detours_through_microsecond_intervals_keeps_a_bounded_grid():
    """c2 through six keys 0.17 ms, 8.6 ms, 53 us, 4 s and 520 s apart (the sweep's seed 29):
    its positions and orientations detour by 1e8 times the keys' own distances. The local
    rounds split its grid into 850,000 intervals and 23 GB before they were bounded; now it
    returns, with a grid within twice the refinement's bound, within the limits or stretched
    (and saying so)."""
    from test_timing import _spread_times

    from quatplan.timing.solve import LOCAL_GRID_FACTOR, MAX_INTERVALS

    rng = np.random.default_rng(29)
    n = int(rng.integers(2, 7))
    keys, times = random_keys(rng, n), _spread_times(rng, n)
    path = qp.ToolPath(seam_positions(n, rng), keys, "c2", times)
    motion = qp.time_optimal(path, 1.0, 2.0, v_max=100.0, a_max=500.0)
    assert len(motion.grid) <= 2 * LOCAL_GRID_FACTOR * MAX_INTERVALS
    assert motion.accuracy >= motion.scale - 1.0
    assert four_ratios(motion, 1.0, 2.0, 100.0, 500.0).max() <= 1 + WITHIN


def test_a_share_of_the_speed_that_bends_inside_an_interval_is_resolved():
    """log_bspline through six keys 59 us to 11 s apart (the tool sweep's seed 39): just past
    knot 4 the orientation's share of the path's speed rises from 0.77148 to 0.77312 in a
    sixteenth of a grid interval, which the check's quadratic interpolation of the geometry
    did not see: the angular velocity was 0.19% over its limit there. Such intervals are now
    halved (Stages.bend)."""
    from test_timing import _spread_times

    rng = np.random.default_rng(39)
    n = int(rng.integers(2, 7))
    keys, times = random_keys(rng, n), _spread_times(rng, n)
    path = qp.ToolPath(seam_positions(n, rng), keys, "log_bspline", times)
    motion = qp.time_optimal(path, 1.0, 2.0, v_max=100.0, a_max=500.0)
    assert four_ratios(motion, 1.0, 2.0, 100.0, 500.0).max() <= 1 + WITHIN
    _, ratios = motion.sampled_ratios(32)
    assert max(r.max() for r in ratios.values()) <= 1 + WITHIN


def test_the_position_alone_keeps_the_tool_path_s_own_position_curve():
    """time_tool's "position alone" holds the orientation and keeps the position curve as it
    is, options included: c2 with ends="natural" (it was rebuilt with the default rest ends)."""
    from quatplan import tool_timing

    rng = np.random.default_rng(8)
    path = qp.ToolPath(seam_positions(4, rng), random_keys(rng, 4), "c2", ends="natural")
    held = path.with_orientation_held()
    u = np.linspace(*path.domain, 101)
    for order in (0, 1, 2):
        assert np.array_equal(held.position(u, order), path.position(u, order))
    assert np.abs(held.orientation(u, 1)).max() == 0
    x = tool_timing.time_tool(path, 1.0, 2.0, 100.0, 500.0)
    want = qp.time_optimal(held, 1.0, 2.0, v_max=100.0, a_max=500.0).duration
    assert x.position.duration == want
    shares = tool_timing.binding_shares(*x.both.sampled_ratios(8))
    spans = tool_timing.bound_intervals(*x.both.sampled_ratios(8))
    assert shares == pytest.approx(
        {k: sum(b - a for a, b in v) / x.both.duration for k, v in spans.items()}
    )


def test_the_tool_timing_table_says_how_accurate_each_duration_is():
    from quatplan import tool_timing
    from quatplan.timing.motion import accuracy_text

    rng = np.random.default_rng(3)
    keys, positions = random_keys(rng, 3), seam_positions(3, rng)
    timings = {
        m: tool_timing.time_tool(qp.ToolPath(positions, keys, m), 1.0, 2.0, 100.0, 500.0)
        for m in ("slerp", "c2")
    }
    lines = tool_timing.format_tool_timings(timings, "mm").splitlines()
    assert lines[0].split()[:4] == ["method", "both", "within", "orient."]
    for line, (m, x) in zip(lines[2:4], timings.items(), strict=True):
        cells = line.replace("< ", "<").split()
        assert cells[0] == m and float(cells[1]) == round(x.both.duration, 3)
        assert cells[2] == accuracy_text(x.both.accuracy).replace("< ", "<")
    assert "within: how far both may be above the converged optimum" in lines[-1]
    assert accuracy_text(2e-4) == "0.02%" and accuracy_text(3e-7) == "< 0.01%"
    assert accuracy_text(float("nan")) == "unknown"
