"""The reading of eq. (10), operation counts, per-segment sampling and report tables."""

import numpy as np
import pytest
import sympy as sp

import quatplan as qp
from quatplan.app import paper, symbolic
from quatplan.app import tables as report
from quatplan.app.paper import paper_key_poses

# Hopf images of quaternions printed to 3 decimals: the inputs' rounding propagates to at most
# 2 * sum|q_i| * 0.0005 <= 0.0020, plus the output's own 0.0005.
READING_TOL = 0.0025


def test_eq10_has_exactly_one_reading_that_reproduces_table1():
    found = symbolic.eq10_readings(
        paper.PRINTED_TABLE1_Q.reshape(-1, 4), paper.PRINTED_TABLE1_HOPF.reshape(-1, 3), READING_TOL
    )
    assert found == [{"q0": "w", "q1": "x", "q2": "x", "q3": "y", "q4": "z"}]


def test_that_reading_is_quatplans_hopf():
    q = sp.symbols("w x y z", real=True)
    w, x, y, z = q
    printed = symbolic.printed_hopf_map(sp.symbols("q0:5", real=True))
    reading = {
        sp.Symbol("q0", real=True): w,
        sp.Symbol("q1", real=True): x,
        sp.Symbol("q2", real=True): x,
        sp.Symbol("q3", real=True): y,
        sp.Symbol("q4", real=True): z,
    }
    read = [sp.expand(e.subs(reading)) for e in printed]
    assert all(sp.expand(a - b) == 0 for a, b in zip(read, symbolic.hopf_map(q), strict=True))


def test_operation_counts():
    assert symbolic.operation_counts(symbolic.hopf_map()) == {"mul": 10, "add": 5, "total": 15}
    eq13 = symbolic.operation_counts(symbolic.printed_construction_curve(expand=False))
    assert eq13 == {"mul": 28, "add": 20, "total": 48}
    # unshared counting can only cost more
    assert symbolic.operation_counts(symbolic.hopf_map(), shared=False)["total"] >= 15


def test_printed_construction_curve_unexpanded_equals_the_derivation():
    # The four-bracket form that operation_counts counts is the derivation of eq. (12), not
    # only its own expansion; and the comparison can fail: one flipped sign is caught.
    a = symbolic.quaternion_symbols("a")
    b = symbolic.quaternion_symbols("b")
    c = sp.symbols("c1:4", real=True)
    printed = symbolic.printed_construction_curve(a, b, c, expand=False)
    derived = symbolic.construction_curve_expansion(a, b, c)
    assert all(sp.expand(x - y) == 0 for x, y in zip(printed, derived, strict=True))
    wrong = (printed[0], printed[1].subs(c[1], -c[1]), printed[2], printed[3])
    assert not all(sp.expand(x - y) == 0 for x, y in zip(wrong, derived, strict=True))


def test_angular_velocity_segments_one_sided_ends(paper_keys):
    segs = qp.angular_velocity_segments(paper_keys, 11, "slerp")
    assert len(segs) == 2 and segs[0][0].shape == (11,) and segs[0][1].shape == (11, 3)
    np.testing.assert_allclose(
        segs[0][1][-1], qp.angular_velocity(paper_keys, 1.0, "slerp", side="left")
    )
    np.testing.assert_allclose(
        segs[1][1][0], qp.angular_velocity(paper_keys, 1.0, "slerp", side="right")
    )
    np.testing.assert_allclose(segs[1][0], np.linspace(1, 2, 11))
    with pytest.raises(ValueError, match="per_segment to be >= 2"):
        qp.angular_velocity_segments(paper_keys, 1)


def test_format_vectors_flags_beyond_rounding():
    text = str(
        report.format_vectors(
            "T", ["A", "B"], [[1, 0, 0, 0], [0.5, 0, 0, 0]], [[1.0004, 0, 0, 0], [0.501, 0, 0, 0]]
        )
    )
    lines = text.splitlines()
    assert lines[2].split()[0] == "A" and not lines[2].endswith("*")
    assert lines[3].split()[0] == "B" and lines[3].endswith("0.00100 *")
    assert lines[4] == "  within the print's rounding: max|d| <= 0.0005; * beyond it"


@pytest.mark.parametrize(
    "diff, text",
    [
        (0.00054, "0.00054"),
        (0.000513, "0.00051"),
        (0.0005004, "0.0005004"),
        (0.0004996, "0.0004996"),
        (0.0005, "0.00050"),
        (0.0017, "0.00170"),
    ],
)
def test_diff_text_shows_its_side_of_the_threshold(diff, text):
    assert report.diff_text(diff) == text
    shown = float(report.diff_text(diff))
    assert (shown > report.PRINT_HALF_ULP) == (diff > report.BEYOND) or shown == 0.0005


def test_segment_tables_are_narrow_and_flag_what_is_beyond_rounding(paper_keys):
    r = paper.example_results()
    table = report.format_segment_table(
        "Table 1",
        r["table1_q"],
        r["table1_hopf"],
        paper.PAPER_T,
        paper.PRINTED_TABLE1_Q,
        paper.PRINTED_TABLE1_HOPF,
    )
    text = str(table)
    assert max(len(line) for line in text.splitlines()) <= 90
    flagged = [line for line in text.splitlines() if line.endswith(" *")]
    # the three Hopf cells of notebook 03: (segment 1, t 0.8), (2, 0.5), (2, 0.8)
    assert [line.split()[:2] for line in flagged] == [["1", "0.80"], ["2", "0.50"], ["2", "0.80"]]
    assert [line.split()[-2] for line in flagged] == ["0.00170", "0.00054", "0.00051"]
    page = table._repr_html_()
    assert page.count("<tr>") == 2 + 12 and page.count(" *</b></td>") == 3
    assert "<b>0.1487</b><br><small>0.147</small>" in page  # the cell itself in bold


def test_format_segment_table_without_printed_values(paper_keys):
    q, p = paper.segment_tables(paper_keys, "squad", [0.0, 0.5])
    table = report.format_segment_table("T", q, p, [0.0, 0.5])
    text = str(table)
    assert "paper" not in text and text.count("\n  1    0.") == 4
    assert "max|d|" not in table._repr_html_()


def test_compare_methods_and_its_table(paper_keys):
    from quatplan.metrics import compare_methods

    results = compare_methods(paper_keys, ["slerp", "squad"], per_segment=51)
    assert list(results) == ["slerp", "squad"]
    rep, met = results["slerp"]
    assert not rep.c1 and met.max_velocity_jump == pytest.approx(2.0376, abs=1e-4)
    lines = report.format_method_comparison(results).splitlines()
    assert len(lines) == 6 and lines[0].split()[:3] == ["method", "C1", "C2"]
    assert "rad/u" in lines[1] and "rad/u^3" in lines[1]  # the units row
    assert lines[2].split()[:3] == ["slerp", "no", "no"]
    assert lines[3].split()[:3] == ["squad", "yes", "no"]
    assert lines[2].split()[-1] == "-"  # no hold
    assert f"{met.path_length:7.4f}".strip() in lines[2]
    # slerp's angular velocity jumps at the knot: its acceleration is an impulse there, not the
    # 0 it is inside segments (issue 15); squad's peak is a number
    assert lines[2].split()[9] == "impulse" and lines[3].split()[9] != "impulse"
    assert lines[4].startswith("impulse: the angular velocity jumps at a knot")


def test_sample_rates_and_figure(paper_keys):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from quatplan.app import plotting
    from quatplan.metrics import sample_rates

    rates = sample_rates(paper_keys, ["slerp", "spline"], per_segment=11, times=[0, 1, 3])
    assert set(rates) == {"omega", "alpha"} and set(rates["alpha"]) == {"slerp", "spline"}
    u, a = rates["alpha"]["slerp"][1]
    np.testing.assert_allclose(u, np.linspace(1, 3, 11))
    np.testing.assert_allclose(a, 0, atol=1e-9)  # SLERP: no acceleration
    fig = plotting.speed_acceleration_figure(rates, "t", knots=[1.0], unit="t")
    assert [ax.get_xlabel() for ax in fig.axes] == ["t (s)", "t (s)"]
    assert "rad/s" in fig.axes[0].get_ylabel()
    plt.close(fig)
    with pytest.raises(ValueError, match="unit to be 'u' or 't'"):
        plotting.speed_acceleration_figure(rates, "t", unit="s")


# ---- build_curves: a method that refuses valid keys is named, the others compared ----------


def test_build_curves_keeps_the_methods_that_build_and_names_the_rest():
    keys = qp.from_axis_angle([0.0, 0.0, 1.0], np.radians([0.0, 120.0, 240.0, 360.0]))
    curves, refused = qp.build_curves(keys, list(qp.METHODS))  # a full turn: through -1
    assert list(refused) == ["log_bspline"] and "-1" in refused["log_bspline"]
    assert list(curves) == [m for m in qp.METHODS if m != "log_bspline"]
    assert all(c.method == m for m, c in curves.items())
    # the survivors are what compare_methods then compares
    assert set(qp.compare_methods(keys, list(curves), 16)) == set(curves)


def test_build_curves_passes_options_to_one_method():
    curves, refused = qp.build_curves(
        paper_key_poses(), ["c2", "slerp"], method_options={"c2": {"ends": "natural"}}
    )
    assert refused == {} and curves["c2"].ends == "natural"
    with pytest.raises(ValueError, match="not compared: squad"):
        qp.build_curves(paper_key_poses(), ["c2"], method_options={"squad": {}})


def test_build_curves_refuses_what_no_method_could_take():
    with pytest.raises(ValueError, match="method to be one of"):
        qp.build_curves(paper_key_poses(), ["slerp", "bezier"])
    with pytest.raises(ValueError, match="norm 2"):
        qp.build_curves([[1.0, 0, 0, 0], [0, 2.0, 0, 0]], ["slerp", "c2"])
    with pytest.raises(ValueError, match="list of method names"):
        qp.build_curves(paper_key_poses(), "slerp")
    with pytest.raises(ValueError, match="at least one"):
        qp.build_curves(paper_key_poses(), [])


@pytest.mark.slow
def test_timing_table_shows_every_magnitude_in_its_column():
    from dataclasses import replace

    from quatplan.app.tables import cell
    from quatplan.metrics import compare_timings
    from quatplan.timing.motion import accuracy_text

    assert cell(3.1372, 9, 3) == "    3.137" and cell(0.0, 7, 3) == "  0.000"
    assert cell(1.9e-5, 9, 3).strip() == "1.9e-05"  # not 0.000
    assert cell(123.277, 7, 4).strip() == "123"  # 123.2770 would not fit in 7
    x = compare_timings(paper_key_poses(), ["c2"], 1.0, 2.0)["c2"]
    rows = {
        "small": replace(x, duration=1.9e-5, lower_bound=1.7e-9, uniform_duration=2.7e-9),
        "large": replace(
            x,
            duration=7064.3,
            uniform_duration=14130.0,
            path_length=70.63,
            peak_speed=2.4e5,
            peak_acceleration=1e11,
        ),
    }
    lines = report.format_timings(rows).splitlines()
    within = accuracy_text(x.accuracy)
    assert lines[2].split() == [
        "small",
        "1.9e-05",
        *within.split(),
        "1.7e-09",
        "2.7e-09*",
        "2.1924",
        "1.0000",
        "2.0000",
        "none",
    ]
    assert lines[3].split() == [
        "large",
        "7064.3000",
        *within.split(),
        "2.192",
        "1.41e+04*",
        "70.6300",
        "2.4e+05",
        "1e+11",
        "none",
    ]
    assert len(lines[0]) <= 82 and all(len(line) <= 82 for line in lines[:4])


def test_fastest_ranks_only_beyond_the_accuracies():
    from types import SimpleNamespace as T

    from quatplan.app.tables import fastest

    assert fastest({}) == (None, [])
    rows = {
        "a": T(duration=10.0, accuracy=1e-4),
        "b": T(duration=10.0015, accuracy=1e-4),
        "c": T(duration=10.003, accuracy=1e-4),
    }
    assert fastest(rows) == ("a", ["b"])  # 0.0015 <= 0.002; 0.003 > 0.002
    rows["c"] = T(duration=10.003, accuracy=float("nan"))
    assert fastest(rows) == ("a", ["b", "c"])  # an unknown accuracy ties


def test_format_rows_groups_columns_and_flags_beyond_rounding():
    from quatplan.app import c2paper

    printed = c2paper.PRINTED_TABLE5[:, 2:]
    ours = printed.copy()
    ours[2, 9] += 0.0008  # one quaternion cell beyond
    table = report.format_rows(
        "T5",
        ["SN", "u"],
        [["1", "0"], ["2", "0.2"], ["3", "0.5"], ["4", "0.8"], ["5", "1"]],
        c2paper.ROW_GROUPS,
        ours,
        printed,
    )
    text = str(table)
    assert max(len(line) for line in text.splitlines()) <= 90
    assert [b.splitlines()[0] for b in text.split("\n\n")] == [
        "T5: point",
        "T5: angle",
        "T5: axis",
        "T5: quaternion",
    ]
    flagged = [line for line in text.splitlines() if line.endswith(" *")]
    assert len(flagged) == 1 and flagged[0].split()[:2] == ["3", "0.5"]
    assert table._repr_html_().count(" *</b></td>") == 1
    assert "paper" not in str(
        report.format_rows("T", ["SN"], [["1"]], (("p", "x y"),), [[1.0, 2.0]])
    )
    with pytest.raises(ValueError, match="11 columns"):
        report.format_rows("T", ["SN"], [["1"]], c2paper.ROW_GROUPS, [[1.0, 2.0]])
    with pytest.raises(ValueError, match="shape of ours"):
        report.format_rows("T", ["SN"], [["1"]], (("p", "x y"),), [[1.0, 2.0]], [[1.0]])
    with pytest.raises(ValueError, match="rows of labels"):
        report.format_rows("T", ["SN"], [], (("p", "x y"),), [[1.0, 2.0]])
