"""python -m quatplan check POSES.csv: clear errors with line numbers, exit 2, no half-writes."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from support import ROOT

import quatplan as qp
from quatplan.app import cli, examples
from quatplan.poses_io import read_poses

EXAMPLE = ROOT / "examples" / "weld-seam.csv"


def write(tmp_path, text):
    p = tmp_path / "poses.csv"
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.slow
def test_example_csv_runs_and_writes_a_page(tmp_path, capsys):
    out = tmp_path / "seam.html"
    assert cli.main(["check", str(EXAMPLE), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    for m in ("slerp", "squad", "squad_timed", "spline"):
        assert f"Knot smoothness of {m} " in text
    page = out.read_text(encoding="utf-8")
    assert "quatplan-check" in page and "Plotly.newPlot" in page
    assert 'src="http' not in page


def test_method_choice_and_default_out(tmp_path, capsys):
    p = write(tmp_path, "axis_x,axis_y,axis_z,angle_deg\n1,0,0,45\n0,0,1,60\n1,2,3,15\n")
    assert cli.main(["check", str(p), "--method", "squad"]) == 0
    text = capsys.readouterr().out
    assert "Knot smoothness of squad " in text and "slerp" not in text
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.check.html", "poses.csv"]


def test_quaternion_columns_and_normalize(tmp_path):
    p = write(tmp_path, "w,x,y,z\n0.924,0.383,0,0\n0.866,0,0,0.5\n")
    poses = read_poses(p, normalize=True)
    assert poses.format == "quaternion" and poses.times is None and poses.keys.shape == (2, 4)


BAD = [
    (
        "w,x,y\n1,0,0\n0,1,0\n",
        "line 1: the header w,x,y fits no pose format. Closest: quaternion (missing column(s) z)",
    ),
    ("axis_x,axis_y,angle_deg\n1,0,45\n", "Closest: axis-angle (missing column(s) axis_z)"),
    ("w,x,y,z\n1,0,0,0\n1,abc,0,0\n", "line 3: column x: 'abc' is not a number"),
    ("w,x,y,z\n1,0,0,0\n\n1,0,,0\n", "line 4: column y is empty"),
    ("w,x,y,z\n1,0,0,0\n1,0,nan,0\n", "line 3: column y: 'nan' is not a finite number"),
    ("axis_x,axis_y,axis_z,angle_deg\n1,0,0,10\n0,0,0,20\n", "line 3: zero rotation axis"),
    ("w,x,y,z\n0,0,0,0\n1,0,0,0\n", "line 2: zero quaternion"),
    ("w,x,y,z\n1,0,0,0\n", "at least 2 key poses are needed, got 1"),
    ("w,x,y,z\n0.924,0.383,0,0\n1,0,0,0\n", "line 2: quaternion norm 1.000232, not 1"),
    (
        "axis_x,axis_y,axis_z,angle_deg,time\n1,0,0,10,0\n0,1,0,20,2\n0,0,1,30,2\n",
        "line 4: time 2 is not greater than 2 on line 3",
    ),
    ("", "the file is empty"),
    # issue 8: the refusals of the new reader, through the command
    ("rx,ry,rz\n0,0,0\n1,0,0\n", "line 1: the header rx,ry,rz fits 2 formats"),
    (
        "axis_x,axis_y,axis_z,angle_deg\n1,0,0,45\n0,0,1,45,5\n",
        "line 3: 5 cells, but the header (line 1) has 4; a decimal comma",
    ),
    ("w,x,y,z\n1,0,0,0\n0,1,0\n", "line 3: 3 cells, but the header (line 1) has 4"),
    ("w,x,y,z\n1,0,0,0\n1,0,1e999,0\n", "line 3: column y: '1e999' is not a finite number"),
    ("w,x,y,z\n1,0,0,0\n1,0," + "1" * 140_000 + ",0\n", "line 3: the line has 140,006 characters"),
    ("w,x,y,z\n1,0,0,0\n1,0," + "1" * 70 + ",0\n", "line 3: column y: the cell has 70 characters"),
    ("w,x,y,z\n1,0,0,0\n1e200,0,0,0\n", "line 3: quaternion norm 1e+200, not 1"),
    ("a,b,c,time\n0,0,0,1\n0,0,1,0\n", "line 3: time 0 is not greater than 1 on line 2"),
    ("w,x,y,z\n", "line 1: only a header, no key poses"),
    (
        "w,x,y,z\n1,0,0,0\n0,1,\uff10,0\n",
        "line 3: column y: '\uff10' is not a number (it has the character '\uff10', U+FF10)",
    ),
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_input_exit_2_with_line_and_no_output(tmp_path, capsys, text, message):
    p = write(tmp_path, text)
    out = tmp_path / "out.html"
    out.write_text("previous page", encoding="utf-8")
    assert cli.main(["check", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"quatplan check: error: {p}") and message in err
    assert out.read_text(encoding="utf-8") == "previous page"  # untouched
    assert sorted(x.name for x in tmp_path.iterdir()) == ["out.html", "poses.csv"]


@pytest.mark.parametrize(
    "data",
    [
        b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)) * 4,  # binary
        "w,x,y,z\n1,0,0,0\n0,\u20131,0,0\n".encode("cp1252"),  # cp1252 en dash
        b"\xef\xbb\xbfw,x,y,z\n1,0,0,0\n\xff,0,0,0\n",  # bad UTF-8 after BOM
    ],
)
def test_undecodable_or_bad_bytes_exit_2(tmp_path, capsys, data):
    p = tmp_path / "poses.csv"
    p.write_bytes(data)
    assert cli.main(["check", str(p)]) == 2
    assert capsys.readouterr().err.startswith(f"quatplan check: error: {p}")
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv"]


@pytest.mark.slow
def test_format_option(tmp_path, capsys):
    p = write(tmp_path, "x,y,z,rx,ry,rz\n0,0,0,0,0,0\n0,0,0,0,0,90\n0,0,0,0,90,90\n")
    assert cli.main(["check", str(p), "--method", "slerp"]) == 2
    err = capsys.readouterr().err
    assert "fits 2 formats" in err and "--format rotvec or --format staubli" in err
    assert cli.main(["check", str(p), "--method", "slerp", "--format", "staubli"]) == 0
    assert "3 key poses (staubli) from" in capsys.readouterr().out
    assert cli.main(["check", str(p), "--format", "kuka"]) == 2
    assert "format kuka needs the column(s) a,b,c; missing a, b, c" in capsys.readouterr().err
    r = subprocess.run(
        [sys.executable, "-m", "quatplan", "check", str(p), "--format", "euler"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "invalid choice: 'euler'" in r.stderr


@pytest.mark.slow
def test_every_example_format_file_runs(tmp_path, capsys):
    for f in sorted((ROOT / "examples" / "formats").glob("*.csv")):
        extra = ["--format", f.stem] if f.stem in ("rotvec", "staubli") else []
        out = tmp_path / f"{f.stem}.html"
        assert cli.main(["check", str(f), "--method", "squad", "--out", str(out)] + extra) == 0
        assert f"3 key poses ({f.stem})" in capsys.readouterr().out and out.exists()


def test_out_equal_to_the_input_is_refused(tmp_path, capsys, monkeypatch):
    text = "w,x,y,z\n1,0,0,0\n0,1,0,0\n"
    p = write(tmp_path, text)
    monkeypatch.chdir(tmp_path)
    link = tmp_path / "link.csv"
    link.symlink_to(p)
    hard = tmp_path / "hard.csv"
    os.link(p, hard)
    for out in (
        str(p),
        "./poses.csv",
        "poses.csv",
        f"{tmp_path}/./poses.csv",
        str(link),
        str(hard),
        "../" + tmp_path.name + "/poses.csv",
    ):
        assert cli.main(["check", "poses.csv", "--out", out]) == 2, out
        err = capsys.readouterr().err
        assert f"--out {out}: it is the input file poses.csv; pass another file name" in err
        assert p.read_text(encoding="utf-8") == text
    assert sorted(x.name for x in tmp_path.iterdir()) == ["hard.csv", "link.csv", "poses.csv"]


def test_input_named_like_a_page_is_never_overwritten(tmp_path, capsys):
    text = "w,x,y,z\n1,0,0,0\n0.6,0.8,0,0\n"
    p = tmp_path / "poses.html"
    p.write_text(text, encoding="utf-8")
    assert cli.main(["check", str(p), "--method", "slerp"]) == 0
    assert p.read_text(encoding="utf-8") == text
    assert (tmp_path / "poses.check.html").read_text(encoding="utf-8").startswith("<!DOCTYPE")
    assert cli.default_check_output("a/b.check.html").name == "b.check.check.html"
    assert cli.default_check_output("poses").name == "poses.check.html"


@pytest.mark.slow
def test_missing_file_and_subprocess_exit_status(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "quatplan", "check", str(tmp_path / "nope.csv")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "cannot read" in r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "quatplan", "check", str(EXAMPLE), "--method", "cubic"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "invalid choice: 'cubic'" in r.stderr


# ---- issue 8 item 5, issue 9 item 4: what the check finds, limits, samples, refusals ---------

HELD = (
    "axis_x,axis_y,axis_z,angle_deg\n1,0,0,45\n1,0,0.1,46\n1,0.2,0.3,50\n0.6,0.6,0.5,60\n"
    "0.6,0.6,0.5,60\n0.2,1,0.3,50\n0,1,0.1,46\n0,1,0,45\n"
)


def run(capsys, *argv):
    """cli.main's exit status, stdout and stderr."""
    status = cli.main(["check", *map(str, argv)])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.mark.slow
def test_text_has_knot_tables_metrics_and_warnings(tmp_path, capsys):
    p = write(tmp_path, HELD)
    status, out, err = run(capsys, p, "--out", tmp_path / "held.html")
    assert status == 0 and err == ""
    assert "Knot smoothness of slerp (rtol 1e-06; w in rad/u" in out
    assert (
        "Path metrics (201 samples per segment; the shortest path through the keys, "
        "SLERP's, is 1.7437 rad):" in out
    )
    assert "method        C1  C2        |w| ends" in out  # format_method_comparison
    warnings = out.split("\nWarnings:\n", 1)[1]
    assert (
        "- slerp: kinks (angular velocity jumps) at 6 knot(s): 1, 2, 3, 4, 5, 6; the "
        "largest, 0.5641 rad/u at knot 4 (line 6)." in warnings
    )
    assert (
        "- squad: the hold on segment 3 (keys 3 and 4, lines 5 and 6, u 3 to 4) moves: the "
        "curve leaves the held pose by up to 2.38 deg" in warnings
    )
    assert "- c2:" not in warnings
    page = (tmp_path / "held.html").read_text(encoding="utf-8")
    assert "the hold on segment 3 (keys 3 and 4, lines 5 and 6, u 3 to 4) moves" in page
    assert 'class="qp-warnings"' in page and "<script src=" not in page


@pytest.mark.slow
def test_limits_time_every_method(tmp_path, capsys):
    status, out, _ = run(
        capsys,
        EXAMPLE,
        "--method",
        "c2",
        "--out",
        tmp_path / "p.html",
        "--omega-max",
        "1",
        "--alpha-max",
        "2",
    )
    assert status == 0
    assert "timing c2 within |w| <= 1 rad/s, |a| <= 2 rad/s^2 ..." in out
    assert "Time-optimal rest-to-rest motion within |w| <= 1 rad/s and |a| <= 2 rad/s^2" in out
    assert "method        duration   within  >= L/W  uniform" in out  # format_timings
    assert "Each duration is within the time-optimal motion's accuracy" in out
    page = (tmp_path / "p.html").read_text(encoding="utf-8")
    assert 'id="timing"' in page and "Time-optimal motion" in page


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--omega-max", "1"], "--omega-max and --alpha-max go together"),
        (["--alpha-max", "1"], "--omega-max and --alpha-max go together"),
        (["--samples", "s.csv"], "--samples FILE.csv and --rate HZ go together"),
        (["--rate", "100"], "--samples FILE.csv and --rate HZ go together"),
        (
            ["--samples", "s.csv", "--rate", "100"],
            "--samples writes one trajectory: pick one --method (slerp, squad",
        ),
    ],
)
def test_options_that_go_together(tmp_path, capsys, argv, message):
    status, out, err = run(capsys, EXAMPLE, "--out", tmp_path / "p.html", *argv)
    assert status == 2 and out == "" and err.startswith("quatplan check: error: ")
    assert message in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "option", ["--omega-max", "--alpha-max", "--rate", "--seconds-per-segment"]
)
@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "fast"])
def test_non_positive_values_are_refused(tmp_path, capsys, option, value):
    with pytest.raises(SystemExit) as exc:
        cli.main(["check", str(EXAMPLE), "--out", str(tmp_path / "p.html"), option, value])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {option}: expected a" in err and repr(value) in err
    assert list(tmp_path.iterdir()) == []


def test_samples_with_key_times(tmp_path, capsys):
    s = tmp_path / "seam-samples.csv"
    status, out, _ = run(
        capsys,
        EXAMPLE,
        "--method",
        "c2",
        "--out",
        tmp_path / "p.html",
        "--samples",
        s,
        "--rate",
        "50",
        "--samples-format",
        "rates",
    )
    assert status == 0
    assert (
        f"wrote {s}: 361 samples of c2 at 50 Hz from the key times: t_s,w,x,y,z,wx_rad_s,"
        "wy_rad_s,wz_rad_s,ax_rad_s2,ay_rad_s2,az_rad_s2 (world frame)" in out
    )
    lines = s.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "t_s,w,x,y,z,wx_rad_s,wy_rad_s,wz_rad_s,ax_rad_s2,ay_rad_s2,az_rad_s2"
    data = np.loadtxt(lines[1:], delimiter=",")
    assert data.shape == (361, 11) and data[0, 0] == 0 and data[-1, 0] == 7.2
    keys = read_poses(EXAMPLE)
    curve = qp.Curve(keys.keys, "c2", keys.times)
    np.testing.assert_allclose(data[:, 1:5], curve(data[:, 0]), atol=1e-11)
    np.testing.assert_allclose(data[:, 5:8], curve(data[:, 0], 1), atol=1e-11)


def test_samples_keep_clock_times_to_the_last_bit(tmp_path, capsys):
    # key times as clock readings (Unix seconds): samples 4 ms apart must stay distinct
    p = write(
        tmp_path,
        "axis_x,axis_y,axis_z,angle_deg,time\n1,0,0,0,1718000000.0\n"
        "1,0,0,30,1718000001.0\n0,1,0,30,1718000002.5\n",
    )
    s = tmp_path / "s.csv"
    status, out, _ = run(
        capsys,
        p,
        "--method",
        "c2",
        "--out",
        tmp_path / "p.html",
        "--samples",
        s,
        "--rate",
        "250",
        "--samples-format",
        "rates",
    )
    assert status == 0 and "at times 1718000000 to 1718000002.5" in out
    t = np.loadtxt(s.read_text(encoding="utf-8").splitlines()[1:], delimiter=",")[:, 0]
    assert t.size == 626 and t[0] == 1718000000.0 and t[-1] == 1718000002.5
    # 4 ms apart to the resolution of a double at 1.7e9 s (2.4e-7 s)
    np.testing.assert_allclose(np.diff(t), 0.004, rtol=0, atol=np.spacing(t[-1]))


@pytest.mark.slow
def test_samples_time_optimal_and_seconds_per_segment(tmp_path, capsys):
    p = write(tmp_path, "axis_x,axis_y,axis_z,angle_deg\n1,0,0,45\n0,0,1,60\n1,2,3,15\n")
    s = tmp_path / "s.csv"
    status, out, err = run(capsys, p, "--method", "squad", "--samples", s, "--rate", "100")
    assert (
        status == 2
        and "has no key times, and u (one unit per segment) is not time: "
        "pass --omega-max and --alpha-max"
        in err
    )
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv"]
    status, out, _ = run(
        capsys,
        p,
        "--method",
        "squad",
        "--samples",
        s,
        "--rate",
        "100",
        "--seconds-per-segment",
        "2",
        "--samples-format",
        "rates",
    )
    assert status == 0 and "3 key poses (axis-angle) from" in out and ", 2 s per segment" in out
    assert "samples of squad at 100 Hz from keys 2 s apart (--seconds-per-segment)" in out
    data = np.loadtxt(s.read_text().splitlines()[1:], delimiter=",")
    assert data[-1, 0] == 4.0 and data.shape[0] == 401
    keys = read_poses(p).keys
    u = data[:, 0] / 2
    np.testing.assert_allclose(data[:, 1:5], qp.interpolate(keys, u, "squad"), atol=1e-11)
    np.testing.assert_allclose(data[:, 5:8], qp.angular_velocity(keys, u, "squad") / 2, atol=1e-10)
    status, out, _ = run(
        capsys,
        p,
        "--method",
        "squad",
        "--samples",
        s,
        "--rate",
        "100",
        "--omega-max",
        "1",
        "--alpha-max",
        "2",
        "--samples-format",
        "rates",
    )
    assert status == 0 and "from the time-optimal motion (" in out
    data = np.loadtxt(s.read_text().splitlines()[1:], delimiter=",")
    w = np.linalg.norm(data[:, 5:8], axis=1)
    assert w[0] < 1e-9 and w[-1] < 1e-9 and 0.99 < w.max() < 1.001


def test_seconds_per_segment_refused_with_a_time_column(tmp_path, capsys):
    status, _, err = run(
        capsys, EXAMPLE, "--out", tmp_path / "p.html", "--seconds-per-segment", "1"
    )
    assert (
        status == 2
        and "has a time column: --seconds-per-segment is for files without key times" in err
    )
    assert list(tmp_path.iterdir()) == []


def test_outputs_that_are_refused(tmp_path, capsys, monkeypatch):
    text = "w,x,y,z,time\n1,0,0,0,0\n0.6,0.8,0,0,1\n"
    p = write(tmp_path, text)
    folder = tmp_path / "folder"
    folder.mkdir()
    page = tmp_path / "p.html"
    for argv, message in (
        (["--out", folder], f"--out {folder}: it is an existing directory"),
        (
            ["--out", page, "--method", "slerp", "--samples", folder, "--rate", "10"],
            f"--samples {folder}: it is an existing directory",
        ),
        (
            ["--out", page, "--method", "slerp", "--samples", p, "--rate", "10"],
            f"--samples {p}: it is the input file {p}",
        ),
        (
            ["--out", page, "--method", "slerp", "--samples", page, "--rate", "10"],
            f"--samples {page}: it is the page {page}",
        ),
        (
            ["--out", tmp_path / "nowhere" / "p.html"],
            f"--out {tmp_path / 'nowhere' / 'p.html'}: its folder {tmp_path / 'nowhere'} "
            "does not exist",
        ),
        (
            [
                "--out",
                page,
                "--method",
                "slerp",
                "--samples",
                tmp_path / "nowhere" / "s.csv",
                "--rate",
                "10",
            ],
            f"--samples {tmp_path / 'nowhere' / 's.csv'}: its folder",
        ),
    ):
        status, _, err = run(capsys, p, *argv)
        assert status == 2 and message in err, err
    assert p.read_text(encoding="utf-8") == text
    assert sorted(x.name for x in tmp_path.iterdir()) == ["folder", "poses.csv"]
    assert list(folder.iterdir()) == []


def unwritable(tmp_path):
    """Output paths no one can write, root included (the tests run as root): (path, reason)."""
    a_file = tmp_path / "a-file.txt"
    a_file.write_text("keep me")
    return [
        (Path("/sys/x.html"), "cannot create a file in /sys: "),
        (Path("/proc/x"), "cannot create a file in /proc: "),
        (a_file / "x.html", f"{a_file} is a file, not a folder"),
        (tmp_path, "it is an existing directory; pass a file name"),
    ]


def refuse_any_reading(monkeypatch):
    """Make reading the poses fail the test: an output refused at once is refused before it."""
    import quatplan.poses_io as pio

    def never(*args, **kwargs):
        raise AssertionError("the poses were read before the output was checked")

    monkeypatch.setattr(pio, "read_poses", never)


def test_an_unwritable_output_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    """Issue 15: --out /sys/x.html analysed for 107 s before refusing; --samples /sys/s.csv
    exited 2 after the page was written. Now both are tried first: exit 2, one line naming
    the option, the path and why, nothing read or written."""
    p = write(tmp_path, "w,x,y,z,time\n1,0,0,0,0\n0.6,0.8,0,0,1\n")
    page = tmp_path / "p.html"
    refuse_any_reading(monkeypatch)
    bad_paths = unwritable(tmp_path)
    before = sorted(tmp_path.iterdir())
    for bad, reason in bad_paths:
        for option, argv in (
            ("--out", ["--out", bad]),
            ("--samples", ["--out", page, "--method", "slerp", "--samples", bad, "--rate", "10"]),
        ):
            status, out, err = run(capsys, p, *argv)
            assert status == 2 and out == "", (bad, err)
            assert err.startswith(f"quatplan check: error: {option} {bad}: {reason}"), err
            assert err.count("\n") == 1 and err.endswith("\n"), err
            assert "Traceback" not in err and sorted(tmp_path.iterdir()) == before
    assert (tmp_path / "a-file.txt").read_text() == "keep me"


def test_the_default_page_is_checked_too(tmp_path, capsys, monkeypatch):
    p = write(tmp_path, "w,x,y,z\n1,0,0,0\n0.6,0.8,0,0\n")
    (tmp_path / "poses.check.html").mkdir()  # where the default page would go
    refuse_any_reading(monkeypatch)
    status, _, err = run(capsys, p)
    assert status == 2 and err == (
        "quatplan check: error: the page (the default of --out) "
        f"{tmp_path / 'poses.check.html'}: it is an existing "
        "directory; pass a file name\n"
    )


def test_poses_above_the_bound_are_refused_at_their_line(tmp_path, capsys, monkeypatch):
    """Issue 15: the reader allowed 1,000,000 poses (about 12 GB for all methods). The bound
    is --max-poses (default MAX_CHECK_POSES), the pose after it refused at its line, before
    any analysis; the message states the bound and the option."""
    from quatplan.app.check_page import MAX_CHECK_POSES

    n = MAX_CHECK_POSES + 1
    p = write(tmp_path, "w,x,y,z\n" + "1,0,0,0\n0,1,0,0\n" * ((n + 1) // 2))
    import quatplan.app.check_page as cp

    def never(*args, **kwargs):
        raise AssertionError("analysed above the bound")

    monkeypatch.setattr(cp, "analyse_poses", never)
    status, out, err = run(capsys, p, "--out", tmp_path / "p.html")
    assert status == 2 and out == ""
    assert err == (
        f"quatplan check: error: {p} line {n + 1}: more than {MAX_CHECK_POSES:,} "
        f"poses, the bound of --max-poses (default {MAX_CHECK_POSES:,}, about 25 MB "
        "of memory per 1,000 poses); not read; pass --max-poses N to read more\n"
    )
    small = tmp_path / "six.csv"
    small.write_text("w,x,y,z\n" + "1,0,0,0\n0,1,0,0\n" * 3)
    status, _, err = run(capsys, small, "--max-poses", "5", "--out", tmp_path / "p.html")
    assert status == 2 and f"{small} line 7: more than 5 poses, the bound of --max-poses" in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv", "six.csv"]
    monkeypatch.undo()
    status, out, err = run(
        capsys, small, "--max-poses", "6", "--method", "slerp", "--out", tmp_path / "p.html"
    )
    assert status == 0 and out.startswith("6 key poses"), err
    for bad in ("1", "0", "x"):
        with pytest.raises(SystemExit):
            cli.main(["check", str(small), "--max-poses", bad])
        assert "--max-poses" in capsys.readouterr().err


def test_samples_above_the_bound_are_refused_before_any_work(tmp_path, capsys, monkeypatch):
    """With key times the rows are counted before the analysis; with limits (the duration is
    the timing's) before anything is written. The message states the bound and the option."""
    import quatplan.app.check_page as cp

    p = write(tmp_path, "w,x,y,z,time\n1,0,0,0,0\n0.6,0.8,0,0,10\n")
    real = cp.analyse_poses

    def never(*args, **kwargs):
        raise AssertionError("analysed above the bound")

    monkeypatch.setattr(cp, "analyse_poses", never)
    samples = ["--method", "slerp", "--samples", tmp_path / "s.csv", "--rate", "100"]
    status, out, err = run(
        capsys, p, "--out", tmp_path / "p.html", *samples, "--max-samples", "1000"
    )
    assert (
        status == 2
        and out == ""
        and err
        == (
            "quatplan check: error: --samples: 1,001 rows at 100 Hz over 10 s, more than 1,000, "
            "the bound of --max-samples (about 170 bytes a row on disk); lower --rate or pass "
            "--max-samples N\n"
        )
    )
    status, _, err = run(capsys, p, "--out", tmp_path / "p.html", *samples, "--rate", "2e5")
    assert (
        status == 2
        and (
            f"2,000,001 rows at 200000 Hz over 10 s, more than "
            f"{cp.MAX_SAMPLE_ROWS:,}, the bound of --max-samples"
        )
        in err
    )
    monkeypatch.setattr(cp, "analyse_poses", real)
    status, _, err = run(
        capsys,
        p,
        "--out",
        tmp_path / "p.html",
        *samples,
        "--max-samples",
        "100",
        "--omega-max",
        "1",
        "--alpha-max",
        "1",
    )
    assert status == 2 and "more than 100, the bound of --max-samples" in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv"]
    status, _, err = run(capsys, p, "--out", tmp_path / "p.html", *samples, "--max-samples", "1001")
    assert status == 0, err
    assert len((tmp_path / "s.csv").read_text().splitlines()) == 1 + 1001


def test_times_are_named_by_their_file_lines(tmp_path, capsys, monkeypatch):
    """Issue 15: keys 1e-13 s apart were "times[1] - times[0] = 1e-13 ..." (0-based indices,
    no file line, though the README promises it). A comment and a blank line put the poses on
    lines 3, 5 and 6; the refusal comes before any analysis, also for report --poses."""
    import quatplan.app.check_page as cp

    monkeypatch.setattr(cp, "analyse_poses", lambda *a, **k: pytest.fail("analysed"))
    p = write(
        tmp_path, "# times in s\nw,x,y,z,time\n1,0,0,0,5\n\n0,1,0,0,5.0000000000001\n1,0,0,0,6\n"
    )
    status, _, err = run(capsys, p, "--out", tmp_path / "p.html")
    assert status == 2 and err == (
        f"quatplan check: error: {p} line 5: time 5.0000000000001 is "
        f"{float('5.0000000000001') - 5:g} after 5 on line 3, less than 1e-12 of the whole span "
        "1: the two keys are numerically at the same time\n"
    )
    code = cli.main(["report", "--poses", str(p), "--out", str(tmp_path / "r")])
    assert code == 2 and f"{p} line 5: time 5.0000000000001 is " in capsys.readouterr().err
    p = write(tmp_path, "w,x,y,z,time\n1,0,0,0,0\n0,1,0,0,1e300\n")
    status, _, err = run(capsys, p, "--out", tmp_path / "p.html")
    assert (
        status == 2
        and f"{p} lines 2 to 3: times span 1e+300 (from 0 to 1e+300) is outside [1e-50, 1e+50]"
        in err
    )
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv"]


@pytest.mark.parametrize(
    "option, value, unit", [("--omega-max", "1e13", "rad/s"), ("--alpha-max", "1e-13", "rad/s^2")]
)
def test_limits_out_of_range_name_the_option(tmp_path, capsys, monkeypatch, option, value, unit):
    """Issue 15: --omega-max 1e13 named the file and the parameter omega_max; it is the
    option's value, refused before the file is read."""
    p = write(tmp_path, "w,x,y,z\n1,0,0,0\n0,1,0,0\n")
    refuse_any_reading(monkeypatch)
    other = {"--omega-max": "--alpha-max", "--alpha-max": "--omega-max"}[option]
    status, _, err = run(capsys, p, option, value, other, "1", "--out", tmp_path / "p.html")
    assert status == 2 and err.startswith(
        f"quatplan check: error: {option} {float(value):g} is outside 1e-12 to 1e+12 ({unit}): "
    )
    assert "omega_max" not in err and str(p) not in err and err.count("\n") == 1


@pytest.mark.slow
def test_library_errors_exit_2_with_the_message(tmp_path, capsys, monkeypatch):
    p = write(tmp_path, "w,x,y,z,time\n1,0,0,0,0\n0,1,0,0,1e300\n")
    status, _, err = run(capsys, p, "--out", tmp_path / "p.html")
    assert status == 2 and "times span 1e+300 (from 0 to 1e+300) is outside" in err
    same = write(tmp_path, "w,x,y,z\n1,0,0,0\n1,0,0,0\n1,0,0,0\n")
    status, _, err = run(
        capsys, same, "--out", tmp_path / "p.html", "--omega-max", "1", "--alpha-max", "1"
    )
    assert (
        status == 2
        and "no method's path can be timed within the limits: curve does not turn" in err
    )
    # a method refused for these keys: a warning with --method all, exit 2 alone
    import quatplan._squad as sq

    def undefined(keys):
        raise ValueError(
            "SQUAD is undefined on segment 0 (keys[0] -> keys[1]): its two "
            "controls are opposite quaternions"
        )

    monkeypatch.setattr(sq, "_squad_controls", undefined)
    status, out, err = run(capsys, EXAMPLE, "--out", tmp_path / "p.html", "--method", "squad")
    assert (
        status == 2
        and "no method can be used for these keys: SQUAD is undefined on segment 0" in err
    )
    status, out, err = run(capsys, EXAMPLE, "--out", tmp_path / "p.html")
    assert status == 0 and "- squad: refused for these keys: SQUAD is undefined" in out
    assert sorted(x.name for x in tmp_path.iterdir()) == ["p.html", "poses.csv"]


@pytest.mark.slow
def test_spline_refused_is_a_warning(tmp_path, capsys, monkeypatch):
    import quatplan._spline as sp

    monkeypatch.setattr(sp, "SPLINE_MAX_ITER", 1)  # an unconverged solve, on purpose
    p = write(
        tmp_path,
        "axis_x,axis_y,axis_z,angle_deg,time\n"
        + "".join(
            f"{a},{t}\n"
            for a, t in zip(
                (
                    "1,0,0,45",
                    "1,0,0.1,46",
                    "1,0.2,0.3,50",
                    "0.6,0.6,0.5,60",
                    "0.2,1,0.3,50",
                    "0,1,0.1,46",
                    "0,1,0,45",
                ),
                (0, 0.01, 2, 2.01, 7, 7.05, 30),
                strict=True,
            )
        ),
    )
    status, out, _ = run(capsys, p, "--out", tmp_path / "p.html")
    assert status == 0
    assert "- spline: refused for these keys: times: scipy's RotationSpline did not converge" in out
    assert "spline: refused for these keys: times:" in out.split("Path metrics")[0]
    page = (tmp_path / "p.html").read_text(encoding="utf-8")
    assert "refused for these keys: times: scipy&#x27;s RotationSpline did not converge" in page


def many_poses(path, n, seed=8):
    """n key poses of a random walk with key times, written as a quaternion CSV."""
    rng = np.random.default_rng(seed)
    axis = np.cumsum(rng.normal(scale=0.3, size=(n - 1, 3)), axis=0) + rng.normal(size=3)
    steps = qp.from_axis_angle(
        axis / np.linalg.norm(axis, axis=1, keepdims=True), 0.05 + 0.02 * rng.random(n - 1)
    )
    q = [np.array([1.0, 0, 0, 0])]
    for s in steps:
        q.append(qp.normalize(qp.multiply(q[-1], s)))
    t = np.cumsum(np.r_[0, 0.5 + rng.random(n - 1)])
    rows = [",".join(f"{v:.12f}" for v in row) + f",{ti:.6f}" for row, ti in zip(q, t, strict=True)]
    path.write_text("w,x,y,z,time\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return path


@pytest.mark.slow
@pytest.mark.parametrize("n, megabytes, page_mb", [(20_000, 1500, 40)])
def test_many_poses_are_bounded(tmp_path, n, megabytes, page_mb):
    """All methods on n poses: peak memory (RSS of a fresh process) and page size. (Its time
    is the benchmark's: ``benchmarks/bench_interpolation.py``, the check row; no wall-clock
    bound here, which load on the machine would break.)"""
    import time

    p = many_poses(tmp_path / "many.csv", n)
    out = tmp_path / "many.html"
    code = (
        "import resource, sys; from quatplan.app import cli; "
        f"rc = cli.main(['check', {str(p)!r}, '--out', {str(out)!r}]); "
        "print('maxrss', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss); sys.exit(rc)"
    )
    start = time.perf_counter()
    r = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    elapsed = time.perf_counter() - start
    assert r.returncode == 0, r.stderr
    rss_mb = int(r.stdout.rsplit("maxrss ", 1)[1]) / 1024
    size_mb = out.stat().st_size / 1e6
    print(f"{n} poses: {elapsed:.1f} s, peak RSS {rss_mb:.0f} MB, page {size_mb:.1f} MB")
    assert rss_mb < megabytes and size_mb < page_mb
    page = out.read_text(encoding="utf-8")
    knots = n - 2
    assert f"{knots:,} interior knots: " in page
    assert page.count(f"<summary>all {knots:,} knots of ") == len(qp.METHODS)
    assert len(r.stdout) < 100_000  # the text stays short too


@pytest.mark.slow
def test_a_closed_pipe_still_writes_the_page(tmp_path):
    # `quatplan check seam.csv | head -1`: the reader leaves after the first line; the command
    # still writes its page and samples, quietly, with status 0 (it was a BrokenPipeError
    # traceback, status 1, and no page)
    page, samples = tmp_path / "p.html", tmp_path / "s.csv"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "quatplan",
            "check",
            str(EXAMPLE),
            "--method",
            "c2",
            "--out",
            str(page),
            "--samples",
            str(samples),
            "--rate",
            "50",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    first = proc.stdout.readline()
    proc.stdout.close()  # as head does
    err = proc.stderr.read()
    assert proc.wait(120) == 0, err
    assert first.startswith(b"7 key poses (axis-angle)") and err == b""
    assert page.stat().st_size > 10_000 and len(samples.read_text().splitlines()) == 362


def test_check_says_which_column_holds_the_times_in_which_unit_and_what_it_did_not_read(
    capsys, tmp_path
):
    path = tmp_path / "ms.csv"
    path.write_text(
        "time (ms),foo,A,B,C\n0,1,0,0,0\n1500,2,90,0,0\n4000,3,90,0,30\n", encoding="utf-8"
    )
    code, out, err = run(
        capsys, path, "--format", "kuka", "--method", "c2", "--out", tmp_path / "ms.html"
    )
    assert code == 0, err
    first = out.splitlines()[0]
    assert "at times 0 to 4 s (column time (ms), read in ms)" in first
    assert "; column(s) foo not read (not in format kuka)" in first
    assert "rad/s" in out and "rad/t" not in out and "rad/u" not in out


def test_hold_tol_sets_which_poses_are_a_hold(capsys, tmp_path):
    # KUKA rows 90,0,0 / 90.0001,0,0: a hold by default (0.001 deg), so c2 stops there; with
    # --hold-tol 0 only exact repeats are holds, and c2's 22.7 deg swing is warned about
    path = tmp_path / "near.csv"
    path.write_text("A,B,C\n0,0,0\n90,0,0\n90.0001,0,0\n0,0,45\n", encoding="utf-8")
    code, out, err = run(capsys, path, "--method", "c2", "--out", tmp_path / "a.html")
    assert code == 0, err
    assert "Verdict: c2 (" in out and "swings" not in out
    code, out, err = run(
        capsys, path, "--method", "c2", "--out", tmp_path / "b.html", "--hold-tol", "0"
    )
    assert code == 0, err
    assert "0.0001 deg apart, the curve swings up to 22.7 deg away from both" in out
    with pytest.raises(SystemExit) as exit_:
        run(capsys, path, "--hold-tol", "-1")
    assert exit_.value.code == 2
    assert "--hold-tol: expected a finite number >= 0, got '-1'" in capsys.readouterr().err


# ---------------------------------------------------------------- the tool path ----------

TOOL_EXAMPLE = ROOT / "examples" / "weld-seam-tool.csv"
TOOL_LIMITS = ["--omega-max", "1", "--alpha-max", "2", "--v-max", "250", "--a-max", "1000"]


def test_the_tool_example_is_the_weld_seam_with_its_positions():
    poses = qp.read_poses(TOOL_EXAMPLE)
    assert poses.format == "kuka" and poses.length_unit == "mm"
    assert examples.is_weld_seam(poses.keys, poses.times)
    assert np.array_equal(poses.positions, examples.WELD_SEAM_POSITIONS)


def test_check_times_the_tool_path_and_writes_its_samples(tmp_path, capsys):
    from quatplan import tool_timing

    out, samples = tmp_path / "seam.html", tmp_path / "samples.csv"
    assert (
        cli.main(
            [
                "check",
                str(TOOL_EXAMPLE),
                "--method",
                "c2",
                "--out",
                str(out),
                *TOOL_LIMITS,
                "--samples",
                str(samples),
                "--rate",
                "200",
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    seam = qp.ToolPath(
        examples.WELD_SEAM_POSITIONS,
        qp.keys_from_axis_angles(examples.WELD_SEAM_POSES),
        "c2",
        examples.WELD_SEAM_TIMES,
    )
    want = tool_timing.time_tool(seam, 1.0, 2.0, 250.0, 1000.0)
    tool_part = text[text.index("The tool path, positions and orientations") :]
    row = next(line for line in tool_part.splitlines() if line.startswith("c2 "))
    duration, alone = float(row.split()[1]), float(row.split()[-6])  # ("< 0.01%": 2 words)
    assert duration == pytest.approx(want.both.duration, abs=1e-4)
    assert alone == pytest.approx(want.orientation.duration, abs=1e-4)
    assert "The tool path, positions and orientations timed together" in text
    page = out.read_text()
    assert 'id="tool"' in page and page.count('class="qp-figure"') >= 2
    # the samples: the tool motion in the file's own format, from the first key to the last,
    # within the linear limits (finite differences of the positions) and read back by check
    back = qp.read_poses(samples)
    assert back.format == "kuka" and back.length_unit == "mm"
    assert back.times[-1] == pytest.approx(want.both.duration, abs=1 / 200)
    assert np.allclose(back.positions[[0, -1]], seam.positions[[0, -1]], atol=1e-8)
    v = np.linalg.norm(np.diff(back.positions, axis=0), axis=1) / np.diff(back.times)
    assert v.max() <= 250.0 * 1.001 and v.max() > 0.99 * 250.0


def test_check_with_positions_and_no_linear_limits_says_they_were_not_timed(tmp_path, capsys):
    assert (
        cli.main(
            [
                "check",
                str(TOOL_EXAMPLE),
                "--method",
                "squad",
                "--out",
                str(tmp_path / "p.html"),
                "--omega-max",
                "1",
                "--alpha-max",
                "2",
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "Positions read (7 keys, mm) and not timed: pass --v-max and --a-max" in text
    assert "The tool path, positions" not in text


@pytest.mark.parametrize(
    "args, message",
    [
        (["--v-max", "250"], "--v-max and --a-max go together"),
        (["--v-max", "250", "--a-max", "1000"], "pass --omega-max and --alpha-max too"),
        (["--omega-max", "1", "--alpha-max", "2", "--v-max", "1e13", "--a-max", "1"], "v_max"),
    ],
)
def test_bad_linear_limits_are_refused(tmp_path, capsys, args, message):
    out = tmp_path / "p.html"
    assert cli.main(["check", str(TOOL_EXAMPLE), "--out", str(out), *args]) != 0
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_linear_limits_need_positions(tmp_path, capsys):
    out = tmp_path / "p.html"
    assert cli.main(["check", str(EXAMPLE), "--out", str(out), *TOOL_LIMITS]) != 0
    assert "has no positions (x, y, z columns)" in capsys.readouterr().err
    assert not out.exists()


def test_the_rates_samples_of_a_tool_motion_hold_its_linear_rates(tmp_path):
    samples = tmp_path / "rates.csv"
    assert (
        cli.main(
            [
                "check",
                str(TOOL_EXAMPLE),
                "--method",
                "squad",
                "--out",
                str(tmp_path / "p.html"),
                *TOOL_LIMITS,
                "--samples",
                str(samples),
                "--rate",
                "500",
                "--samples-format",
                "rates",
            ]
        )
        == 0
    )
    head = samples.read_text().splitlines()[0].split(",")
    assert head[-9:] == [
        "x_mm",
        "y_mm",
        "z_mm",
        "vx_mm_s",
        "vy_mm_s",
        "vz_mm_s",
        "ax_mm_s2",
        "ay_mm_s2",
        "az_mm_s2",
    ]
    data = np.loadtxt(samples, delimiter=",", skiprows=1)
    t, p, v = data[:, 0], data[:, -9:-6], data[:, -6:-3]
    assert np.linalg.norm(v, axis=1).max() == pytest.approx(250.0, rel=1e-3)
    assert np.linalg.norm(data[:, -3:], axis=1).max() <= 1000.0 * 1.001
    # the velocity column is the derivative of the position columns
    mid = 0.5 * (v[1:] + v[:-1])
    assert np.allclose(np.diff(p, axis=0) / np.diff(t)[:, None], mid, atol=0.5)


def test_a_tool_that_only_moves_its_tcp_is_timed(tmp_path, capsys):
    """The orientation held throughout: it alone cannot be timed (it does not turn), the tool
    path can, and the text says which is which."""
    csv = tmp_path / "line.csv"
    csv.write_text("x,y,z,a,b,c\n0,0,0,10,20,30\n300,0,0,10,20,30\n300,400,0,10,20,30\n")
    assert (
        cli.main(
            ["check", str(csv), "--method", "c2", "--out", str(tmp_path / "l.html"), *TOOL_LIMITS]
        )
        == 0
    )
    text = capsys.readouterr().out
    row = next(
        line
        for line in text[text.index("The tool path, positions") :].splitlines()
        if line.startswith("c2 ")
    )
    assert row.split()[-6:-4] == ["-", "-"] and "nan" not in text
    # no faster than its length (at least the 700 mm between the keys) at 250 mm/s
    assert float(row.split()[1]) > 700 / 250


def test_a_stretched_tool_motion_says_so(tmp_path, capsys):
    """squad_timed's tool path through keys 1 ms and 1000 s apart: most of its grid is too short
    to halve in the key times, and its motion is stretched by 27% to keep its limits. The table
    says how far the duration may be above the optimum, and a warning says why."""
    csv = tmp_path / "uneven.csv"
    csv.write_text(
        "time,x,y,z,a,b,c\n0,0,0,0,0,0,0\n0.001,1,0,0,10,0,0\n"
        "1000,300,0,0,40,0,0\n1000.5,300,100,0,40,30,0\n"
    )
    assert (
        cli.main(
            [
                "check",
                str(csv),
                "--method",
                "squad_timed",
                "--out",
                str(tmp_path / "u.html"),
                *TOOL_LIMITS,
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    row = next(
        line
        for line in text[text.index("The tool path, positions") :].splitlines()
        if line.startswith("squad_timed ")
    )
    assert float(row.split()[2].rstrip("%")) > 20
    assert "squad_timed: its tool motion is stretched by 27.1% to keep its limits" in text
