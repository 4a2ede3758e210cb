"""quatplan.time_optimal: the fastest rest-to-rest timing of an orientation path.

Checked against closed forms (a single-axis rotation is bang-bang; a precession has constant
curvature), against an independent solver of another formulation (tests/_timing_reference.py:
explicit collocation on an even grid in the rotation angle, extrapolated), against toppra on the
same problem for per-axis limits, and by dense sampling of the motion it returns: within the
limits, at rest at its ends, through the keys, its rates the derivatives of its poses.
"""

import warnings

import numpy as np
import pytest
from _smoothstep_path import ConePath, SmoothstepSlerp, TurnBack
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate
from scipy.spatial.transform import Rotation

import quatplan as qp
from quatplan.app import examples
from quatplan.app.paper import paper_key_poses
from quatplan.metrics import compare_timings
from quatplan.testing import assert_same_rotation
from quatplan.timing import LIMIT_RANGE

#: The timing issue's promises: the duration within 0.05% of the converged optimum, the
#: limits within 0.1% when the motion is sampled densely.
EXACT = 5e-4
WITHIN = 1e-3


def rot(axis, angle):
    return qp.from_axis_angle(axis, angle)


def bang_bang(phi, W, A):
    """Time-optimal rest-to-rest duration of a rotation by phi about a fixed axis."""
    return phi / W + W / A if phi > W**2 / A else 2.0 * np.sqrt(phi / A)


def dense(motion, n=100_001):
    t = np.union1d(
        np.linspace(0.0, motion.duration, n), np.clip(motion.grid_times, 0.0, motion.duration)
    )
    return t, motion(t, 1), motion(t, 2)


def ratios(motion, W, A, per_axis=False, n=100_001):
    _, w, a = dense(motion, n)
    if per_axis:
        return np.max(np.abs(w) / W), np.max(np.abs(a) / A)
    return np.linalg.norm(w, axis=1).max() / W, np.linalg.norm(a, axis=1).max() / A


def random_keys(rng, n, big=2.5):
    q = [np.array([1.0, 0, 0, 0])]
    for _ in range(n - 1):
        q.append(qp.multiply(q[-1], rot(rng.normal(size=3), rng.uniform(0.2, big))))
    return np.array(q)


SEAM = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
SEAM_TIMES = examples.WELD_SEAM_TIMES
#: KUKA A, B, C rows 0,0,0 / 10,0,0 / 0,0,20 / 0,30,0 / 40,0,0 at 0, 1e-7, 1, 2, 3 s
KUKA = qp.from_scipy(
    Rotation.from_euler(
        "ZYX", [[0, 0, 0], [10, 0, 0], [0, 0, 20], [0, 30, 0], [40, 0, 0]], degrees=True
    )
)
KUKA_TIMES = [0.0, 1e-7, 1.0, 2.0, 3.0]


# ---------------------------------------------------------------- closed forms ----------


@pytest.mark.parametrize(
    "deg, W, A",
    [
        (90, 1.0, 2.0),  # trapezoid: cruises at W
        (10, 1.0, 2.0),  # triangle: W never reached
        (170, 3.0, 0.5),  # triangle, slow acceleration
        (120, 0.2, 5.0),  # nearly all cruise
        (179.9, 100.0, 0.01),
    ],
)
def test_a_rotation_about_one_axis_is_bang_bang(deg, W, A):
    phi = np.deg2rad(deg)
    keys = np.array([rot((1, 2, 3), 0.3), qp.multiply(rot((1, -1, 2), phi), rot((1, 2, 3), 0.3))])
    motion = qp.time_optimal(qp.Curve(keys, "slerp"), W, A)
    expected = bang_bang(phi, W, A)
    assert motion.duration == pytest.approx(expected, rel=EXACT / 5)
    assert motion.duration >= expected * (1 - 1e-9)
    assert motion.duration / expected - 1 <= motion.accuracy + 1e-6
    rw, ra = ratios(motion, W, A, n=20001)
    assert rw <= 1 + 1e-9 and ra <= 1 + 1e-9
    assert (rw > 1 - 1e-6) == (phi > W**2 / A)
    ends = motion(np.array([0.0, motion.duration]))
    assert_same_rotation(ends, keys, atol=1e-12)
    assert np.abs(motion(np.array([0.0, motion.duration]), 1)).max() < 1e-12


def test_per_axis_limits_of_a_rotation_about_one_axis():
    # |w_k| = |n_k| |w|: box limits act on |w| as min_k W_k / |n_k| (likewise for A)
    n = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    Wk, Ak = np.array([1.0, 0.8, 2.0]), np.array([2.0, 3.0, 0.5])
    phi = 1.3
    motion = qp.time_optimal(
        qp.Curve(np.array([[1.0, 0, 0, 0], rot(n, phi)]), "slerp"), Wk, Ak, per_axis=True
    )
    W, A = (Wk / np.abs(n)).min(), (Ak / np.abs(n)).min()
    expected = bang_bang(phi, W, A)
    assert motion.duration == pytest.approx(expected, rel=EXACT / 5)
    assert motion.duration >= expected * (1 - 1e-9)
    rw, ra = ratios(motion, Wk, Ak, per_axis=True, n=20001)
    assert rw <= 1 + 1e-9 and ra <= 1 + 1e-9


def cone_duration(path, W, A):
    """The time-optimal duration of a path of constant curvature kappa and length L: from
    rest at the largest acceleration the curvature leaves, x(theta) = (A / kappa)
    sin(2 kappa theta), up to min(W^2, A / kappa), then cruising, and back (by symmetry)."""
    L, k = path.length, path.curvature
    cap = min(W * W, A / k)
    theta1 = np.arcsin(min(1.0, k * cap / A)) / (2 * k)

    def rising(theta):  # time from rest to theta; phi = 2 k theta, dt = dphi / (2k sqrt(x))
        val, _ = integrate.quad(
            lambda phi: np.sqrt(phi / np.sin(phi)) if phi > 0 else 1.0,
            0.0,
            2 * k * theta,
            weight="alg",
            wvar=(-0.5, 0.0),
            epsabs=1e-13,
            epsrel=1e-12,
        )
        return val / (2 * k) / np.sqrt(A / k)

    if 2 * theta1 <= L:
        return 2 * rising(theta1) + (L - 2 * theta1) / np.sqrt(cap)
    return 2 * rising(L / 2)


@pytest.mark.parametrize(
    "speed, spin, W, A",
    [
        (2.0, 3.0, 1.0, 2.0),  # cruises at W
        (2.0, 3.0, 10.0, 2.0),  # cruises on the curvature's own bound A / kappa
        (0.5, 0.4, 10.0, 10.0),  # never cruises
        (4.0, 1.0, 0.3, 50.0),  # nearly all cruise
    ],
)
def test_a_path_of_constant_curvature_matches_its_closed_form(speed, spin, W, A):
    path = ConePath(speed, spin)
    motion = qp.time_optimal(path, W, A)
    expected = cone_duration(path, W, A)
    assert motion.duration == pytest.approx(expected, rel=EXACT / 5)
    assert motion.duration >= expected * (1 - 1e-5)
    assert motion.duration / expected - 1 <= motion.accuracy + 1e-5
    rw, ra = ratios(motion, W, A, n=20001)
    assert rw <= 1 + WITHIN and ra <= 1 + WITHIN


def test_a_path_at_rest_at_its_ends_is_timed():
    # SmoothstepSlerp: w_s = 0 at both ends (the path's own speed vanishes, as c2's does)
    path = SmoothstepSlerp(np.array([1.0, 0, 0, 0]), rot((0, 0, 1), 1.2))
    motion = qp.time_optimal(path, 1.0, 2.0)
    assert motion.duration == pytest.approx(bang_bang(1.2, 1.0, 2.0), rel=1e-5)


METHODS = list(qp.METHODS)


# ----------------------------------------------------- a property of the path ----------


@pytest.mark.slow
@settings(max_examples=25)
@given(seed=st.integers(0, 10_000), n=st.integers(3, 7), method=st.sampled_from(["slerp", "squad"]))
def test_the_same_path_gets_the_same_duration_whatever_its_key_times(seed, n, method):
    # intervals spanning 1e-7 to 1e3 s in one file
    rng = np.random.default_rng(seed)
    keys = random_keys(rng, n)
    dt = 10.0 ** rng.uniform(-7, 3, n - 1)
    timed = qp.time_optimal(qp.Curve(keys, method, times=np.cumsum(np.r_[0, dt])), 1.0, 2.0)
    even = qp.time_optimal(qp.Curve(keys, method), 1.0, 2.0)
    assert abs(timed.duration / even.duration - 1) <= EXACT


def test_a_1e7_s_interval_is_timed_as_its_path():
    # slerp took 5,262.6 s instead of 3.967 s and stopped at knot 1 only: a one-sided rate
    # below 1e-6 of the path's peak counted as a hold
    curve = qp.Curve(KUKA, "slerp", times=KUKA_TIMES)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    assert motion.duration == pytest.approx(3.9671, abs=1e-3)
    np.testing.assert_array_equal(motion.stops, KUKA_TIMES[1:-1])
    assert motion.duration == pytest.approx(
        qp.time_optimal(qp.Curve(KUKA, "slerp"), 1.0, 2.0).duration, rel=EXACT
    )
    # SQUAD's path does not depend on the key times either: nor does its duration
    timed = qp.time_optimal(qp.Curve(KUKA, "squad", times=KUKA_TIMES), 1.0, 2.0)
    even = qp.time_optimal(qp.Curve(KUKA, "squad"), 1.0, 2.0)
    assert timed.duration == pytest.approx(even.duration, rel=EXACT) and len(timed.stops) == 0


@pytest.mark.slow
@pytest.mark.parametrize("method", ["slerp", "squad"])
def test_200_poses_with_intervals_from_1e3_to_1e3_s(method):
    # squad took 74,032 s against 492 s for the same path without times
    rng = np.random.default_rng(200)
    keys = random_keys(rng, 200, big=1.0)
    dt = 10.0 ** rng.uniform(-3, 3, 199)
    timed = qp.time_optimal(qp.Curve(keys, method, times=np.cumsum(np.r_[0, dt])), 1.0, 2.0)
    even = qp.time_optimal(qp.Curve(keys, method), 1.0, 2.0)
    assert timed.duration == pytest.approx(even.duration, rel=EXACT)
    assert timed.accuracy <= EXACT and even.accuracy <= EXACT


def test_uneven_key_times_of_squad_give_its_path_s_duration():
    # the parameter grid gave 3.1165 s by default and 3.6765 s with grid=400 (optimum 3.0988)
    curve = qp.Curve(paper_key_poses(), "squad", times=[0, 0.01, 10])
    motion = qp.time_optimal(curve, 1.0, 2.0)
    assert motion.duration == pytest.approx(3.0988, abs=2e-4)
    assert len(motion.stops) == 0


def test_a_jump_of_speed_alone_is_not_a_stop():
    # SQUAD at uneven times: C1 in its local parameter, so its rate per second jumps at each
    # knot by the ratio of the intervals, in the same direction: the path is smooth there
    curve = qp.Curve(SEAM, "squad", times=SEAM_TIMES)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    assert len(motion.stops) == 0
    for k in range(1, len(SEAM) - 1):
        t = motion.grid_times[np.flatnonzero(motion.grid == curve.knots[k])[0]]
        before, after = motion(np.array([t - 1e-7, t + 1e-7]), 1)
        assert np.linalg.norm(after - before) < 1e-5
        assert np.linalg.norm(after) > 0.05


# ------------------------------------------------------------ stops, holds, cusps -------


@pytest.mark.slow
def test_stops_are_where_the_direction_of_travel_jumps():
    out = {m: qp.time_optimal(qp.Curve(SEAM, m, times=SEAM_TIMES), 1.0, 2.0) for m in METHODS}
    np.testing.assert_array_equal(out["slerp"].stops, SEAM_TIMES[1:-1])
    for m in ("squad", "squad_timed", "spline", "c2", "log_bspline"):
        assert len(out[m].stops) == 0, m
    for m, motion in out.items():
        for s in motion.stops:
            t = motion.grid_times[np.flatnonzero(motion.grid == s)[0]]
            assert np.linalg.norm(motion(t, 1)) < 1e-9, m


@pytest.mark.parametrize("method", ["slerp", "c2", "squad"])
@pytest.mark.slow
def test_a_held_pose_takes_no_time_and_the_motion_passes_it(method):
    held = np.concatenate([SEAM[:4], SEAM[3:]])
    curve = qp.Curve(held, method)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    rw, ra = ratios(motion, 1.0, 2.0, n=20001)
    assert rw <= 1 + WITHIN and ra <= 1 + WITHIN
    if method == "slerp":  # the path stands still between the two keys: no time there
        alone = qp.time_optimal(qp.Curve(SEAM, "slerp"), 1.0, 2.0)
        assert motion.duration == pytest.approx(alone.duration, rel=1e-9)
        np.testing.assert_array_equal(motion.stops, [1, 2, 3, 4, 5, 6])


@pytest.mark.slow
def test_near_held_poses_are_timed():
    # KUKA rows 0,0,0 / 90,0,0 / 90.0001,0,0 / 0,0,45: two poses 1e-4 deg apart
    keys = qp.from_scipy(
        Rotation.from_euler(
            "ZYX", [[0, 0, 0], [90, 0, 0], [90.0001, 0, 0], [0, 0, 45]], degrees=True
        )
    )
    for m in METHODS:
        motion = qp.time_optimal(qp.Curve(keys, m), 1.0, 2.0)
        rw, ra = ratios(motion, 1.0, 2.0, n=20001)
        assert rw <= 1 + WITHIN and ra <= 1 + WITHIN, m
        assert np.isfinite(motion.accuracy) and motion.accuracy <= 1e-3, m


@pytest.mark.parametrize("phi, W, A", [(1.0, 1.0, 2.0), (0.3, 2.0, 0.5), (1.5, 0.2, 10.0)])
def test_a_cusp_inside_a_segment_is_a_stop(phi, W, A):
    # out by phi and back by 2 phi about one axis: two bang-bang motions, at rest between
    path = TurnBack(phi)
    motion = qp.time_optimal(path, W, A)
    assert motion.stops == pytest.approx([0.5], abs=1e-8)
    expected = bang_bang(phi, W, A) + bang_bang(2 * phi, W, A)
    assert motion.duration == pytest.approx(expected, rel=EXACT)
    assert motion.duration >= expected * (1 - 1e-9)
    assert motion.duration / expected - 1 <= motion.accuracy + 1e-9
    t = motion.grid_times[np.flatnonzero(motion.grid == motion.stops[0])[0]]
    assert t == pytest.approx(bang_bang(phi, W, A), rel=EXACT)
    # at rest there, to how closely the cusp is found (CUSP_WIDTH of the segment: the path's
    # own speed there is about 1e-8 per unit of u)
    assert np.linalg.norm(motion(t, 1)) <= 1e-6 * W
    rw, ra = ratios(motion, W, A, n=20001)
    assert rw <= 1 + WITHIN and ra <= 1 + WITHIN


@pytest.mark.slow
def test_a_path_that_swings_out_is_timed_as_its_length():
    # c2 through keys whose first interval is 1e-7 s of 3 s swings round about 1.7e8 times:
    # its path is that long, and the motion takes it at about W
    curve = qp.Curve(KUKA, "c2", times=KUKA_TIMES)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    length = qp.path_metrics(curve, per_segment=20001).path_length
    assert length > 1e9
    assert motion.duration == pytest.approx(length, rel=1e-3)
    assert motion.duration >= length * (1 - 1e-4)


# ------------------------------------------------------------- the motion itself -------


@pytest.mark.parametrize("method", METHODS)
def test_the_motion_passes_through_the_keys_from_rest_to_rest(method):
    curve = qp.Curve(SEAM, method, times=SEAM_TIMES)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    at = np.searchsorted(motion.grid, curve.knots)
    assert_same_rotation(motion(motion.grid_times[at]), curve.keys, atol=1e-9)
    ends = np.array([0.0, motion.duration])
    assert np.linalg.norm(motion(ends, 1), axis=1).max() < 1e-9
    assert np.all(np.diff(motion.grid_times) >= 0)


@pytest.mark.parametrize("method", ["squad", "c2", "log_bspline"])
def test_the_rates_are_the_derivatives_of_the_motion(method):
    curve = qp.Curve(SEAM, method, times=SEAM_TIMES)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    gt = motion.grid_times
    rng = np.random.default_rng(5)
    i = rng.integers(0, len(gt) - 1, 200)
    i = i[np.diff(gt)[i] > 0]
    t = gt[i] + (0.2 + 0.6 * rng.random(len(i))) * np.diff(gt)[i]  # inside intervals
    h = 1e-4 * np.diff(gt)[i]
    q0, q1 = motion(t - h), motion(t + h)
    w_fd = 2 * qp.multiply((q1 - q0) / (2 * h)[:, None], qp.conjugate(motion(t)))[:, 1:]
    w = motion(t, 1)
    a_fd = (motion(t + h, 1) - motion(t - h, 1)) / (2 * h)[:, None]
    scale_w = np.linalg.norm(w, axis=1).max()
    assert np.abs(w_fd - w).max() <= 1e-4 * scale_w
    assert np.abs(a_fd - motion(t, 2)).max() <= 1e-3 * 2.0


def test_the_path_parameter_and_its_derivatives():
    curve = qp.Curve(SEAM, "c2", times=SEAM_TIMES)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    t = np.linspace(0.01, motion.duration - 0.01, 501)
    s, sd, sdd = motion.path_parameter(t)
    assert np.all(np.diff(s) >= 0) and s[0] >= curve.domain[0] and s[-1] <= curve.domain[1]
    np.testing.assert_allclose(motion(t, 1), curve(s, 1) * sd[:, None], rtol=0, atol=1e-4)
    h = 1e-5
    s1 = motion.path_parameter(t + h)[0]
    s0 = motion.path_parameter(t - h)[0]
    np.testing.assert_allclose((s1 - s0) / (2 * h), sd, rtol=1e-4, atol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("per_axis", [False, True])
@pytest.mark.parametrize("method", METHODS)
def test_within_the_limits_when_sampled_densely(method, per_axis):
    for keys, times in ((paper_key_poses(), None), (SEAM, SEAM_TIMES)):
        curve = qp.Curve(keys, method, times=times)
        W = np.array([1.0, 0.7, 1.3]) if per_axis else 1.0
        A = np.array([2.0, 2.5, 1.5]) if per_axis else 2.0
        motion = qp.time_optimal(curve, W, A, per_axis=per_axis)
        rw, ra = ratios(motion, W, A, per_axis=per_axis, n=200_001)
        assert rw <= 1 + WITHIN and ra <= 1 + WITHIN, (rw, ra)


#: x 0, x 40, y 40, z 50 and (1, 1, 0) 70 degrees at 0, 1 ms, 1.001 s, 1.002 s and 1000 s: the
#: smooth methods detour (log_bspline by 4.3e5 rad) through turns far sharper than their keys'
UNEVEN = qp.from_scipy(
    Rotation.from_rotvec(
        np.radians(
            [[0, 0, 0], [40, 0, 0], [0, 40, 0], [0, 0, 50], [70 / np.sqrt(2), 70 / np.sqrt(2), 0]]
        )
    )
)
UNEVEN_TIMES = [0.0, 0.001, 1.001, 1.002, 1000.0]


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_within_the_limits_in_every_grid_interval_on_uneven_times(method):
    # sampled interval by interval (33 points each, however short the interval), so that a
    # sharp turn the motion crosses in microseconds is not stepped over; log_bspline's peak
    # was 8725 rad/s^2 before its s(sigma) was solved on the path's speed across a minimum
    # of that speed inside an interval. squad_timed's path turns within 1e-13 of its arc of
    # the knot at 1.002 s (curvature 8e12 /rad), in intervals too short to halve: it was
    # 0.36% over for 1e-7 s (a strict xfail) before such intervals were slowed on their own
    motion = qp.time_optimal(qp.Curve(UNEVEN, method, times=UNEVEN_TIMES), 1.0, 2.0)
    _, w, a = motion.sampled(32)
    assert np.linalg.norm(w, axis=1).max() <= 1 + WITHIN
    assert np.linalg.norm(a, axis=1).max() <= 2 * (1 + WITHIN)


#: Six random poses at 0, 1 us, 1 ms, 1 s, 1000 s and 1000.001 s: squad_timed's timing did
#: not return (after 420 s): its intervals beside the knot at 1000 s were too short to halve,
#: and the refinement went on halving nothing
SIX = np.array(
    [
        [0.6245375361916958, -0.009617611414231427, -0.16535602963229007, -0.7632285050379972],
        [0.7334610494390518, 0.32829432173548506, 0.32863677490225185, 0.4962414709129511],
        [0.2594847981645881, -0.47497753067460835, -0.5946008874666318, -0.5945702393322662],
        [0.6481187185521761, -0.6908397200362993, -0.28211520814748375, -0.15196584226185392],
        [0.10111543596703727, 0.2590016770036262, -0.5622987119791965, -0.7787900605587119],
        [-0.0030516377865637697, 0.8389583292960308, 0.5233677466100981, 0.14908323520738476],
    ]
)
SIX_TIMES = [0.0, 1e-6, 1e-3, 1.0, 1000.0, 1000.001]


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
# (c2 detours by 3e11 rad through these keys: beside its cusps 0.6 and 600 s along its parameter, x
# grows as a power of the arc length (above 1.3), so the interval next to it changed
# speed by the same factor however often it was halved; the rounds stalled, and the motion
# was stretched by 0.085%, a strict xfail, until such intervals that hold a negligible time
# were left as they are)
def test_a_grid_that_cannot_be_cut_further_ends_the_refinement(method):
    if method == "spline":
        with pytest.raises(ValueError, match="scipy's RotationSpline cannot be built"):
            qp.Curve(SIX, method, times=SIX_TIMES)
        return
    motion = qp.time_optimal(qp.Curve(SIX, method, times=SIX_TIMES), 1.0, 2.0)
    _, w, a = motion.sampled(32)
    assert np.linalg.norm(w, axis=1).max() <= 1 + WITHIN
    assert np.linalg.norm(a, axis=1).max() <= 2 * (1 + WITHIN)
    assert motion.scale == 1.0 and motion.accuracy <= EXACT


def _spread_times(rng, n):
    return np.cumsum(np.r_[0, 10.0 ** rng.uniform(-7, 3, n - 1)])


@pytest.mark.slow
@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 10_000), method=st.sampled_from(METHODS))
def test_within_the_limits_on_key_times_from_1e7_to_1e3_s(seed, method):
    # every method, 2 to 6 random keys, intervals from 1e-7 to 1e3 s in one file: before the
    # acceleration limit's speed was bounded at the grid points, log_bspline ran through a
    # near-cusp (curvature 3.3e9 at a grid point, 1e-7 of its parameter wide) at full speed,
    # 1.7e9 times its limit, and c2, spline and squad_timed by 2.4e6, 7.2e7 and 10 times;
    # a grid point the pilot placed on the next segment's first (squad_timed, a 2e-7 s
    # interval at 849 s) failed with a numpy shape error
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    keys, times = random_keys(rng, n), _spread_times(rng, n)
    try:
        curve = qp.Curve(keys, method, times=times)
    except ValueError:  # scipy's spline refuses some keys: named elsewhere
        if method != "spline":
            raise
        return
    motion = qp.time_optimal(curve, 1.0, 2.0)
    _, w, a = motion.sampled(32)
    assert np.linalg.norm(w, axis=1).max() <= 1 + WITHIN
    assert np.linalg.norm(a, axis=1).max() <= 2 * (1 + WITHIN)


@pytest.mark.slow
def test_the_motion_keeps_its_limits_into_a_rest_end_of_a_long_path():
    # c2 through six random keys, intervals from 1e-7 to 1e3 s: a 1.7e8 s motion. Sampled evenly
    # in time it read 5,993 rad/s^2 at its end, where its speed was 1e-8 short of the stop
    # and the curvature of the rest end's point, rounding over a vanishing speed, was 1e19
    rng = np.random.default_rng(0)
    n = int(rng.integers(2, 7))
    keys, times = random_keys(rng, n), _spread_times(rng, n)
    motion = qp.time_optimal(qp.Curve(keys, "c2", times=times), 1.0, 2.0)
    rw, ra = ratios(motion, 1.0, 2.0)
    assert rw <= 1 + WITHIN and ra <= 1 + WITHIN


def test_per_axis_limits_hold_at_a_rest_end():
    # c2 through two keys 191 s apart, per axis: at its last point the geometry was taken
    # "a little to the right", outside the segment, where the direction of a rest is rounding
    # noise: its components were 1.36 times the x limit at the end of the motion
    rng = np.random.default_rng(11)
    n = int(rng.integers(2, 7))
    keys, times = random_keys(rng, n), _spread_times(rng, n)
    W, A = np.array([1.0, 0.7, 1.3]), np.array([2.0, 2.5, 1.5])
    motion = qp.time_optimal(qp.Curve(keys, "c2", times=times), W, A, per_axis=True)
    _, w, a = motion.sampled(32)
    assert (np.abs(w) / W).max() <= 1 + WITHIN
    assert (np.abs(a) / A).max() <= 1 + WITHIN


@pytest.mark.slow
def test_limits_far_beyond_any_arm_are_timed_and_beyond_those_refused():
    lo, hi = LIMIT_RANGE
    curve = qp.Curve(paper_key_poses(), "c2")
    for W, A in ((hi, hi), (lo, lo), (hi, lo), (lo, hi), (0.01, 100.0), (100.0, 0.01)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no overflow or division warning
            motion = qp.time_optimal(curve, W, A)
        rw, ra = ratios(motion, W, A, n=20001)
        assert rw <= 1 + WITHIN and ra <= 1 + WITHIN
    for W, A, name in (
        (10 * hi, 1.0, "omega_max"),
        (1.0, lo / 10, "alpha_max"),
        (1e300, 1e300, "omega_max"),
    ):
        with pytest.raises(ValueError, match=f"Expected {name} between 1e-12 and 1e\\+12"):
            qp.time_optimal(curve, W, A)
    with pytest.raises(ValueError, match="between"):
        qp.time_optimal(curve, [1.0, 1.0, 1e13], 2.0, per_axis=True)


@pytest.mark.slow
def test_a_finer_start_can_only_be_more_accurate():
    curve = qp.Curve(SEAM, "c2", times=SEAM_TIMES)
    coarse, fine = (qp.time_optimal(curve, 1.0, 2.0, grid=g) for g in (50, 2000))
    assert len(fine.grid) >= 2000
    assert abs(coarse.duration / fine.duration - 1) <= coarse.accuracy + fine.accuracy
    tight = qp.time_optimal(curve, 1.0, 2.0, rtol=1e-6)
    assert tight.accuracy <= 1e-6 or len(tight.grid) > 30000
    assert abs(tight.duration / fine.duration - 1) <= fine.accuracy + 1e-6


@pytest.mark.slow
def test_compare_timings_reports_stops_and_accuracy():
    out = compare_timings(SEAM, ["slerp", "squad", "c2"], 1.0, 2.0, times=SEAM_TIMES)
    assert out["slerp"].stops == (1, 2, 3, 4, 5)
    assert out["squad"].stops == () and out["c2"].stops == ()
    for x in out.values():
        assert 0 <= x.accuracy <= EXACT
        assert x.peak_speed <= 1 + WITHIN and x.peak_acceleration <= 2 * (1 + WITHIN)
        assert x.duration >= x.lower_bound


def test_uniform_scaling_duration_of_a_slerp():
    keys = np.array([[1.0, 0, 0, 0], rot((0, 0, 1), 1.0)])
    # w_s = 1 rad/u, a_s = 0: k = max(1 / W, 0) over one unit of u
    assert qp.uniform_scaling_duration(qp.Curve(keys, "slerp"), 0.5, 2.0) == pytest.approx(2.0)


# --------------------------------------------------------------------- bad input ----


@pytest.mark.parametrize(
    "name, value",
    [
        ("omega_max", 0.0),
        ("omega_max", -1.0),
        ("omega_max", np.nan),
        ("omega_max", np.inf),
        ("omega_max", "fast"),
        ("omega_max", [1.0, 2.0, 3.0]),
        ("alpha_max", 0.0),
        ("alpha_max", -2.0),
        ("alpha_max", np.inf),
        ("alpha_max", [[1.0]]),
    ],
)
def test_bad_limits(name, value):
    curve = qp.Curve(paper_key_poses(), "squad")
    kw = dict(omega_max=1.0, alpha_max=2.0)
    kw[name] = value
    with pytest.raises(ValueError, match=name):
        qp.time_optimal(curve, **kw)
    with pytest.raises(ValueError, match=name):
        qp.uniform_scaling_duration(curve, **kw)


@pytest.mark.parametrize(
    "name, value",
    [
        ("omega_max", [1.0, 2.0]),
        ("omega_max", [1.0, 0.0, 1.0]),
        ("alpha_max", [1.0, -1.0, 1.0]),
        ("alpha_max", [1.0, np.nan, 1.0]),
    ],
)
def test_bad_per_axis_limits(name, value):
    curve = qp.Curve(paper_key_poses(), "squad")
    kw = dict(omega_max=1.0, alpha_max=2.0)
    kw[name] = value
    with pytest.raises(ValueError, match=name):
        qp.time_optimal(curve, per_axis=True, **kw)


class _NoKnots:
    domain = (0.0, 1.0)

    def __call__(self, u, order=0, frame="world", side="right"):
        return np.zeros(np.shape(u) + (3,))


class _BadShape(SmoothstepSlerp):
    def __call__(self, u, order=0, frame="world", side="right"):
        out = super().__call__(u, order, frame, side)
        return out[:, :2] if order else out


class _NaNRates(SmoothstepSlerp):
    def __call__(self, u, order=0, frame="world", side="right"):
        out = super().__call__(u, order, frame, side)
        return out * np.nan if order == 2 else out


class _BadKnots(SmoothstepSlerp):
    def __init__(self, q0, q1):
        super().__init__(q0, q1)
        self.knots = np.array([0.0, 0.7])


@pytest.mark.parametrize(
    "curve, match",
    [
        ("not a curve", "curve"),
        (_NoKnots(), "knots"),
        (_BadShape(np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)), r"curve\(s, 1\)"),
        (_NaNRates(np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)), r"curve\(s, 2\)"),
        (_BadKnots(np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)), "curve.knots"),
    ],
)
def test_bad_curve(curve, match):
    with pytest.raises(ValueError, match=match):
        qp.time_optimal(curve, 1.0, 2.0)


def test_a_curve_that_does_not_turn_is_refused():
    q = rot((1, 2, 3), 0.4)
    for method in ("slerp", "squad", "spline"):
        with pytest.raises(ValueError, match="curve does not turn"):
            qp.time_optimal(qp.Curve(np.array([q, q, q]), method), 1.0, 2.0)
    # poses 1e-7 rad apart: rates at the rounding of a near-identity logarithm, not a path
    near = np.array([q, qp.multiply(q, rot((1, 0, 0), 1e-7)), qp.multiply(q, rot((0, 1, 0), 1e-7))])
    with pytest.raises(ValueError, match="curve does not turn .* less than 1e-06"):
        qp.time_optimal(qp.Curve(near, "slerp"), 1.0, 2.0)


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(per_axis="yes"), "per_axis"),
        (dict(grid=0), "grid"),
        (dict(grid=2.5), "grid"),
        (dict(grid=[0.0, 1.0]), "grid"),
        (dict(rtol=0.0), "rtol"),
        (dict(rtol=-1.0), "rtol"),
    ],
)
def test_bad_options(kw, match):
    curve = qp.Curve(paper_key_poses(), "squad")
    with pytest.raises(ValueError, match=match):
        qp.time_optimal(curve, 1.0, 2.0, **kw)


def test_bad_samples():
    with pytest.raises(ValueError, match="samples"):
        qp.uniform_scaling_duration(qp.Curve(paper_key_poses(), "squad"), 1.0, 2.0, samples=1)


@pytest.fixture(scope="module")
def paper_squad():
    return qp.time_optimal(qp.Curve(paper_key_poses(), "squad"), 1.0, 2.0)


@pytest.mark.parametrize("t", [-0.1, np.nan, [0.0, 1e9]])
def test_motion_refuses_times_outside_its_duration(paper_squad, t):
    with pytest.raises(ValueError, match=r"^t\b|^t\["):
        paper_squad(t)
    with pytest.raises(ValueError, match=r"^t\b|^t\["):
        paper_squad.path_parameter(t)


@pytest.mark.parametrize("order", [3, -1, True, "1"])
def test_motion_refuses_bad_order(paper_squad, order):
    with pytest.raises(ValueError, match="order"):
        paper_squad(0.5, order)


def test_output_shapes(paper_squad):
    m = paper_squad
    assert m(0.3).shape == (4,) and m(0.3, 1).shape == (3,)
    assert m(np.zeros((2, 3)), 2).shape == (2, 3, 3)
    assert [a.shape for a in m.path_parameter(np.zeros(5))] == [(5,)] * 3
    assert "Motion(duration=3.09" in repr(m)
