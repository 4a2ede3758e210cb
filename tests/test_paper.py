"""The paper's printed numbers (Section 3), within their 3-decimal rounding.

Where a printed number does not reproduce, the test pins what we believe is right and the
evidence for it; the README's 'Differences from the paper' explains each case.
"""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import paper
from quatplan.app.paper import paper_key_poses

HALF = paper.PRINT_HALF_ULP + 1e-12  # a correctly rounded 3-decimal value is within this


@pytest.fixture(scope="module")
def results():
    return paper.example_results()


def cells_beyond_rounding(ours, printed):
    return {tuple(int(i) for i in idx) for idx in np.argwhere(np.abs(ours - printed) > HALF)}


def test_key_quaternions_reproduce(results):
    np.testing.assert_allclose(results["keys"], paper.PRINTED_KEYS, atol=HALF, rtol=0)


def test_printed_keys_are_off_unit_norm_by_rounding():
    # Why normalize=True exists: the printed Q1 has norm 1.00023, Q3 0.99962.
    assert abs(np.linalg.norm(paper.PRINTED_KEYS[2]) - 1) > 3e-4
    with pytest.raises(ValueError, match=r"keys\[0\] has norm 1\.00023"):
        qp.interpolate(paper.PRINTED_KEYS, 0.5)
    q = qp.interpolate(paper.PRINTED_KEYS, 0.5, normalize=True)
    np.testing.assert_allclose(q, qp.interpolate(paper_key_poses(), 0.5), atol=1e-3)


def test_auxiliary_s1_s3_reproduce(results):
    np.testing.assert_allclose(
        results["controls"][[0, 2]], paper.PRINTED_CONTROLS[[0, 2]], atol=HALF, rtol=0
    )


def test_printed_s2_does_not_follow_from_eq9(results):
    # Finding: eq. (9) gives S2 = (0.7252, -0.1104, -0.0178, 0.6794); the paper prints
    # (0.724, -0.108, -0.008, 0.681). The y component is off by 0.0098, 20 times the rounding.
    d = np.abs(results["controls"][1] - paper.PRINTED_CONTROLS[1])
    assert d[2] > 0.009
    assert d.max() == d[2]


def test_no_simple_slip_reproduces_the_printed_s2():
    rows = paper.s2_variants()
    names = [r[0] for r in rows]
    assert "eq. (9) as printed" in names and len(rows) == 14
    assert min(d for _, _, d in rows) > 0.009  # none within 3-decimal rounding
    close = [s for _, s, d in rows if d < 0.011]
    assert all(-0.0185 < s[2] < -0.017 for s in close)  # y stays near -0.018, not -0.008
    eq9 = dict((n, s) for n, s, _ in rows)["eq. (9) as printed"]
    np.testing.assert_allclose(eq9, qp.squad_controls(paper_key_poses())[1], atol=1e-15)


def test_printed_s2_breaks_squad_c1_continuity(paper_keys):
    # The evidence that the printed S2 is wrong, not our eq. (9): SQUAD's defining property is
    # a continuous angular velocity at the knots. Eq. (9)'s S2 has it; the printed S2 does not.
    printed = qp.normalize(paper.PRINTED_CONTROLS)
    jump = {}
    for name, controls in (("eq9", None), ("printed", printed)):
        r = qp.angular_velocity(paper_keys, 1.0, "squad", side="right", controls=controls)
        left = qp.angular_velocity(paper_keys, 1.0, "squad", side="left", controls=controls)
        jump[name] = np.linalg.norm(r - left) / np.linalg.norm(left)
    assert jump["eq9"] < 1e-13
    assert jump["printed"] > 0.2  # a 21% jump of angular velocity at K


def test_table1_quaternions_reproduce(results):
    np.testing.assert_allclose(results["table1_q"], paper.PRINTED_TABLE1_Q, atol=HALF, rtol=0)


def test_table1_hopf_reproduces_except_three_named_cells(results):
    # (segment, row, component), rows at t = 0, 0.1, 0.2, 0.5, 0.8, 1:
    #   (0, 4, 0): X at t = 0.8 printed 0.147, ours 0.1487: a misprint (see next test);
    #   (1, 3, 1): Y at t = 0.5 printed 0.587, ours 0.58646 (4e-5 beyond rounding);
    #   (1, 4, 0): X at t = 0.8 printed 0.077, ours 0.07649 (1e-5 beyond rounding).
    assert cells_beyond_rounding(results["table1_hopf"], paper.PRINTED_TABLE1_HOPF) == {
        (0, 4, 0),
        (1, 3, 1),
        (1, 4, 0),
    }
    d = np.abs(results["table1_hopf"] - paper.PRINTED_TABLE1_HOPF)
    assert d[1, 3, 1] < 0.00055 and d[1, 4, 0] < 0.00052


def test_rounded_keys_do_not_explain_table1():
    # Hypothesis rejected: the paper computed from its rounded keys. That puts 9 cells of
    # Table 1 beyond rounding, against 3 from the exact keys.
    q, p = paper.segment_tables(qp.normalize(paper.PRINTED_KEYS), "slerp")
    n = len(cells_beyond_rounding(q, paper.PRINTED_TABLE1_Q)) + len(
        cells_beyond_rounding(p, paper.PRINTED_TABLE1_HOPF)
    )
    assert n == 9


def test_table1_x_at_t08_is_a_misprint(results):
    # The paper's own printed quaternion at that row gives X = 2 w x = 0.1489, within the
    # propagated rounding (|dX| <= 2 (|w| + |x|) * 0.0005 ~ 0.001) of ours, not 0.147.
    w, x, y, z = paper.PRINTED_TABLE1_Q[0, 4]
    x_from_printed_q = 2 * (w * x + y * z)
    ours = results["table1_hopf"][0, 4, 0]
    assert abs(x_from_printed_q - ours) < 2 * (abs(w) + abs(x)) * 0.0005
    assert abs(x_from_printed_q - 0.147) > 0.0015
    # and Y, Z of the same printed point agree with ours
    np.testing.assert_allclose(
        results["table1_hopf"][0, 4, 1:], paper.PRINTED_TABLE1_HOPF[0, 4, 1:], atol=HALF
    )


def test_table2_endpoints_reproduce(results):
    for key in ("table2_q", "table2_printed_s_q"):
        np.testing.assert_allclose(
            results[key][:, [0, -1]], paper.PRINTED_TABLE2_Q[:, [0, -1]], atol=HALF, rtol=0
        )


def test_table2_interior_follows_the_printed_s2(results):
    # With eq. (9)'s S2 the interior of Table 2 differs by up to 0.0049; recomputed with the
    # printed S2 the printed table is matched far better: the paper's Table 2 was computed
    # from its printed S2, so it inherits that error.
    ours = np.abs(results["table2_q"] - paper.PRINTED_TABLE2_Q).max()
    with_printed_s = np.abs(results["table2_printed_s_q"] - paper.PRINTED_TABLE2_Q).max()
    assert ours > 0.0045
    assert with_printed_s < 0.0025
    assert len(cells_beyond_rounding(results["table2_printed_s_q"], paper.PRINTED_TABLE2_Q)) < len(
        cells_beyond_rounding(results["table2_q"], paper.PRINTED_TABLE2_Q)
    )


def test_table2_row_01_printed_w_is_a_misprint(results):
    # Printed Table 2, segment 1, h = 0.1: (0.934, 0.348, 0, 0.058) has norm 0.9984, off by
    # more than 3-decimal rounding allows (<= 2 * 0.0005 = 0.001 in the norm). Recomputed with
    # the printed S2 (which the table follows), x, y and z reproduce and w is 0.9358, which
    # prints as 0.936: the printed w is a misprint.
    printed = paper.PRINTED_TABLE2_Q[0, 1]
    ours = results["table2_printed_s_q"][0, 1]
    assert abs(np.linalg.norm(printed) - 1) > 0.0015
    np.testing.assert_allclose(np.linalg.norm(ours), 1.0, atol=1e-12)
    np.testing.assert_allclose(ours[1:], printed[1:], atol=HALF)
    assert round(float(ours[0]), 3) == 0.936 and abs(ours[0] - printed[0]) > 0.0015


def test_keys_from_axis_angles_validates_input():
    with pytest.raises(ValueError, match="at least one pose"):
        qp.keys_from_axis_angles([])
    with pytest.raises(ValueError, match=r"poses\[1\]: axis is a zero vector"):
        qp.keys_from_axis_angles([((1, 0, 0), 10), ((0, 0, 0), 10)])
    with pytest.raises(ValueError, match=r"poses\[0\] must be \(axis, angle\)"):
        qp.keys_from_axis_angles([5, ((0, 0, 1), 10)])
    with pytest.raises(ValueError, match=r"poses\[0\]: angle must be one number"):
        qp.keys_from_axis_angles([((1, 0, 0), [1, 2])])
    with pytest.raises(ValueError, match="sequence of \\(axis, angle\\) pairs"):
        qp.keys_from_axis_angles("abc")
    np.testing.assert_array_equal(qp.keys_from_axis_angles(paper.PAPER_POSES), paper_key_poses())


def test_the_least_squares_s2_behind_table2_is_near_the_printed_one():
    # The inverse problem: the unit S2 that best reproduces the printed interior of Table 2.
    fit = paper.fit_s2_to_table2()
    np.testing.assert_allclose(np.linalg.norm(fit.s2), 1.0, atol=1e-12)
    assert fit.cells == 32 and fit.distance_to_printed < 0.002 and fit.distance_to_eq9 > 0.01
    assert abs(fit.s2[2] - paper.PRINTED_CONTROLS[1, 2]) < 0.002  # y: the printed side
    assert abs(fit.s2[2] - qp.squad_controls(paper_key_poses())[1, 2]) > 0.01
    # it is a minimum: perturbing S2 along any tangent direction only increases the misfit
    keys = paper_key_poses()
    rows = [(s, r) for s in (0, 1) for r in (1, 2, 3, 4)]
    printed = np.stack([paper.PRINTED_TABLE2_Q[s, r] for s, r in rows])

    def cost(s2):
        return np.sum((paper._table2_interior(s2, keys, rows) - printed) ** 2)

    best = cost(fit.s2)
    for d in np.eye(3) * 1e-3:
        for sign in (1, -1):
            assert cost(qp.multiply(fit.s2, qp.exp(np.r_[0.0, sign * d]))) > best
    # and it does not explain everything: two cells fit no S2
    assert fit.residual_max > 3 * paper.PRINT_HALF_ULP and fit.cells_within_rounding == 27
    excl = paper.fit_s2_to_table2(exclude=((0, 1),))
    assert excl.cells == 28 and excl.excluded == ((0, 1),)
    with pytest.raises(ValueError, match="leaves no printed row"):
        paper.fit_s2_to_table2(exclude=[(s, r) for s in (0, 1) for r in (1, 2, 3, 4)])


@pytest.mark.parametrize(
    "poses, times, t_values, expected",
    [
        (paper.PAPER_POSES, None, None, True),
        (list(paper.PAPER_POSES), [0, 1, 2], paper.PAPER_T, True),
        (paper_key_poses(), None, None, True),
        (-paper_key_poses(), None, None, True),  # the same poses, other signs
        (paper.PAPER_POSES[:2], None, None, False),
        (paper.PAPER_POSES + paper.PAPER_POSES[:1], None, None, False),
        ([((1, 0, 0), 45), ((0, 0, 1), 60), ((1, 2, 3), 15.1)], None, None, False),
        (paper.PAPER_POSES, [0, 1, 3], None, False),
        (paper.PAPER_POSES, None, [0, 0.5, 1], False),
        ("nonsense", None, None, False),
        (None, None, None, False),
    ],
)
def test_is_paper_example_is_one_guard_for_every_notebook(poses, times, t_values, expected):
    assert paper.is_paper_example(poses, times, t_values) is expected
