"""The printed example of Pu et al. (2020, MPE 2543824): the transcription, checked twice, and the
functions notebook 10 uses to find what the print computed."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import c2paper

KEYS = c2paper.key_poses()


# ---- the transcription ---------------------------------------------------------------------


def test_the_stored_text_parses_to_the_hand_transcription():
    for raw, typed in (
        (c2paper.TABLE4_RAW, c2paper.PRINTED_TABLE4),
        (c2paper.TABLE5_RAW, c2paper.PRINTED_TABLE5),
    ):
        parsed = np.array([c2paper.parse_row(r) for r in raw])
        np.testing.assert_array_equal(parsed, typed)
    knots, labels, ctrl = c2paper.parse_table2()
    np.testing.assert_array_equal(knots, c2paper.PRINTED_KNOTS)
    assert labels == c2paper.PRINTED_CONTROL_LABELS == ("d0", "d1", "d2", "d3", "d5", "d5")
    np.testing.assert_array_equal(ctrl, c2paper.PRINTED_CONTROL_POINTS)
    assert c2paper.PRINTED_TABLE3 is None


def test_parse_row_splits_run_together_cells():
    row = c2paper.parse_row(
        "20.20.2690.697\u22120.1200.7570.3550.921\u22120.1590.9290.1310.340\u22120.059"
    )
    assert row[:5].tolist() == [2.0, 0.2, 0.269, 0.697, -0.120]
    assert c2paper.parse_row("511.571001.5711000.7070.70700").tolist() == [
        5,
        1,
        1.571,
        0,
        0,
        1.571,
        1,
        0,
        0,
        0.707,
        0.707,
        0,
        0,
    ]


@pytest.mark.parametrize(
    "raw, match",
    [
        ("", "SN and u"),
        ("x0.2", "SN and u"),
        ("10.5abc", "Cannot split"),
        ("101.5710", "Expected 11 cells"),
    ],
)
def test_parse_row_refuses_what_is_not_a_row(raw, match):
    with pytest.raises(ValueError, match=match):
        c2paper.parse_row(raw)


def test_every_printed_row_agrees_with_itself():
    # each row's point is its angle times its axis, and its quaternion (cos, sin axis) of the
    # half angle, to the print's rounding
    for table in (c2paper.PRINTED_TABLE4, c2paper.PRINTED_TABLE5):
        checks = c2paper.row_checks(table)
        assert checks.shape == (5, len(c2paper.ROW_CHECKS))
        assert checks.max() <= c2paper.ROW_CHECK_BOUND
    # a row with a wrong quaternion cell is caught
    bad = c2paper.PRINTED_TABLE5.copy()
    bad[2, 10] += 0.01
    assert c2paper.row_checks(bad)[2, 4] > c2paper.ROW_CHECK_BOUND
    with pytest.raises(ValueError, match="13 columns"):
        c2paper.row_checks(bad[:, 1:])


def test_the_reconstructed_table1_is_the_keys_and_the_other_tables_rows():
    t1 = c2paper.TABLE1_RECONSTRUCTED
    # its quaternions are (cos, sin axis) of its angles, to rounding, and the inferred keys
    q = np.column_stack((np.cos(t1["angle"] / 2), np.sin(t1["angle"] / 2)[:, None] * t1["axis"]))
    assert np.abs(q - t1["quaternion"]).max() <= c2paper.ROW_CHECK_BOUND
    assert np.abs(KEYS - t1["quaternion"]).max() <= 0.0005
    # keys 2-4 are the first and last rows of Tables 4 and 5, as printed
    t4, t5 = c2paper.PRINTED_TABLE4, c2paper.PRINTED_TABLE5
    np.testing.assert_array_equal(t1["quaternion"][1:], np.stack((t4[0, 9:], t4[4, 9:], t5[4, 9:])))
    np.testing.assert_array_equal(t4[4, 2:], t5[0, 2:])
    # the logarithm points of the keys are Table 2's P1..P4: angle times axis, not log q
    points = c2paper.logarithm_points(KEYS)
    assert np.abs(points - c2paper.PRINTED_KNOTS).max() <= 0.0005
    np.testing.assert_allclose(points, 2.0 * np.array([qp.log(k)[1:] for k in KEYS]), atol=1e-15)


# ---- the functions that recompute it ---------------------------------------------------------


def test_rows_of_points_is_the_print_layout():
    rows = c2paper.rows_of_points(c2paper.PRINTED_TABLE5[:, 2:5])
    assert rows.shape == (5, 11)
    assert np.abs(rows - c2paper.PRINTED_TABLE5[:, 2:]).max() <= c2paper.ROW_CHECK_BOUND
    np.testing.assert_array_equal(
        c2paper.rows_of_points([0.0, 0.0, 0.0]), [[0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0]]
    )
    with pytest.raises(ValueError, match="3 components"):
        c2paper.rows_of_points([[1.0, 2.0]])


def test_control_points_solve_the_interpolation_rows():
    points = c2paper.logarithm_points(KEYS)
    for ends in ("repeated", "natural"):
        d = c2paper.control_points(points, ends)
        np.testing.assert_allclose((d[:-2] + 4 * d[1:-1] + d[2:]) / 6, points, atol=1e-14)
        # the B-spline passes through the knots at u = 0 and 1 of each segment
        for seg in range(3):
            np.testing.assert_allclose(
                c2paper.bspline_points(d, seg, [0.0, 1.0]), points[seg : seg + 2], atol=1e-14
            )
    rep, nat = (c2paper.control_points(points, e) for e in ("repeated", "natural"))
    np.testing.assert_allclose(rep[0] - rep[1], 0.0, atol=1e-15)
    np.testing.assert_allclose(nat[0] - 2 * nat[1] + nat[2], 0.0, atol=1e-14)
    # the natural condition's second derivative at the ends is zero; the repeated one's is not
    np.testing.assert_allclose(c2paper.bspline_points(nat, 0, [0.0], 2), 0.0, atol=1e-14)
    assert np.linalg.norm(c2paper.bspline_points(rep, 0, [0.0], 2)) > 1.0
    with pytest.raises(ValueError, match="ends"):
        c2paper.control_points(points, "clamped")
    with pytest.raises(ValueError, match="knots"):
        c2paper.control_points(points[:1])
    with pytest.raises(ValueError, match="segment"):
        c2paper.bspline_points(rep, 3, [0.5])
    with pytest.raises(ValueError, match="order"):
        c2paper.bspline_points(rep, 0, [0.5], 3)


def test_bspline_derivatives_are_those_of_its_points():
    d = c2paper.control_points(c2paper.logarithm_points(KEYS))
    u, h = np.linspace(0.1, 0.9, 9), 1e-6
    for order in (1, 2):
        lo = c2paper.bspline_points(d, 1, u - h, order - 1)
        hi = c2paper.bspline_points(d, 1, u + h, order - 1)
        np.testing.assert_allclose(
            c2paper.bspline_points(d, 1, u, order), (hi - lo) / (2 * h), atol=1e-7
        )


def test_the_print_is_the_repeated_end_spline_at_u_minus_the_shift():
    repeated = qp.Curve(KEYS, "log_bspline", ends="repeated")
    natural = qp.Curve(KEYS, "log_bspline")
    diff = c2paper.printed_differences(repeated)
    assert diff.shape == (2, 5, 11)
    assert int(c2paper.within_rounding(diff).sum()) == 108
    assert np.abs(diff).max() < 0.0006  # the other two: 0.00055, 0.00057
    # at the printed u, and with the natural ends, it does not reproduce
    for curve, shift in ((repeated, 0.0), (natural, 0.0), (natural, c2paper.PRINT_SHIFT)):
        assert np.abs(c2paper.printed_differences(curve, shift)).max() > 0.03
    # the key rows (u = 0 and 1) reproduce whatever the shift
    keys_rows = c2paper.printed_differences(repeated, 0.0)[:, [0, 4]]
    assert c2paper.within_rounding(keys_rows).all()


def test_the_shift_scan_peaks_at_the_shift():
    repeated = qp.Curve(KEYS, "log_bspline", ends="repeated")
    shifts = np.array([0.0, 0.019, 0.02, 0.021])
    counts = c2paper.shift_scan(repeated, shifts)
    assert counts.argmax() == 2 and counts[2] == 108 and counts[0] < 50
    fit = c2paper.fit_shift(c2paper.logarithm_points(KEYS))
    assert abs(fit.x[0] - c2paper.PRINT_SHIFT) < 0.0005 and fit.residual_max <= 0.0005
    assert fit.cells == 30


def test_the_printed_points_lie_on_cubics_only_at_the_shifted_u():
    for table in (c2paper.PRINTED_TABLE4, c2paper.PRINTED_TABLE5):
        at_printed = c2paper.cubic_fit_residuals(table, c2paper.PRINTED_U)
        at_shifted = c2paper.cubic_fit_residuals(table, c2paper.segment_parameters())
        assert at_printed > 0.003 > 0.0005 > at_shifted
    # a table that is a cubic in u has no residual
    u = np.linspace(0.0, 1.0, 5)
    cubic = np.zeros((5, 13))
    cubic[:, 2:5] = np.column_stack((u**3, 1 - u, u**2))
    assert c2paper.cubic_fit_residuals(cubic, u) < 1e-14


def test_the_end_condition_that_fits_the_print_is_the_repeated_one():
    points = c2paper.logarithm_points(KEYS)
    fit = c2paper.fit_end_rows(points)
    assert np.abs(fit.x).max() < 0.002  # 0 repeated, 1 natural
    assert fit.residual_max < 0.0006
    unshifted = c2paper.fit_end_rows(points, 0.0)
    assert unshifted.residual_max > 0.02


def test_segment_parameters_and_curvature():
    np.testing.assert_allclose(c2paper.segment_parameters(), [0.0, 0.18, 0.48, 0.78, 1.0])
    np.testing.assert_allclose(c2paper.segment_parameters(0.0), c2paper.PRINTED_U)
    # a circle of radius r has curvature 1 / r; a line 0
    t = np.linspace(0, 1, 5)
    r = 2.0
    dp = np.column_stack((-r * np.sin(t), r * np.cos(t), 0 * t))
    ddp = np.column_stack((-r * np.cos(t), -r * np.sin(t), 0 * t))
    np.testing.assert_allclose(c2paper.curvature(dp, ddp), 1 / r)
    np.testing.assert_allclose(c2paper.curvature([1.0, 0, 0], [2.0, 0, 0]), 0.0)
