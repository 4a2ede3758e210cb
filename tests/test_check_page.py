"""quatplan.app.check_page: the analysis behind ``python -m quatplan check``, its text, page and
sampled trajectory."""

import html
import re
from types import SimpleNamespace

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import check_page as cp
from quatplan.app import counterexamples, examples, html_page
from quatplan.app.check_page import bounds, figures, sample_format
from quatplan.app.check_page.tool import _alone
from quatplan.metrics import compare_timings
from quatplan.timing.motion import accuracy_text

SEAM = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)
SEAM_TIMES = np.array([0.0, 1.0, 1.6, 3.6, 5.6, 6.2, 7.2])
HELD = np.concatenate((SEAM[:4], SEAM[3:]))  # the fourth pose held: keys 3 and 4
FIGURE = 'class="qp-figure"'


def test_analysis_matches_the_library_for_every_method():
    a = cp.analyse_poses(SEAM, times=SEAM_TIMES)
    assert list(a.methods) == list(qp.METHODS) and a.param == "t"
    for m, c in a.methods.items():
        assert c.refused is None
        ref = qp.knot_smoothness(SEAM, m, times=SEAM_TIMES)
        assert c.smoothness.verdict == ref.verdict
        np.testing.assert_allclose(
            [k.omega_jump for k in c.smoothness], [k.omega_jump for k in ref], rtol=0, atol=0
        )
        met = qp.path_metrics(SEAM, m, per_segment=201, times=SEAM_TIMES)
        assert c.metrics == met
    lengths = qp.rotation_angle(SEAM[:-1], SEAM[1:]).sum()
    assert a.slerp_length == pytest.approx(lengths, rel=1e-12)
    assert a.methods["slerp"].metrics.path_length == pytest.approx(a.slerp_length, rel=1e-9)


@pytest.mark.parametrize("times", [None, [0.0, 2.0], [1.7e9, 1.7e9 + 0.001]])
def test_equal_keys_do_not_warn_of_rounding_as_motion(times):
    """Issue 15: two identical poses warned "not at rest: starts at |w| = 1.7e-17 rad/u" (the
    old tolerance was relative to the peak, itself rounding). Rates below 1e-12 of the path's
    scale per span are rounding; a slight real motion still warns."""
    key = qp.from_axis_angle([0.2, 0.5, 0.8], 0.7)  # a pose with rounding in its rates
    a = cp.analyse_poses(np.array([key, key]), list(qp.METHODS), times=times)
    for m, c in a.methods.items():
        assert "not at rest" not in " | ".join(c.warnings), (m, c.warnings)
    moved = np.array([key, qp.multiply(key, qp.from_axis_angle([1, 0, 0], 1e-6))])
    a = cp.analyse_poses(moved, ["slerp"], times=times)
    assert "not at rest" in " | ".join(a.methods["slerp"].warnings)


def test_warnings_kinks_holds_rest_and_line_numbers():
    lines = np.arange(len(HELD)) + 2  # a header on line 1
    a = cp.analyse_poses(HELD, lines=lines)
    w = {m: " | ".join(c.warnings) for m, c in a.methods.items()}
    assert "kinks (angular velocity jumps) at 6 knot(s): 1, 2, 3, 4, 5, 6" in w["slerp"]
    assert "the arm must stop there" in w["slerp"]
    for m, deg in (("squad", 2.38), ("spline", 3.25), ("log_bspline", 3.42)):
        assert (
            f"the hold on segment 3 (keys 3 and 4, lines 5 and 6, u 3 to 4) moves: the "
            f"curve leaves the held pose by up to {deg} deg"
        ) in w[m]
    assert "hold" not in w["slerp"] and w["c2"] == ""  # c2 stops at the hold, starts at rest
    assert (
        "starts at |w| = 0.07901 rad/u and ends at |w| = 0.07901 rad/u: not at rest" in w["squad"]
    )
    assert "not at rest" not in w["c2"]


def test_a_hold_within_export_rounding_is_reported_with_how_far_apart():
    # KUKA A, B, C rows 0,0,0 / 90,0,0 / 90.0001,0,0 / 0,0,45 (issue 15): "Warnings: none"
    # with a 1e-9 rad hold tolerance while squad, spline and log_bspline swing 11-15 deg
    from scipy.spatial.transform import Rotation

    keys = qp.from_scipy(
        Rotation.from_euler(
            "ZYX", [[0, 0, 0], [90, 0, 0], [90.0001, 0, 0], [0, 0, 45]], degrees=True
        )
    )
    a = cp.analyse_poses(keys, lines=np.arange(4) + 2)
    w = {m: " | ".join(c.warnings) for m, c in a.methods.items()}
    for m, deg in (("squad", 11.4), ("squad_timed", 11.4), ("spline", 15.2), ("log_bspline", 13.8)):
        assert (
            f"the hold on segment 1 (keys 1 and 2, lines 3 and 4, u 1 to 2; 0.0001 deg "
            f"apart) moves: the curve leaves the held pose by up to {deg} deg"
        ) in w[m]
    assert "hold" not in w["c2"] and "hold" not in w["slerp"]


@pytest.mark.slow
def test_corners_and_speed_jumps_agree_with_the_timing_stops():
    # with key times SQUAD's speed jumps at the knots but its path turns on smoothly: the
    # timed motion passes them; SLERP's direction jumps: it stops
    a = cp.analyse_poses(SEAM, ["slerp", "squad"], times=SEAM_TIMES, omega_max=1.0, alpha_max=2.0)
    for m in ("slerp", "squad"):
        corners = a.methods[m].smoothness.corners
        assert tuple(k.knot for k in corners) == a.methods[m].timing.stops
    assert [k.knot for k in a.methods["squad"].smoothness.speed_jumps] == [1, 2, 4, 5]
    text = " ".join(a.methods["squad"].warnings)
    assert (
        "the angular speed jumps at 4 knot(s): 1, 2, 4, 5; the largest, 0.4533 rad/s at "
        "knot 2. The direction of the angular velocity is continuous there" in text
    )
    assert "kinks" not in text


def test_a_long_path_is_warned_about():
    # keys 50 deg apart about z up to 450 deg: the log spline detours where the log wraps
    wrap = qp.from_axis_angle([0, 0, 1], np.radians(np.arange(0, 451, 50)))
    a = cp.analyse_poses(wrap, ["slerp", "c2", "log_bspline"])
    text = " ".join(a.methods["log_bspline"].warnings)
    ratio = a.methods["log_bspline"].metrics.path_length / a.slerp_length
    assert ratio > cp.LONG_PATH_RATIO
    assert f"the path is {ratio:.2f} times as long as SLERP's" in text
    assert not any("as long as" in w for m in ("slerp", "c2") for w in a.methods[m].warnings)


def test_a_refused_method_is_kept_with_its_message(monkeypatch):
    import quatplan._spline as sp

    monkeypatch.setattr(sp, "SPLINE_MAX_ITER", 1)  # an unconverged solve, on purpose
    times = [0, 0.01, 2, 2.01, 7, 7.05, 30]
    a = cp.analyse_poses(SEAM, ["slerp", "spline"], times=times)
    c = a.methods["spline"]
    assert c.refused.startswith("times: scipy's RotationSpline did not converge")
    assert c.warnings == [f"refused for these keys: {c.refused}"]
    assert list(a.usable) == ["slerp"]
    text = cp.format_check_text(a)
    assert f"spline: refused for these keys: {c.refused}" in text
    page = cp.build_check_page(a, "t")
    assert "refused: times: scipy&#x27;s RotationSpline did not converge" in page


def test_bad_input_shared_by_every_method_raises():
    with pytest.raises(ValueError, match="times span 1e\\+300"):
        cp.analyse_poses(SEAM[:2], times=[0.0, 1e300])
    with pytest.raises(ValueError, match="omega_max and alpha_max together"):
        cp.analyse_poses(SEAM, omega_max=1.0)
    with pytest.raises(ValueError, match="alpha_max"):
        cp.analyse_poses(SEAM, omega_max=1.0, alpha_max=-2.0)
    with pytest.raises(ValueError, match="'cubic'"):
        cp.analyse_poses(SEAM, ["cubic"])


@pytest.mark.slow
def test_timing_is_compare_timings_with_bounded_samples():
    a = cp.analyse_poses(SEAM, ["slerp", "c2"], omega_max=1.0, alpha_max=2.0)
    ref = compare_timings(SEAM, ["slerp", "c2"], 1.0, 2.0)
    for m in ("slerp", "c2"):
        ours, theirs = a.methods[m].timing, ref[m]
        for name in (
            "duration",
            "path_length",
            "lower_bound",
            "uniform_duration",
            "peak_speed",
            "peak_acceleration",
            "stops",
            "path_at_rest",
        ):
            assert getattr(ours, name) == getattr(theirs, name), (m, name)
        assert ours.accuracy == theirs.accuracy and 0 <= ours.accuracy <= 5e-4  # the promise
    assert a.methods["slerp"].timing.stops == (1, 2, 3, 4, 5)
    text = cp.format_check_text(a)
    assert "Time-optimal rest-to-rest motion within |w| <= 1 rad/s and |a| <= 2 rad/s^2" in text
    assert re.search(r"slerp +4\.\d{4} ", text)
    page = cp.build_check_page(a, "timed")
    assert 'id="timing"' in page and page.count(FIGURE) == 1 + 3 * 2 + 1
    assert f"<strong>{a.methods['c2'].timing.duration:.3f}</strong>" in page


def test_the_timing_note_states_the_worst_accuracy():
    a = cp.analyse_poses(SEAM, ["slerp", "c2"], omega_max=1.0, alpha_max=2.0)
    worst = max(a.methods[m].timing.accuracy for m in ("slerp", "c2"))
    note = cp.timing_grid_note(a)
    assert f"at most {100 * worst:.3g}% here" in note


def test_metric_samples_are_bounded():
    assert cp.metric_samples_per_segment(7) == 201
    assert cp.metric_samples_per_segment(2001) == 30
    assert cp.metric_samples_per_segment(20_000) == 3


def test_short_verdict_and_compact_knot_table(monkeypatch):
    rng = np.random.default_rng(8)
    keys = qp.normalize(np.cumsum(rng.normal(scale=0.05, size=(40, 4)), axis=0) + [1, 0, 0, 0])
    a = cp.analyse_poses(keys, ["slerp", "c2"])
    rep = a.methods["slerp"].smoothness
    assert cp.short_verdict(rep) == (
        "kinks (not C1) at 38 knot(s): 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 and 28 more"
    )
    assert cp.knot_table_text(rep) == repr(rep)  # 38 knots: in full
    monkeypatch.setattr(bounds, "FULL_TABLE_KNOTS", 10)
    monkeypatch.setattr(bounds, "WORST_KNOTS", 5)
    text = cp.knot_table_text(rep)
    lines = text.splitlines()
    assert lines[1] == (
        "38 interior knots: 0 C2, 0 C1 but not C2, 38 kinks (not C1); the 5 with "
        "the largest relative jumps (all of them on the page):"
    )
    rows = lines[3:]
    assert len(rows) == 5
    worst = sorted(sorted(rep, key=lambda k: -k.omega_jump_rel)[:5], key=lambda k: k.knot)
    assert [int(r.split()[0]) for r in rows] == [k.knot for k in worst]
    whole = repr(rep).splitlines()  # the rows are the full table's lines
    assert rows == [whole[1 + k.knot] for k in worst] and lines[2] == whole[1]
    page = cp.knot_table_html(rep)
    assert page.count("<tr") == 6  # header + the 5 worst
    assert '<details class="qp-full"><summary>all 38 knots of slerp</summary>' in page
    full = re.search(r"<pre>(.*?)</pre>", page, re.S).group(1)
    assert len(full.splitlines()) == 2 + 38


def test_the_page_shell_inlines_its_assets_when_standalone():
    """html_page.page(standalone=True): the style (and the extra style) and plotly.js inlined,
    no MathJax, no navigation; links to other pages refused (it has none)."""
    page = html_page.page(
        "t", "<p>body</p>", plotly=True, index=None, standalone=True, extra_css="x{}"
    )
    assert f"<style>\n{html_page.CSS}x{{}}</style>\n{html_page.PLOTLY_CONFIG}\n<script>" in page
    assert page.count(html_page.plotly_js_file().read_text(encoding="utf-8")) == 1
    assert "<link " not in page and "<script src=" not in page and "MathJax = " not in page
    assert "<nav" not in page and "<p>body</p>" in page
    linked = html_page.page("t", "<p>body</p>", index=None)
    assert '<link rel="stylesheet" href="static/quatplan.css">' in linked and "<nav" in linked
    with pytest.raises(ValueError, match="Expected index None on a standalone page"):
        html_page.page("t", "", standalone=True)
    with pytest.raises(ValueError, match="Expected prev None on a standalone page"):
        html_page.page("t", "", prev=("a.html", "a"), index=None, standalone=True)
    with pytest.raises(ValueError, match="extra_css only with standalone"):
        html_page.page("t", "", extra_css="x{}")


@pytest.mark.slow
def test_page_is_standalone_with_every_section():
    a = cp.analyse_poses(HELD, lines=np.arange(len(HELD)) + 2)
    page = cp.build_check_page(a, "quatplan check: held.csv", source="held.csv")
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    assert "<script src=" not in page and "<link " not in page and "static/" not in page
    markup = page.replace(html_page.plotly_js_file().read_text(encoding="utf-8"), "")
    assert len(markup) < len(page) - 4_000_000  # plotly.js was inlined, once
    assert not re.search(r"""(src|href)=["']?https?:""", markup)
    # plotly.js inlined once; one figure for the overview, 3 per method, each with its JSON,
    # drawn by the one script when it comes into view
    assert page.count('<script type="application/json" id="quatplan-check-') == page.count(FIGURE)
    assert markup.count("Plotly.newPlot(") == 1  # the lazy drawing script
    assert page.count(FIGURE) == 1 + 3 * len(qp.METHODS)
    for anchor in ["warnings", "summary", "hopf"] + [f"method-{m}" for m in qp.METHODS]:
        assert f'id="{anchor}"' in page and f'href="#{anchor}"' in page
    assert 'id="timing"' not in page
    assert page.count('<table class="qp-table">') == 1 + len(qp.METHODS)
    assert "the hold on segment 3 (keys 3 and 4, lines 5 and 6, u 3 to 4) moves" in page
    assert "Verdict: kinks (not C1) at 6 knot(s): 1, 2, 3, 4, 5, 6" in page
    assert "first page" not in page and "MathJax" not in page.split("<body")[1]


def test_figure_json_cannot_close_its_script():
    a = cp.analyse_poses(SEAM[:3], ["slerp"])
    page = cp.build_check_page(a, "</script><script>alert(1)</script>")
    import json

    blobs = re.findall(r'<script type="application/json" id="[^"]+">(.*?)</script>', page, re.S)
    assert len(blobs) == page.count(FIGURE) == 4 and not any("<" in b for b in blobs)
    titles = [json.loads(b)["layout"]["title"]["text"] for b in blobs]
    assert titles[0] == "Hopf images: </script><script>alert(1)</script>"


def test_hopf_tangent_angle_undefined_in_the_table():
    # a motion about the body y axis alone: the Hopf image stands still (notebook 06, case a)
    keys = counterexamples.fibre_motion(qp.from_axis_angle([1, 1, 0], 0.7), [0.0, 1.0, 2.5])
    a = cp.analyse_poses(keys, ["squad"])
    html = cp.knot_table_html(a.methods["squad"].smoothness)
    assert "<td>undefined</td>" in html


@pytest.mark.slow
def test_camera_when_the_key_images_balance_out():
    keys = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])  # Hopf images (0,0,1) and (0,0,-1)
    a = cp.analyse_poses(keys)
    page = cp.build_check_page(a, "balance")
    assert page.count(FIGURE) == 1 + 3 * len(qp.METHODS)


def test_drawing_is_decimated_but_keys_are_kept(monkeypatch):
    monkeypatch.setattr(bounds, "DRAW_POINTS", 120)
    monkeypatch.setattr(bounds, "LABELLED_KEYS", 5)
    rng = np.random.default_rng(3)
    keys = qp.normalize(np.cumsum(rng.normal(scale=0.05, size=(60, 4)), axis=0) + [1, 0, 0, 0])
    a = cp.analyse_poses(keys, ["squad"])
    d = a.methods["squad"].drawing
    assert d["hopf"].shape == (120, 3) and d["axes"].shape == (120, 3, 3)
    assert len(d["omega"]) == 1 and d["omega"][0][0].shape == (120,)  # 3 * 59 > 120
    assert d["rates_note"].startswith("decimated: 120 samples evenly in u over 59 segments")
    fig = figures.sphere({"squad": d["hopf"]}, qp.hopf(a.keys), "t")
    markers = fig.data[-1]
    assert markers.mode == "markers" and len(markers.x) == 60  # every key, unlabelled
    keys2 = np.concatenate([keys] * 3)
    fig = figures.sphere({}, qp.hopf(keys2), "t")
    assert len(fig.data[-1].x) == 120  # every k-th


def test_sample_times_are_on_the_rate_grid_and_reach_the_last_key():
    # issue 15: the last row was off the grid (3.1 between 3.0 and 3.25); now the first grid
    # time at or after the end, where the samples hold the end pose
    t = cp.sample_times(0.0, 1.0, 4.0)
    np.testing.assert_array_equal(t, [0, 0.25, 0.5, 0.75, 1.0])
    t = cp.sample_times(2.0, 3.1, 4.0)
    np.testing.assert_array_equal(t, [2, 2.25, 2.5, 2.75, 3.0, 3.25])
    np.testing.assert_array_equal(cp.sample_times(0.1, 0.3, 10.0), [0.1, 0.2, 0.3])
    for start, end, rate in (
        (0.0, 1.0, 4.0),
        (2.0, 3.1, 4.0),
        (0.0, 7.2, 250.0),
        (0.1, 0.30000000000000004, 10.0),
        (1.7e9, 1.7e9 + 3.3, 250.0),
    ):
        t = cp.sample_times(start, end, rate)
        assert cp.sample_row_count(start, end, rate) == t.size
        assert t[0] == start and t[-1] >= end - 1e-9 / rate and t[-2] < end
        assert np.all(np.diff(t) > 0)
        # a clock reading of 1.7e9 s resolves 2.4e-7 s (its last bit): 6e-5 of a 4 ms step
        ulp = np.spacing(end)
        np.testing.assert_allclose(np.diff(t), 1 / rate, rtol=0, atol=1e-12 / rate + ulp)


def test_sample_cells_read_back_to_the_last_bit_in_the_fewest_digits():
    values = np.array([0.04, 0.1 + 0.2, 1 / 3, 1.7e9 + 0.004, 2.5, 1e-300])
    text = sample_format.shortest(values)
    assert list(text[:2]) == ["0.04", "0.30000000000000004"]
    np.testing.assert_array_equal(text.astype(float), values)


def read_samples(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    return lines[0].split(","), np.loadtxt(lines[1:], delimiter=",", ndmin=2)


def test_samples_on_the_key_times(tmp_path):
    a = cp.analyse_poses(SEAM, ["c2"], times=SEAM_TIMES)
    out = tmp_path / "s.csv"
    rows = cp.write_samples(out, a, "c2", 10.0)
    head, data = read_samples(out)
    assert head == list(cp.SAMPLE_COLUMNS) and rows == data.shape[0] == 73
    t = data[:, 0]
    np.testing.assert_allclose(t, np.linspace(0, 7.2, 73), atol=1e-12)
    curve = a.methods["c2"].curve
    np.testing.assert_allclose(data[:, 1:5], curve(t), atol=1e-11)
    np.testing.assert_allclose(data[:, 5:8], curve(t, 1), atol=1e-11)
    np.testing.assert_allclose(data[:, 8:11], curve(t, 2), atol=1e-10)
    assert np.abs(data[[0, -1], 5:]).max() < 1e-11  # c2 from rest to rest
    assert sorted(x.name for x in tmp_path.iterdir()) == ["s.csv"]


def test_samples_hold_the_end_pose_on_the_rate_grid_in_plain_numbers(tmp_path):
    a = cp.analyse_poses(SEAM, ["c2", "slerp"], times=SEAM_TIMES)
    out = tmp_path / "s.csv"
    rows = cp.write_samples(out, a, "c2", 3.0)  # 7.2 s is not on a 1/3 s grid
    text = out.read_text(encoding="utf-8")
    _, data = read_samples(out)
    assert rows == data.shape[0] == 23
    np.testing.assert_allclose(data[:, 0], np.arange(23) / 3.0, rtol=0, atol=1e-15)
    assert data[-1, 0] > SEAM_TIMES[-1]
    np.testing.assert_allclose(
        data[-1, 1:5], SEAM[-1] * np.sign(SEAM[-1] @ data[-1, 1:5]), atol=1e-12
    )  # the end pose, held
    times = [line.split(",", 1)[0] for line in text.splitlines()[1:]]
    assert times[3] == "1" and times[6] == "2" and "0.33333333333333331" in times[1]
    assert all(float(x) == v for x, v in zip(times, data[:, 0], strict=True))
    # the time-optimal motion's rates at rest are -0.0 in places (-0.0 * x): written as 0
    timed = cp.analyse_poses(SEAM, ["slerp"], omega_max=1.0, alpha_max=2.0)
    motion = timed.methods["slerp"].timing.motion
    assert np.signbit(motion(np.array([0.0]), 1)).any()
    cp.write_samples(out, timed, "slerp", 10.0)
    assert ",-0," not in out.read_text(encoding="utf-8").replace("\n", ",")


@pytest.mark.slow
def test_writing_samples_takes_memory_by_the_block_not_by_the_row(tmp_path):
    import tracemalloc

    a = cp.analyse_poses(SEAM, ["slerp"], times=SEAM_TIMES)
    peaks = []
    for rate in (100.0, 10000.0):  # 721 and 72,001 rows, 100 a block
        tracemalloc.start()
        rows = cp.write_samples(tmp_path / "s.csv", a, "slerp", rate, block=100)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert rows == round(7.2 * rate) + 1
    assert peaks[1] < 1.5 * peaks[0], peaks


@pytest.mark.slow
def test_samples_of_the_time_optimal_motion(tmp_path):
    a = cp.analyse_poses(SEAM, ["spline"], omega_max=1.0, alpha_max=2.0)
    timing = a.methods["spline"].timing
    out = tmp_path / "s.csv"
    cp.write_samples(out, a, "spline", 100.0, block=50)  # several blocks
    _, data = read_samples(out)
    t = np.minimum(data[:, 0], timing.duration)  # 12 digits in the file
    assert t[0] == 0 and t[-1] == pytest.approx(timing.duration, abs=1e-11)
    assert np.all(np.diff(t)[:-1] == pytest.approx(0.01, abs=1e-11))
    np.testing.assert_allclose(data[:, 1:5], timing.motion(t), atol=1e-11)
    np.testing.assert_allclose(data[:, 5:8], timing.motion(t, 1), atol=1e-11)
    w = np.linalg.norm(data[:, 5:8], axis=1)
    # rest to rest, within W up to time_optimal's documented 0.1% between grid points
    assert w[0] < 1e-9 and w[-1] < 1e-9 and w.max() <= 1.001
    assert qp.rotation_angle(data[-1, 1:5], SEAM[-1]) < 1e-9  # ends on the last key


def test_samples_need_a_time_base():
    a = cp.analyse_poses(SEAM, ["squad"])
    with pytest.raises(ValueError, match="u \\(one unit per segment\\) is not time"):
        cp.time_base(a, "squad")
    with pytest.raises(ValueError, match="rate"):
        cp.write_samples(
            "never.csv", cp.analyse_poses(SEAM, ["squad"], times=SEAM_TIMES), "squad", 0.0
        )


def test_samples_too_many_rows_refused(monkeypatch, tmp_path):
    monkeypatch.setattr(bounds, "MAX_SAMPLE_ROWS", 100)
    a = cp.analyse_poses(SEAM, ["slerp"], times=SEAM_TIMES)
    with pytest.raises(ValueError, match="721 rows at 100 Hz over 7.2 s: more than 100"):
        cp.write_samples(tmp_path / "s.csv", a, "slerp", 100.0)
    with pytest.raises(ValueError, match="721 rows at 100 Hz over 7.2 s: more than 720"):
        cp.write_samples(tmp_path / "s.csv", a, "slerp", 100.0, max_rows=720)
    assert list(tmp_path.iterdir()) == []
    assert cp.write_samples(tmp_path / "s.csv", a, "slerp", 100.0, max_rows=721) == 721


@pytest.mark.slow
def test_many_stops_are_counted_not_listed():
    rng = np.random.default_rng(5)
    keys = qp.normalize(np.cumsum(rng.normal(scale=0.1, size=(14, 4)), axis=0) + [1, 0, 0, 0])
    a = cp.analyse_poses(keys, ["slerp"], omega_max=1.0, alpha_max=2.0)
    assert a.methods["slerp"].timing.stops == tuple(range(1, 13))
    text = cp.format_check_text(a)
    assert "  1, 2, 3, 4, 5, 6, 7, 8, 9, 10\n" in text
    assert "slerp stops at 12 knots: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10 and 2 more" in text


def test_a_swing_between_keys_that_barely_move_is_warned_by_name_and_size():
    from scipy.spatial.transform import Rotation

    keys = qp.from_scipy(
        Rotation.from_euler("ZYX", [[0, 0, 0], [90, 0, 0], [91, 0, 0], [0, 0, 45]], degrees=True)
    )
    a = cp.analyse_poses(keys, lines=np.arange(4) + 2)
    w = {m: " | ".join(c.warnings) for m, c in a.methods.items()}
    assert "swings" not in w["slerp"]
    assert (
        "c2: " not in w["c2"]
        and "between keys 1 and 2 (lines 3 and 4), 1 deg apart, the "
        "curve swings up to 22.4 deg away from both"
    ) in w["c2"]
    for m, deg in (("squad", "11"), ("spline", "14.8"), ("log_bspline", "13.4")):
        assert f"1 deg apart, the curve swings up to {deg} deg away from both" in w[m]


def test_a_one_line_verdict_names_the_method_to_hand_the_robot_or_why_none():
    from scipy.spatial.transform import Rotation

    a = cp.analyse_poses(SEAM, times=SEAM_TIMES)
    pick, line = cp.recommendation(a)
    assert pick == "c2" and line.startswith(
        "Verdict: c2 (C2 at every knot, at rest at both "
        "ends, no warnings; --omega-max and --alpha-max"
    )
    warned = sum(len(c.warnings) for c in a.methods.values())
    assert f"{warned:,} warning(s) on slerp (" in line
    assert cp.format_check_text(a).splitlines()[0] == line
    swing = qp.from_scipy(
        Rotation.from_euler("ZYX", [[0, 0, 0], [90, 0, 0], [91, 0, 0], [0, 0, 45]], degrees=True)
    )
    pick, line = cp.recommendation(cp.analyse_poses(swing))
    assert pick is None and "no method is C2 without warnings" in line and "c2 (1)" in line


@pytest.mark.slow
def test_the_verdict_with_limits_gives_the_duration_and_its_accuracy():
    a = cp.analyse_poses(SEAM, times=SEAM_TIMES, omega_max=1.0, alpha_max=2.0)
    pick, line = cp.recommendation(a)
    t = a.methods["c2"].timing
    assert pick == "c2"
    assert (
        f", {t.duration:.4g} s within the limits ({accuracy_text(t.accuracy)} from the optimum"
    ) in line
    page = cp.build_check_page(a, "seam")
    assert f'<p class="qp-verdict">{html.escape(line, quote=True)}</p>' in page


def test_positions_that_add_nothing_print_no_negative_zero():
    check = SimpleNamespace(timing=SimpleNamespace(duration=3.0))
    # 1e-5 shorter with positions (within the two accuracies): nothing added, not "-0.0%"
    assert _alone(check, SimpleNamespace(duration=3.0 * (1 - 1e-5))) == ("3.0000", "0.0%")
    assert _alone(check, SimpleNamespace(duration=3.0 * 1.25)) == ("3.0000", "25.0%")
    assert _alone(check, SimpleNamespace(duration=3.0 * 0.99)) == ("3.0000", "-1.0%")
    assert _alone(SimpleNamespace(timing=None), check) == ("-", "-")
