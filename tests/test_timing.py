"""quatplan.time_optimal: the fastest rest-to-rest timing of an orientation path (toppra).

Every motion is checked by dense sampling of what it returns, against analytic durations where
they exist (bang-bang / trapezoidal profiles of single-axis rotations), against lower and upper
bounds otherwise (path length / omega_max; a uniform time scaling of a path at rest at its
ends), and against toppra's own parametriser and ECOS wrapper.
"""

import numpy as np
import pytest
from _smoothstep_path import SmoothstepSlerp
from conftest import assert_same_rotation, random_unit_quaternions

import quatplan as qp
from quatplan import _timing
from quatplan.metrics import compare_timings

# the limits hold by dense sampling within these factors (the claims of time_optimal's
# docstring: measured at most 0.05% and 0.26% over the families of keys it names)
W_TOL = 1 + 0.001
A_TOL = 1 + 0.005


def bang_bang(phi, W, A):
    """Time-optimal rest-to-rest duration of a rotation by phi about a fixed axis."""
    return phi / W + W / A if phi > W**2 / A else 2.0 * np.sqrt(phi / A)


def rot(axis, angle):
    return qp.from_axis_angle(axis, angle)


def dense(motion, n=20001):
    t = np.linspace(0.0, motion.duration, n)
    return t, motion(t, 1), motion(t, 2)


def limit_ratios(motion, W, A, per_axis=False):
    """max |w| / W and max |a| / A by dense sampling (per-axis: the worst component)."""
    _, w, a = dense(motion)
    if per_axis:
        return np.max(np.abs(w) / W), np.max(np.abs(a) / A)
    return np.linalg.norm(w, axis=1).max() / W, np.linalg.norm(a, axis=1).max() / A


def interval_ratios(motion, W, A, per_axis=False, per=16):
    """As :func:`limit_ratios`, sampling every grid interval at ``per`` points and just before
    its end (where a limit is exceeded, if at all: between the points it is enforced at)."""
    lam = np.append(np.arange(per) / per, 1 - 1e-9)
    gt = motion.grid_times
    t = np.minimum((gt[:-1, None] + lam * np.diff(gt)[:, None]).ravel(), motion.duration)
    w, a = motion(t, 1), motion(t, 2)
    if per_axis:
        return np.max(np.abs(w) / W), np.max(np.abs(a) / A)
    return np.linalg.norm(w, axis=1).max() / W, np.linalg.norm(a, axis=1).max() / A


def path_length(curve, n=20001):
    """Integral of |w_s| ds (trapezoid on a dense grid containing the knots)."""
    lo, hi = curve.domain
    s = np.union1d(np.linspace(lo, hi, n), curve.knots)
    speed = np.linalg.norm(curve(s, 1), axis=1)
    return float(np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(s)))


def assert_rest_to_rest(motion, keys, W):
    w_ends = motion(np.array([0.0, motion.duration]), 1)
    assert np.linalg.norm(w_ends, axis=1).max() < 1e-6 * np.max(W)
    q_ends = motion(np.array([0.0, motion.duration]))
    assert_same_rotation(q_ends, np.asarray(keys)[[0, -1]], atol=1e-9)


def seam_keys():
    return qp.keys_from_axis_angles(qp.examples.WELD_SEAM_POSES)


def knot_index(motion, knot):
    return int(np.flatnonzero(motion.grid == knot)[0])


def one_sided_speeds(motion, knot):
    """The path speed s' just before and just after a knot (s' jumps where |w_s| does)."""
    t = motion.grid_times[knot_index(motion, knot)]
    _, before, _ = motion.path_parameter(t - 1e-9)
    _, after, _ = motion.path_parameter(t)
    return float(before), float(after)


@pytest.fixture(scope="module")
def paper_squad():
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    return curve, qp.time_optimal(curve, 1.0, 2.0)


# ---------------------------------------------------------------- analytic: one axis ----

@pytest.mark.slow
@pytest.mark.parametrize("deg, W, A", [
    (90, 1.0, 2.0),    # trapezoid: cruises at W
    (10, 1.0, 2.0),    # triangle: W never reached
    (170, 3.0, 0.5),   # triangle, slow acceleration
    (120, 0.2, 5.0),   # nearly all cruise
])
def test_two_key_slerp_is_bang_bang(deg, W, A):
    phi = np.deg2rad(deg)
    keys = np.array([rot((1, 2, 3), 0.3), qp.multiply(rot((1, -1, 2), phi), rot((1, 2, 3), 0.3))])
    curve = qp.Curve(keys, "slerp")
    motion = qp.time_optimal(curve, W, A)
    expected = bang_bang(phi, W, A)
    assert motion.duration == pytest.approx(expected, rel=1e-2)
    # sharper: w_s is constant, so the limits hold exactly between grid points and the motion
    # cannot beat the optimum; with constant s'' per grid interval it loses at most the time
    # of one interval at cruise speed at each end (an acceleration phase shorter than one
    # interval is not resolved: the last case, 0.12% slower)
    n_intervals = len(motion.grid) - 1
    assert expected * (1 - 1e-9) <= motion.duration <= expected + 2 * phi / n_intervals / W
    rw, ra = limit_ratios(motion, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    # the profile is bang-bang: the velocity limit is reached when the rotation is long enough
    # to cruise, and the acceleration limit when its phase spans a few grid intervals
    assert (rw > 0.999) == (phi > W**2 / A)
    if min(phi, W**2 / A) / 2 > 5 * phi / n_intervals:
        assert ra > 0.999
    assert_rest_to_rest(motion, keys, W)


def test_two_key_slerp_per_axis_is_bang_bang():
    # rotation about a fixed axis n: |w_k| = |n_k| |w|, so box limits W_k act on |w| as
    # min_k W_k / |n_k| (likewise for A)
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    phi = 1.7
    keys = np.array([[1.0, 0, 0, 0], rot(axis, phi)])
    W = np.array([1.0, 1.5, 0.2])
    A = np.array([3.0, 2.0, 0.4])
    motion = qp.time_optimal(qp.Curve(keys, "slerp"), W, A, per_axis=True)
    W_eff = np.min(W / np.abs(axis))
    A_eff = np.min(A / np.abs(axis))
    assert motion.duration == pytest.approx(bang_bang(phi, W_eff, A_eff), rel=1e-3)
    rw, ra = limit_ratios(motion, W, A, per_axis=True)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, keys, W)


@pytest.mark.slow
def test_scalar_per_axis_limits_equal_a_box():
    keys = qp.paper_key_poses()
    curve = qp.Curve(keys, "squad")
    a = qp.time_optimal(curve, 1.0, 2.0, per_axis=True)
    b = qp.time_optimal(curve, [1.0, 1.0, 1.0], [2.0, 2.0, 2.0], per_axis=True)
    assert a.duration == b.duration
    # a box of half-width W contains the ball of radius W: per-axis limits are looser
    assert a.duration < qp.time_optimal(curve, 1.0, 2.0).duration


# ---------------------------------------------------------- kinks: SLERP must stop ----

def test_three_key_slerp_stops_at_the_kink():
    # w_s jumps at the knot; at non-zero path speed that is a jump of angular velocity, so the
    # optimal motion comes to rest there: two independent rest-to-rest moves
    k0 = rot((1, 0, 0), 0.2)
    k1 = qp.multiply(rot((0, 0, 1), 1.2), k0)
    k2 = qp.multiply(rot((0, 1, 0), 0.5), k1)
    keys = np.array([k0, k1, k2])
    W, A = 1.0, 2.0
    curve = qp.Curve(keys, "slerp")
    motion = qp.time_optimal(curve, W, A)
    assert motion.duration == pytest.approx(bang_bang(1.2, W, A) + bang_bang(0.5, W, A),
                                            rel=1e-3)
    knot = int(np.flatnonzero(motion.grid == 1.0)[0])
    t_knot = motion.grid_times[knot]
    s, sd, _ = motion.path_parameter(t_knot)
    assert s == 1.0 and sd == 0.0
    assert np.linalg.norm(motion(t_knot, 1)) < 1e-6 * W
    assert_same_rotation(motion(t_knot), k1, atol=1e-12)
    rw, ra = limit_ratios(motion, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, keys, W)


def test_paper_slerp_stops_at_k_and_squad_does_not(paper_squad):
    keys = qp.paper_key_poses()
    slerp = qp.time_optimal(qp.Curve(keys, "slerp"), 1.0, 2.0)
    _, squad = paper_squad
    for motion, stops in ((slerp, True), (squad, False)):
        knot = int(np.flatnonzero(motion.grid == 1.0)[0])
        assert (motion.grid_speed[knot] == 0.0) == stops
    assert squad.grid_speed[np.flatnonzero(squad.grid == 1.0)[0]] > 0.5


# ------------------------------- a change of speed alone is not a kink: the path is timed ----

@pytest.mark.slow
def test_squad_with_uneven_times_is_timed_as_its_path():
    # the paper's SQUAD given key times: segment i is the same curve of its local parameter as
    # without times, so both curves are one geometric path; but its rate per second jumps at
    # every knot by the ratio of the neighbouring intervals
    keys, times = seam_keys(), np.asarray(qp.examples.WELD_SEAM_TIMES, float)
    timed, uniform = qp.Curve(keys, "squad", times=times), qp.Curve(keys, "squad")
    h = np.linspace(0.0, 1.0, 11)
    for i in range(len(keys) - 1):
        np.testing.assert_allclose(timed(times[i] + h * (times[i + 1] - times[i])),
                                   uniform(i + h), atol=1e-12)
    knots = timed.knots[1:-1]
    ratio = (np.linalg.norm(timed(knots, 1, side="left"), axis=1)
             / np.linalg.norm(timed(knots, 1, side="right"), axis=1))
    dt = np.diff(times)
    np.testing.assert_allclose(ratio, dt[1:] / dt[:-1], rtol=1e-9)
    assert np.abs(np.log(ratio)).max() > 1.0  # up to 3.3 times

    W, A = 1.0, 2.0
    mt, mu = qp.time_optimal(timed, W, A), qp.time_optimal(uniform, W, A)
    # the same duration, within the grid error (the two default grids differ: spread by time
    # or by u); measured: 4.3e-4 s apart, against a grid error of 7.8e-3 s
    grid_error = mu.duration - qp.time_optimal(uniform, W, A, grid=3200).duration
    assert grid_error > 0
    assert abs(mt.duration - mu.duration) < 0.25 * grid_error
    # it does not stop at the knots: s' jumps there by the inverse ratio of |w_s|, and the
    # angular velocity is continuous
    for knot, r in zip(knots, ratio, strict=True):
        before, after = one_sided_speeds(mt, knot)
        assert before > 0.5 and after > 0.5
        assert after / before == pytest.approx(r, rel=1e-6)
        t = mt.grid_times[knot_index(mt, knot)]
        np.testing.assert_allclose(mt(t - 1e-9, 1), mt(t, 1), atol=1e-7)
    rw, ra = limit_ratios(mt, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(mt, qp.hemisphere_consistent(keys), W)
    # the motion lies on the curve, and reports the curve's own parameter (time)
    t = np.linspace(0.0, mt.duration, 3001)
    s, sd, _ = mt.path_parameter(t)
    assert s[0] == times[0] and s[-1] == times[-1] and np.all(np.diff(s) >= 0)
    np.testing.assert_allclose(mt(t), timed(s), atol=0)
    np.testing.assert_allclose(mt(t, 1), timed(s, 1) * sd[:, None], atol=1e-15)


@pytest.mark.slow
def test_compare_timings_stops_only_at_kinks():
    # the report of quatplan.metrics: with the seam's times SLERP still stops at every knot
    # (the direction of w_s jumps), plain SQUAD no longer does (only |w_s| jumps)
    out = compare_timings(seam_keys(), ["slerp", "squad"], 1.0, 2.0,
                          times=qp.examples.WELD_SEAM_TIMES)
    assert out["slerp"].stops == (1, 2, 3, 4, 5)
    assert out["squad"].stops == ()
    # measured before the fix: 4.1143 s with stops at knots 1, 2, 4, 5; now as without times
    assert out["squad"].duration < 2.76


@pytest.mark.slow
def test_c2_is_at_rest_at_a_hold_and_says_so():
    # c2 stops its own path at both keys of a hold (w_s = 0 there): the timed motion is at
    # rest at those knots, though the timing's path speed s' is not 0 there; SLERP stops at
    # both as corners; SQUAD passes through
    keys = qp.keys_from_axis_angles([((1, 0, 0), 0), ((1, 0, 0), 30), ((1, 0, 0), 30),
                                     ((0, 1, 0), 30)])
    out = compare_timings(keys, ["slerp", "squad", "c2"], 1.0, 2.0, times=[0.0, 1.0, 2.0, 3.0])
    assert out["slerp"].stops == (1, 2) and out["c2"].stops == (1, 2)
    assert out["squad"].stops == ()
    motion = out["c2"].motion
    t = np.linspace(0.0, motion.duration, 20001)
    w = np.linalg.norm(motion(t, 1), axis=-1)
    at_rest = t[w <= 1e-9 * w.max()]
    assert at_rest.size > 2 and at_rest[0] == 0.0 and at_rest[-1] == motion.duration
    assert np.any((at_rest > 0) & (at_rest < motion.duration))     # at rest inside too


def test_a_jump_of_speed_alone_is_not_a_kink():
    # three keys on one rotation about a fixed axis, the second half traversed 1000 times
    # faster: w_s keeps its direction at the knot and its magnitude jumps 1000 times. The path
    # is one rotation by 1 rad: the bang-bang profile of 1.5 s, without a stop (stopping at
    # the knot would take 2 x 1.0 s)
    axis, base = np.array([1.0, -2.0, 0.5]), rot((0, 1, 1), 0.4)
    keys = np.array([base, qp.multiply(rot(axis, 0.5), base), qp.multiply(rot(axis, 1.0), base)])
    curve = qp.Curve(keys, "slerp", times=[0.0, 1.0, 1.001])
    wl, wr = curve(1.0, 1, side="left"), curve(1.0, 1, side="right")
    assert np.linalg.norm(wr) / np.linalg.norm(wl) == pytest.approx(1000.0, rel=1e-6)
    assert np.linalg.norm(np.cross(wl, wr)) < 1e-9 * np.linalg.norm(wl) * np.linalg.norm(wr)
    W, A = 1.0, 2.0
    motion = qp.time_optimal(curve, W, A)
    expected = bang_bang(1.0, W, A)
    # at most one grid interval of the coarser half (0.5 rad / 40) lost at each end
    assert expected * (1 - 1e-9) <= motion.duration <= expected + 2 * (0.5 / 40) / W
    before, after = one_sided_speeds(motion, 1.0)
    assert after / before == pytest.approx(1e-3, rel=1e-6)
    t = motion.grid_times[knot_index(motion, 1.0)]
    assert np.linalg.norm(motion(t, 1)) == pytest.approx(W, rel=1e-6)  # cruising through it
    rw, ra = limit_ratios(motion, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, keys, W)


def test_reparametrisation_factors():
    # on SQUAD with times, c = ds/dsigma makes |c w_s| continuous at every knot, and is
    # proportional to the intervals (sigma is the uniform parameter, up to scale); its largest
    # rate per unit of sigma is the path's largest |w_s|
    curve = qp.Curve(seam_keys(), "squad", times=qp.examples.WELD_SEAM_TIMES)
    lo, hi, knots = _timing._check_curve(curve)
    ss = _timing._make_grid(lo, hi, knots, None)
    rates = _timing._GridRates(curve, ss)
    wmax = np.linalg.norm(rates.w_right, axis=1).max()
    c, stop, peak = _timing._reparametrisation(rates, ss, knots, wmax)
    assert not stop.any()
    inner = knots[1:-1]
    left = c[:-1] * np.linalg.norm(curve(inner, 1, side="left"), axis=1)
    right = c[1:] * np.linalg.norm(curve(inner, 1, side="right"), axis=1)
    np.testing.assert_allclose(left, right, rtol=1e-9)
    np.testing.assert_allclose(c / np.diff(knots), c[0] / (knots[1] - knots[0]), rtol=1e-9)
    assert (c * peak).max() == pytest.approx(wmax, rel=1e-12)
    # SLERP: every interior knot a stop, every segment its own chain with the peak wmax
    curve = qp.Curve(seam_keys(), "slerp", times=qp.examples.WELD_SEAM_TIMES)
    rates = _timing._GridRates(curve, ss)
    wmax = np.linalg.norm(rates.w_right, axis=1).max()
    c, stop, peak = _timing._reparametrisation(rates, ss, knots, wmax)
    assert stop.all()
    np.testing.assert_allclose(c * peak, wmax, rtol=1e-12)


def test_uniform_scaling_duration_scales_the_curves_own_parameter():
    # it scales the parametrisation, not the timed path: on the 1000-times-faster SLERP the
    # fast half sets k (|w_s| = 500 rad per unit of time), though time_optimal needs 1.5 s
    axis = np.array([0.0, 0.0, 1.0])
    keys = np.array([[1.0, 0, 0, 0], rot(axis, 0.5), rot(axis, 1.0)])
    curve = qp.Curve(keys, "slerp", times=[0.0, 1.0, 1.001])
    assert qp.uniform_scaling_duration(curve, 1.0, 1e9) == pytest.approx(500.0 * 1.001, rel=1e-6)
    # one path, two parametrisations: two uniform durations, one optimal duration
    seam, times = seam_keys(), qp.examples.WELD_SEAM_TIMES
    timed, uniform = qp.Curve(seam, "squad", times=times), qp.Curve(seam, "squad")
    ut = qp.uniform_scaling_duration(timed, 1.0, 2.0)
    uu = qp.uniform_scaling_duration(uniform, 1.0, 2.0)
    assert abs(ut / uu - 1) > 0.1  # measured 6.54 s against 5.18 s


@pytest.mark.slow
@pytest.mark.parametrize("per_axis", [False, True])
def test_a_slow_segment_is_not_held_back(per_axis):
    # the middle segment lasts 1000 times longer than its neighbours: |w_s| there is 1000
    # times below the peak. The held-pose cap is relative to each segment, so the motion
    # cruises at omega_max through it (measured on main: 4.978 s, and per-axis limits failed)
    k1 = rot((1, 0, 0), 1.0)
    k2 = qp.multiply(rot((0, 1, 0), 1.0), k1)
    keys = np.array([[1.0, 0, 0, 0], k1, k2, qp.multiply(rot((0, 0, 1), 1.0), k2)])
    curve = qp.Curve(keys, "squad_timed", times=[0.0, 1.0, 1001.0, 1002.0])
    W, A = 1.0, 2.0
    motion = qp.time_optimal(curve, W, A, per_axis=per_axis)
    t, w, _ = dense(motion)
    s, _, _ = motion.path_parameter(t)
    mid = w[(s > 1.0) & (s < 1001.0)]
    peak = np.abs(mid).max() if per_axis else np.linalg.norm(mid, axis=1).max()
    assert peak > 0.999 * W
    assert motion.duration < 4.9
    rw, ra = limit_ratios(motion, W, A, per_axis)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, keys, W)


# ----------------------------------------- acceleration between the grid points ----

@pytest.mark.parametrize("per_axis", [False, True])
def test_paper_c2_within_the_limits_inside_intervals(per_axis):
    # "c2" starts and ends at rest (w_s = 0 at both ends): near them the path speed is high
    # and a_s s'^2 varies fast inside a grid interval. With the limit enforced at the ends of
    # the intervals only, |alpha| reached 2.0395 for alpha_max = 2 (2%); now at the quarters
    # too: 0.15% (measured)
    curve = qp.Curve(qp.paper_key_poses(), "c2")
    motion = qp.time_optimal(curve, 1.0, 2.0, per_axis=per_axis)
    rw, ra = interval_ratios(motion, 1.0, 2.0, per_axis)
    assert rw <= W_TOL and ra <= A_TOL
    assert ra > 0.999


@pytest.mark.slow
@pytest.mark.parametrize("method", list(qp.METHODS))
def test_random_keys_within_the_limits_inside_intervals(method):
    # velocity-dominated limits (0.1 rad/s, 10 rad/s^2) were the worst of the measured
    # families: every method, three seeded key sets of 3-6 keys, one with uneven times
    rng = np.random.default_rng(77)
    for j in range(3):
        keys = random_unit_quaternions(rng, int(rng.integers(3, 7)))
        times = np.cumsum(rng.uniform(0.2, 3.0, len(keys))) if j == 2 else None
        curve = qp.Curve(keys, method, times=times)
        for per_axis in (False, True):
            motion = qp.time_optimal(curve, 0.1, 10.0, per_axis=per_axis)
            rw, ra = interval_ratios(motion, 0.1, 10.0, per_axis)
            assert rw <= W_TOL and ra <= A_TOL, (j, per_axis, rw, ra)


# ------------------------------------------------------------------ the stage solver ----

@pytest.mark.slow
def test_the_exact_stage_interval_matches_the_constraints(paper_squad):
    # with x given, the u that meet a stage's constraints form an interval, computed exactly:
    # at its ends the constraints hold, and a little beyond them one is violated
    curve, _ = paper_squad
    lo, hi, knots = _timing._check_curve(curve)
    ss = _timing._make_grid(lo, hi, knots, None)
    pb = _timing._setup(curve, knots, ss, np.float64(1.0), np.float64(2.0), False)
    wrapper = _timing._make_ecos_wrapper(pb.tp)(pb.constraints, pb.path, pb.sigma)
    speed, accel = pb.constraints
    xmax, xin = speed.xmax, speed.xin
    mu, mx = _timing._acceleration_rows(pb.path.rates, np.diff(pb.sigma))
    A = accel.A

    def feasible(i, u, x, tol):
        if x > xmax[i] * (1 + tol):
            return False
        d = pb.sigma[i + 1] - pb.sigma[i]
        if np.any(x + 2 * _timing._INNER * d * u > xin[i] * (1 + tol) + tol):
            return False
        return bool(np.all(np.linalg.norm(mu[i] * u + mx[i] * x, axis=-1) <= A * (1 + tol)))

    rng = np.random.default_rng(3)
    checked = 0
    for i in rng.choice(len(ss) - 1, 40, replace=False):
        x = rng.uniform(0.0, min(xmax[i], 3.0))
        interval = wrapper._u_interval(i, x, np.nan, np.nan)
        if interval is None:
            us = np.linspace(-1e3, 1e3, 20001)
            assert not any(feasible(i, u, x, 1e-9) for u in us)
            continue
        u_lo, u_hi = interval
        assert feasible(i, u_lo, x, 1e-9) and feasible(i, u_hi, x, 1e-9)
        width = max(u_hi - u_lo, 1e-6)
        assert not feasible(i, u_lo - 1e-3 * width, x, 0.0)
        assert not feasible(i, u_hi + 1e-3 * width, x, 0.0)
        checked += 1
    assert checked > 20


@pytest.mark.slow
def test_the_stage_solver_does_not_need_ecos_to_converge(monkeypatch, paper_squad):
    # the forward pass and most controllable-set stages are solved exactly; a stage ECOS
    # cannot solve is bisected with the exact test: with ECOS failing everywhere, the same
    # motion
    import ecos

    def failing(*args, **kwargs):
        return {"info": {"exitFlag": -2, "infostring": "simulated failure"}, "x": [0.0, 0.0]}

    curve, ref = paper_squad
    monkeypatch.setattr(ecos, "solve", failing)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    assert motion.duration == pytest.approx(ref.duration, rel=1e-6)
    np.testing.assert_allclose(motion.grid_speed, ref.grid_speed, rtol=1e-5, atol=1e-9)


# ------------------------------------------------------------------ the paper, SQUAD ----

def test_paper_squad_within_limits_and_bounds(paper_squad):
    curve, motion = paper_squad
    keys = qp.paper_key_poses()
    rw, ra = limit_ratios(motion, 1.0, 2.0)
    assert rw <= W_TOL and ra <= A_TOL
    assert rw > 0.999 and ra > 0.999  # the optimum uses both limits
    assert_rest_to_rest(motion, keys, 1.0)
    assert motion.duration >= path_length(curve) / 1.0
    # and it passes through the interior key (the joint K)
    knot = int(np.flatnonzero(motion.grid == 1.0)[0])
    assert_same_rotation(motion(motion.grid_times[knot]), keys[1], atol=1e-12)


def test_paper_squad_per_axis_within_limits(paper_squad):
    curve, _ = paper_squad
    W, A = np.array([1.0, 0.8, 1.2]), np.array([2.0, 1.5, 2.5])
    motion = qp.time_optimal(curve, W, A, per_axis=True)
    rw, ra = limit_ratios(motion, W, A, per_axis=True)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, qp.paper_key_poses(), W)


# ------------------------------------------- a path at rest at its ends: upper bound ----

def test_path_at_rest_at_its_ends_beats_uniform_scaling():
    q0, q1 = rot((0, 0, 1), 0.1), rot((1, 1, 0), 1.3)
    curve = SmoothstepSlerp(q0, q1)
    assert np.all(curve(np.array([0.0, 1.0]), 1) == 0)  # w_s = 0 at both ends
    W, A = 1.0, 2.0
    motion = qp.time_optimal(curve, W, A)
    uniform = qp.uniform_scaling_duration(curve, W, A)
    # the uniform scaling is itself a rest-to-rest motion within the limits, so the optimum is
    # not longer; the discretisation makes our duration longer than the optimum by O(grid
    # step), 0.1% here (see test_duration_converges_from_above), well inside 1%
    assert motion.duration <= uniform * 1.01
    assert motion.duration < uniform  # measured: 1.8054 s against 1.9647 s
    angle = 2 * np.arccos(abs(np.dot(q0, q1)))
    assert motion.duration >= path_length(curve) / W
    assert motion.duration > bang_bang(angle, W, A)  # the fixed-axis optimum is faster still
    rw, ra = limit_ratios(motion, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, [q0, q1], W)


def test_uniform_scaling_duration_of_a_slerp():
    # w_s is constant (|w_s| = phi) and a_s = 0: k = phi / W, duration k (hi - lo)
    keys = np.array([[1.0, 0, 0, 0], rot((0, 1, 0), 0.8)])
    assert qp.uniform_scaling_duration(qp.Curve(keys, "slerp"), 2.0, 1.0) == pytest.approx(0.4)
    # smoothstep: max |w_s| = 1.5 phi (u = 1/2), max |a_s| = 6 phi (u = 0, 1)
    c = SmoothstepSlerp(keys[0], keys[1])
    assert qp.uniform_scaling_duration(c, 2.0, 1.0) == pytest.approx(
        max(1.5 * 0.8 / 2.0, np.sqrt(6 * 0.8 / 1.0)))


# ------------------------------------------------------------- many random keys ----

@pytest.mark.slow
@pytest.mark.parametrize("method", ["squad", "slerp"])
def test_fifty_random_keys(method):
    rng = np.random.default_rng(50)
    keys = random_unit_quaternions(rng, 50)
    curve = qp.Curve(keys, method)
    W, A = 2.0, 5.0
    motion = qp.time_optimal(curve, W, A)
    assert len(motion.grid) == 49 * 40 + 1  # 40 intervals per segment
    assert np.isin(curve.knots, motion.grid).all()
    rw, ra = limit_ratios(motion, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, qp.hemisphere_consistent(keys), W)
    assert motion.duration >= path_length(curve) / W
    boxed = qp.time_optimal(curve, W, A, per_axis=True)
    rw, ra = limit_ratios(boxed, W, A, per_axis=True)
    assert rw <= W_TOL and ra <= A_TOL


@pytest.mark.slow
def test_timed_keys():
    # with key times the parameter is time: domain and knots are the key times
    keys = np.array([rot(a, d) for a, d in [((1, 0, 0), 0.0), ((1, 0, 0), 0.7),
                                            ((1, 1, 0), 1.2), ((0, 1, 1), 1.6)]])
    curve = qp.Curve(keys, "squad_timed", times=[0.0, 0.5, 2.0, 2.4])
    motion = qp.time_optimal(curve, 1.5, 3.0)
    assert np.isin([0.5, 2.0], motion.grid).all()
    rw, ra = limit_ratios(motion, 1.5, 3.0)
    assert rw <= W_TOL and ra <= A_TOL
    assert_rest_to_rest(motion, qp.hemisphere_consistent(keys), 1.5)


# ------------------------------------------------------------------- held poses ----

def test_held_pose_is_crossed_quickly():
    # keys 1 and 2 equal: w_s = 0 on the middle segment; the limits do not bound the path
    # speed there, the cap does (SPEED_CAP times the reference speed, here 1 / s)
    k0 = np.array([1.0, 0, 0, 0])
    k1 = rot((1, 0, 0), 1.0)
    k2 = qp.multiply(rot((0, 1, 0), 0.5), k1)
    W, A = 1.0, 2.0
    moves = bang_bang(1.0, W, A) + bang_bang(0.5, W, A)
    curve = qp.Curve(np.array([k0, k1, k1, k2]), "slerp")
    motion = qp.time_optimal(curve, W, A)
    assert moves < motion.duration < moves + 3.0 / _timing.SPEED_CAP
    rw, ra = limit_ratios(motion, W, A)
    assert rw <= W_TOL and ra <= A_TOL
    s, _, _ = motion.path_parameter(np.linspace(0, motion.duration, 2001))
    q_mid = motion(np.linspace(0, motion.duration, 2001)[(s > 1) & (s < 2)])
    assert_same_rotation(q_mid, np.broadcast_to(k1, q_mid.shape), atol=1e-12)
    # w_s = 0 on one side of knots 1 and 2 only: both are stops
    for knot in (1.0, 2.0):
        assert motion.grid_speed[knot_index(motion, knot)] == 0.0


@pytest.mark.parametrize("method", ["squad", "spline"])
def test_repeated_keys_with_smooth_methods(method):
    k0, k1 = np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)
    k2 = qp.multiply(rot((0, 1, 0), 0.5), k1)
    curve = qp.Curve(np.array([k0, k1, k1, k1, k1, k2]), method)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    rw, ra = limit_ratios(motion, 1.0, 2.0)
    assert rw <= W_TOL and ra <= A_TOL
    assert np.isfinite(motion.duration) and motion.duration < 10.0


# ---------------------------------------------------- the motion is self-consistent ----

@pytest.mark.parametrize("method", ["squad", "slerp"])
def test_angular_velocity_is_the_derivative_of_the_quaternion(method, rng):
    curve = qp.Curve(random_unit_quaternions(rng, 6), method)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    e = 1e-5
    t = rng.uniform(e, motion.duration - e, 400)
    dq = (motion(t + e) - motion(t - e)) / (2 * e)
    w_fd = 2 * qp.multiply(dq, qp.conjugate(motion(t)))[:, 1:]
    # central differences of a C1 curve: O(e^2) where s'' is constant on the stencil, and at
    # most about e |jump of alpha| / 4 <= e A / 2 where the stencil straddles a grid point
    # (s'' jumps there); plus rounding ~1e-16 / e
    np.testing.assert_allclose(w_fd, motion(t, 1), atol=2.0 * e + 1e-9, rtol=0)


def test_motion_follows_the_curve(paper_squad):
    curve, motion = paper_squad
    t = np.linspace(0, motion.duration, 5001)
    s, sd, sdd = motion.path_parameter(t)
    assert s[0] == curve.domain[0] and s[-1] == curve.domain[1]
    assert np.all(np.diff(s) >= 0) and np.all(sd >= 0)
    # s is the integral of s' (trapezoid: exact for the piecewise-linear s' up to the grid
    # intervals it cuts), and s' the integral of s''
    s_int = np.concatenate([[0.0], np.cumsum(0.5 * (sd[1:] + sd[:-1]) * np.diff(t))])
    np.testing.assert_allclose(s_int + s[0], s, atol=1e-6)
    np.testing.assert_allclose(motion(t), curve(s), atol=0)
    np.testing.assert_allclose(motion(t, 1), curve(s, 1) * sd[:, None], atol=1e-15)


@pytest.mark.parametrize("timed", [False, True])
def test_evaluation_matches_toppras_parametriser(paper_squad, timed):
    # toppra's ParametrizeConstAccel (public API) on the same grid and path speeds, on the path
    # that was timed: with uneven key times (timed=True) it is the curve reparametrised with
    # ds/dsigma = scale on every grid interval, written out here independently
    from toppra.interpolator import AbstractGeometricPath
    from toppra.parametrizer import ParametrizeConstAccel

    if timed:
        curve = qp.Curve(seam_keys(), "squad", times=qp.examples.WELD_SEAM_TIMES)
        motion = qp.time_optimal(curve, 1.0, 2.0)
    else:
        curve, motion = paper_squad
    scale = motion._scale
    assert (np.ptp(scale) > 0.5) == timed
    sigma = np.concatenate([[0.0], np.cumsum(np.diff(motion.grid) / scale)])

    class Reparametrised(AbstractGeometricPath):
        def __call__(self, sig, order=0):
            sig = np.atleast_1d(sig)
            i = np.clip(np.searchsorted(sigma, sig, side="right") - 1, 0, len(scale) - 1)
            s = np.minimum(motion.grid[i] + (sig - sigma[i]) * scale[i], motion.grid[i + 1])
            return curve(s, order) * (scale[i, None] ** order if order else 1.0)

        dof = 3
        path_interval = np.array([0.0, sigma[-1]])

    ref = ParametrizeConstAccel(Reparametrised(), sigma, motion._path_speed)
    assert ref.duration == pytest.approx(motion.duration, rel=1e-12)
    t = np.linspace(0, motion.duration, 777)[1:-1]
    for order in (1, 2):
        np.testing.assert_allclose(motion(t, order), ref(t, order), atol=1e-9)


def test_output_shapes(paper_squad):
    _, motion = paper_squad
    assert motion(0.5).shape == (4,)
    assert motion(0.5, 1).shape == (3,)
    t = np.linspace(0, motion.duration, 12).reshape(3, 4)
    assert motion(t).shape == (3, 4, 4)
    assert motion(t, 2).shape == (3, 4, 3)
    s, sd, sdd = motion.path_parameter(t)
    assert s.shape == sd.shape == sdd.shape == (3, 4)
    assert "Motion(duration=" in repr(motion)


# ------------------------------------------------------------- solver cross-checks ----

def test_our_ecos_wrapper_agrees_with_seidel_on_linear_limits():
    # per-axis limits are linear: toppra's seidel LP and our ECOS wrapper solve the same stages
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    lo, hi, knots = _timing._check_curve(curve)
    ss = _timing._make_grid(lo, hi, knots, None)
    W, A = np.full(3, 1.0), np.full(3, 2.0)
    seidel = _timing._time_optimal(curve, knots, ss, W, A, True, solver="seidel")
    ecos = _timing._time_optimal(curve, knots, ss, W, A, True, solver="ecos")
    assert ecos.duration == pytest.approx(seidel.duration, rel=1e-6)
    np.testing.assert_allclose(ecos.grid_speed, seidel.grid_speed, atol=1e-5)


@pytest.mark.slow
def test_our_ecos_wrapper_agrees_with_toppras(monkeypatch, paper_squad):
    # toppra 0.6.10 ships an ECOS wrapper but reports it unavailable; forced on, it solves the
    # same conic problem (its sign slip on (u, x) in the cone does not matter here: our cones
    # have no constant part)
    import toppra.algorithm
    import toppra.solverwrapper.ecos_solverwrapper as ew

    monkeypatch.setattr(ew, "check_solver_availability", lambda name: True)

    def toppras(tp):
        def build(constraints, path, ss):
            return toppra.algorithm.TOPPRA(constraints, path, gridpoints=ss,
                                           solver_wrapper="ecos",
                                           parametrizer="ParametrizeConstAccel")
        return build

    curve, ours = paper_squad
    monkeypatch.setattr(_timing, "_make_toppra_ecos", toppras)
    theirs = qp.time_optimal(curve, 1.0, 2.0)
    assert theirs.duration == pytest.approx(ours.duration, rel=1e-6)
    np.testing.assert_allclose(theirs.grid_speed, ours.grid_speed, atol=1e-5)


@pytest.mark.slow
def test_duration_converges_from_above():
    # TOPP-RA on a grid is conservative: the limits are enforced at the grid points and inside
    # the intervals, so a finer grid is faster; the error is first order in the grid step
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    d = {n: qp.time_optimal(curve, 1.0, 2.0, grid=n).duration for n in (100, 400, 1600)}
    assert d[100] > d[400] > d[1600]
    assert d[400] - d[1600] < 0.5 * (d[100] - d[400])
    assert (d[400] - d[1600]) / d[1600] < 3e-3  # the default grid is within ~0.2% of optimal


# ---------------------------------------------------------------------- the grid ----

def test_grid_arguments():
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    assert len(qp.time_optimal(curve, 1.0, 2.0).grid) == 401
    assert len(qp.time_optimal(curve, 1.0, 2.0, grid=100).grid) == 101
    custom = np.linspace(0, 2, 7) ** 2 / 2  # 0 .. 2, increasing, without the knot 1
    motion = qp.time_optimal(curve, 1.0, 2.0, grid=custom)
    np.testing.assert_array_equal(motion.grid, np.union1d(custom, [1.0]))


def test_a_grid_without_room_to_move_between_stops_is_refused():
    keys = np.array([[1.0, 0, 0, 0], rot((1, 0, 0), 1.0), rot((0, 1, 0), 1.0)])
    with pytest.raises(ValueError, match="grid is too coarse"):
        qp.time_optimal(qp.Curve(keys, "slerp"), 1.0, 2.0, grid=[0.0, 1.0, 2.0])


# --------------------------------------------------------------------- bad input ----

@pytest.mark.parametrize("name, value", [
    ("omega_max", 0.0), ("omega_max", -1.0), ("omega_max", np.nan), ("omega_max", np.inf),
    ("omega_max", "fast"), ("omega_max", [1.0, 2.0, 3.0]),
    ("alpha_max", 0.0), ("alpha_max", -2.0), ("alpha_max", np.inf), ("alpha_max", [[1.0]]),
])
def test_bad_limits(name, value):
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    kw = dict(omega_max=1.0, alpha_max=2.0)
    kw[name] = value
    with pytest.raises(ValueError, match=name):
        qp.time_optimal(curve, **kw)
    with pytest.raises(ValueError, match=name):
        qp.uniform_scaling_duration(curve, **kw)


@pytest.mark.parametrize("name, value", [
    ("omega_max", [1.0, 2.0]), ("omega_max", [1.0, 0.0, 1.0]), ("alpha_max", [1.0, -1.0, 1.0]),
    ("alpha_max", [1.0, np.nan, 1.0]),
])
def test_bad_per_axis_limits(name, value):
    curve = qp.Curve(qp.paper_key_poses(), "squad")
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


@pytest.mark.parametrize("curve, match", [
    ("not a curve", "curve"),
    (_NoKnots(), "knots"),
    (_BadShape(np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)), r"curve\(s, 1\)"),
    (_NaNRates(np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)), r"curve\(s, 2\)"),
    (_BadKnots(np.array([1.0, 0, 0, 0]), rot((1, 0, 0), 1.0)), "curve.knots"),
])
def test_bad_curve(curve, match):
    with pytest.raises(ValueError, match=match):
        qp.time_optimal(curve, 1.0, 2.0)


def test_a_curve_that_does_not_turn_is_refused():
    q = rot((1, 2, 3), 0.4)
    for method in ("slerp", "squad", "spline"):
        with pytest.raises(ValueError, match="curve does not turn"):
            qp.time_optimal(qp.Curve(np.array([q, q, q]), method), 1.0, 2.0)


@pytest.mark.parametrize("kw, match", [
    (dict(per_axis="yes"), "per_axis"), (dict(grid=0), "grid"), (dict(grid=2.5), "grid"),
    (dict(grid=[0.0, 1.0]), "grid"), (dict(grid=[0.0, 1.5, 1.0, 2.0]), "grid"),
    (dict(grid=[[0.0, 2.0]]), "grid"),
])
def test_bad_options(kw, match):
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    with pytest.raises(ValueError, match=match):
        qp.time_optimal(curve, 1.0, 2.0, **kw)


def test_bad_samples():
    with pytest.raises(ValueError, match="samples"):
        qp.uniform_scaling_duration(qp.Curve(qp.paper_key_poses(), "squad"), 1.0, 2.0,
                                    samples=1)


@pytest.mark.parametrize("t", [-0.1, np.nan, [0.0, 1e9]])
def test_motion_refuses_times_outside_its_duration(paper_squad, t):
    _, motion = paper_squad
    with pytest.raises(ValueError, match=r"^t\b|^t\["):
        motion(t)
    with pytest.raises(ValueError, match=r"^t\b|^t\["):
        motion.path_parameter(t)


@pytest.mark.parametrize("order", [3, -1, True, "1"])
def test_motion_refuses_bad_order(paper_squad, order):
    _, motion = paper_squad
    with pytest.raises(ValueError, match="order"):
        motion(0.5, order)


def test_solver_failure_is_a_value_error(monkeypatch):
    # a controllable set toppra cannot compute (NaN), with either stage solver
    import toppra.algorithm

    monkeypatch.setattr(toppra.algorithm.TOPPRA, "_one_step",
                        lambda self, i, K_next: np.full(2, np.nan))
    curve = qp.Curve(qp.paper_key_poses(), "squad")
    for per_axis in (False, True):
        with pytest.raises(ValueError, match="toppra could not time the path"):
            qp.time_optimal(curve, 1.0, 2.0, per_axis=per_axis)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["slerp", "c2", "squad"])
def test_a_held_pose_is_timed(method):
    # Found by the check page: after the path was reparametrised, a held segment (|w_s| of
    # rounding size, 1e-17) set its chain's scale and squeezed the grid to nothing ("Bad input
    # gridpoints." from toppra). The hold must be timed, and the limits kept around it.
    seam = qp.keys_from_axis_angles(qp.examples.WELD_SEAM_POSES)
    held = np.concatenate((seam[:4], seam[3:]))
    curve = qp.Curve(held, method)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    t = np.linspace(0.0, motion.duration, 20001)
    assert np.linalg.norm(motion(t, 1), axis=1).max() <= 1.0 * (1 + 1e-3)
    assert np.linalg.norm(motion(t, 2), axis=1).max() <= 2.0 * (1 + 5e-3)
    s = motion.path_parameter(t)[0]
    if method in ("slerp", "c2"):           # they stand still during the hold
        inside = (s > 3.0) & (s < 4.0)
        q = motion(t[inside])
        assert qp.rotation_angle(q, held[3]).max() < 1e-12


@pytest.mark.slow
def test_limits_far_beyond_any_arm_are_timed_and_beyond_those_refused():
    # 1e300 gave an infinite acceleration, 1e-300 a division by zero: LIMIT_RANGE bounds them
    import warnings

    from quatplan._timing import LIMIT_RANGE

    lo, hi = LIMIT_RANGE
    curve = qp.Curve(qp.paper_key_poses(), "c2")
    for W, A in ((hi, hi), (lo, lo), (hi, lo), (lo, hi)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")                 # no overflow or division warning
            motion = qp.time_optimal(curve, W, A)
        t = np.linspace(0.0, motion.duration, 2001)
        assert np.linalg.norm(motion(t, 1), axis=-1).max() <= W * 1.005
        assert np.linalg.norm(motion(t, 2), axis=-1).max() <= A * 1.05
    for W, A, name in ((10 * hi, 1.0, "omega_max"), (1.0, lo / 10, "alpha_max"),
                       (1e300, 1e300, "omega_max")):
        with pytest.raises(ValueError, match=f"Expected {name} between 1e-12 and 1e\\+12"):
            qp.time_optimal(curve, W, A)
    with pytest.raises(ValueError, match="between"):
        qp.time_optimal(curve, [1.0, 1.0, 1e13], 2.0, per_axis=True)
