"""quatplan.time_optimal against oracles: an independent solver of another formulation
(tests/_timing_reference.py: explicit collocation on an even grid in the rotation angle,
extrapolated), closed forms where that cannot follow, and toppra on the same problem for
per-axis limits. (The closed forms of single paths, the motion itself and the refusals are in
test_timing.py; the two files run on the two workers side by side.)"""

import numpy as np
import pytest
from _timing_reference import reference_duration
from hypothesis import given, settings
from hypothesis import strategies as st
from test_timing import EXACT, METHODS, SEAM, SEAM_TIMES, WITHIN, bang_bang, random_keys, ratios

import quatplan as qp
from quatplan.app.paper import paper_key_poses

# ------------------------------------------------- against an independent solver ---------


@pytest.mark.slow
@settings(max_examples=30)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(2, 6),
    timed=st.booleans(),
    W=st.sampled_from([0.01, 0.1, 1.0, 3.0, 100.0]),
    A=st.sampled_from([0.01, 0.1, 2.0, 10.0, 100.0]),
    method=st.sampled_from(METHODS),
)
def test_the_duration_is_the_converged_optimum(seed, n, timed, W, A, method):
    rng = np.random.default_rng(seed)
    keys = random_keys(rng, n)
    times = np.cumsum(np.r_[0, rng.uniform(0.3, 3.0, n - 1)]) if timed else None
    try:
        curve = qp.Curve(keys, method, times=times)
    except ValueError:  # scipy's spline refuses some keys: named elsewhere
        return
    motion = qp.time_optimal(curve, W, A)
    if method == "slerp":
        # a rotation about a fixed axis per segment, at rest at every knot (random keys: a
        # corner at each): closed form, where the reference's first-order grid cannot follow
        # acceleration phases W^2 / A far below its step
        ref, spread = (
            sum(
                bang_bang(float(qp.rotation_angle(a, b)), W, A)
                for a, b in zip(curve.keys[:-1], curve.keys[1:], strict=True)
            ),
            0.0,
        )
    else:
        ref, spread = reference_duration(curve, W, A)  # spread: its own uncertainty
    assert spread < 1e-4 * ref
    assert abs(motion.duration / ref - 1) <= EXACT
    assert motion.duration >= ref - 2 * spread - 1e-6 * ref  # never faster
    assert motion.duration / ref - 1 <= motion.accuracy + 2 * spread / ref + 1e-5  # honest


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", ["paper", "seam", "seam times", "hold", "two keys"])
def test_every_method_on_the_report_s_families(method, case):
    keys, times = {
        "paper": (paper_key_poses(), None),
        "seam": (SEAM, None),
        "seam times": (SEAM, SEAM_TIMES),
        "hold": (np.concatenate([SEAM[:4], SEAM[3:]]), None),
        "two keys": (SEAM[2:4], None),
    }[case]
    curve = qp.Curve(keys, method, times=times)
    motion = qp.time_optimal(curve, 1.0, 2.0)
    ref, spread = reference_duration(curve, 1.0, 2.0)
    assert spread < 1e-4 * ref
    assert abs(motion.duration / ref - 1) <= EXACT, (motion.duration, ref)
    rw, ra = ratios(motion, 1.0, 2.0)
    assert rw <= 1 + WITHIN and ra <= 1 + WITHIN
    # its accuracy bounds its error, from the default start and from coarser ones (the
    # duration on every other grid point, the estimate before, fell short in 5 of 90 such
    # runs: spline on the seam with its times from 50 intervals was 0.051% above the optimum
    # and said 0.035%, the error in intervals beside a knot that no pair of intervals held)
    for start in (None, 50, 100):
        m = motion if start is None else qp.time_optimal(curve, 1.0, 2.0, grid=start)
        assert m.duration >= ref - 2 * spread - 1e-6 * ref  # never faster
        assert m.duration / ref - 1 <= m.accuracy + 2 * spread / ref, (start, m, ref)


def test_the_paper_s_keys_rank_as_the_converged_optima_do():
    # the default grid ranked c2 slowest of the five smooth paths (3.109 s); converged it is
    # the fastest (3.0965 s) and SQUAD's is 3.0988 s
    out = {m: qp.time_optimal(qp.Curve(paper_key_poses(), m), 1.0, 2.0) for m in METHODS}
    assert out["c2"].duration == pytest.approx(3.0965, abs=2e-4)
    assert out["squad"].duration == pytest.approx(3.0988, abs=2e-4)
    smooth = [m for m in METHODS if m != "slerp"]
    assert min(smooth, key=lambda m: out[m].duration) == "c2"


# ------------------------------------------------------ toppra, per-axis limits ---------


def toppra_duration(path, W, A, n):
    """toppra's TOPP-RA on the same problem: box limits on the components of the world angular
    velocity and acceleration (of a :class:`quatplan.ToolPath`: and of the linear ones, ``W``
    and ``A`` of 6 numbers), the path handed to it by its arc length zeta (with V = the stacked
    rates, V_zeta = V_s / |V_s|, V_zetazeta = (V_ss - V_zeta (V_zeta . V_ss)) / |V_s|^2 in the
    metric that takes a length per radian of W[3] / W[0]: a path at rest at its ends, as c2's,
    has a parameter in which toppra converges), on a grid of n points even in zeta."""
    import logging

    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    logging.getLogger("toppra").setLevel(logging.ERROR)
    tool = isinstance(path, qp.ToolPath)
    curve = path.orientation if tool else path
    metric = np.array([1.0] * 3 + ([(W[0] / W[3]) ** 2] * 3 if tool else []))

    def rates(u, order):
        w = curve(u, order)
        return np.hstack([w, path.position(u, order)]) if tool else w

    lo, hi = curve.domain
    s = np.linspace(lo, hi, 200_001)
    sp = np.sqrt(np.sum(rates(s, 1) ** 2 * metric, axis=1))
    cum = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(s) * (sp[1:] + sp[:-1]))])
    length = cum[-1]
    edge = 1e-7 * (hi - lo)  # c2's curvature grows without bound at its rest ends
    dof = len(metric)

    class Path(toppra.interpolator.AbstractGeometricPath):
        def __call__(self, th, order=0):
            th = np.atleast_1d(np.asarray(th, float))
            if order == 0:
                return np.zeros((len(th), dof))
            u = np.clip(np.interp(th, cum, s), lo + edge, hi - edge)
            v, a = rates(u, 1), rates(u, 2)
            speed = np.sqrt(np.sum(v**2 * metric, axis=1))[:, None]
            vt = v / speed
            if order == 1:
                return vt
            return (a - vt * np.sum(vt * a * metric, axis=1, keepdims=True)) / speed**2

        @property
        def dof(self):
            return dof

        @property
        def path_interval(self):
            return np.array([0.0, length])

        @property
        def waypoints(self):
            return None

    grid = np.linspace(0.0, length, n)
    vlim = np.column_stack([-np.asarray(W), np.asarray(W)])
    alim = np.column_stack([-np.asarray(A), np.asarray(A)])
    inst = algo.TOPPRA(
        [constraint.JointVelocityConstraint(vlim), constraint.JointAccelerationConstraint(alim)],
        Path(),
        gridpoints=grid,
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    return float(inst.compute_trajectory(0, 0).duration)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["squad", "c2", "log_bspline"])
def test_per_axis_limits_agree_with_toppra(method):
    curve = qp.Curve(paper_key_poses(), method)
    W, A = np.array([1.0, 0.8, 1.2]), np.array([2.0, 1.5, 2.5])
    motion = qp.time_optimal(curve, W, A, per_axis=True)
    coarse, fine = toppra_duration(curve, W, A, 2000), toppra_duration(curve, W, A, 4000)
    ref = 2 * fine - coarse  # toppra converges to first order
    assert abs(fine - ref) < 1e-3 * ref
    assert abs(motion.duration / ref - 1) <= EXACT + abs(fine - ref) / ref
    rw, ra = ratios(motion, W, A, per_axis=True)
    assert rw <= 1 + WITHIN and ra <= 1 + WITHIN
