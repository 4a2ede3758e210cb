"""``check --angle-unit``, ``--length-unit`` and ``--samples-format`` (issue 18): limits read
in the unit, every angular rate shown in it with the unit beside it, positions named."""

import math
import re

import numpy as np
import pytest
from support import ROOT

from quatplan.app import cli

KEYS = "axis_x,axis_y,axis_z,angle_deg,time\n1,0,0,45,0\n0,0,1,60,1\n1,2,3,15,2.5\n"


def write(tmp_path, text, name="poses.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def run(capsys, *argv):
    status = cli.main(["check", *map(str, argv)])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def timing_rows(text):
    """The rows of the timing table: method -> its cells."""
    block = text.split("(time_optimal):\n", 1)[1].split("\nwithin:", 1)[0].splitlines()[2:]
    # (a within below what it prints, "< 0.01%", is one cell)
    return {row.split()[0]: row.replace("< ", "<").split() for row in block}


def test_limits_in_degrees_give_the_same_durations_and_show_degrees(tmp_path, capsys):
    p = write(tmp_path, KEYS)
    common = ["--method", "c2", "--samples-format", "rates"]
    status, rad, _ = run(
        capsys,
        p,
        *common,
        "--out",
        tmp_path / "rad.html",
        "--omega-max",
        "1",
        "--alpha-max",
        "2",
        "--samples",
        tmp_path / "rad.csv",
        "--rate",
        "20",
    )
    assert status == 0
    status, deg, _ = run(
        capsys,
        p,
        *common,
        "--out",
        tmp_path / "deg.html",
        "--angle-unit",
        "deg",
        "--omega-max",
        "57.29577951308232",
        "--alpha-max",
        "114.59155902616465",
        "--samples",
        tmp_path / "deg.csv",
        "--rate",
        "20",
    )
    assert status == 0
    r, d = timing_rows(rad)["c2"], timing_rows(deg)["c2"]
    assert r[1:6] == d[1:6]  # duration, within, L/W, uniform, path: the same
    assert float(d[6]) == pytest.approx(math.degrees(float(r[6])), rel=1e-3)  # peak |w|
    assert float(d[7]) == pytest.approx(math.degrees(float(r[7])), rel=1e-3)  # peak |a|
    assert "within |w| <= 57.2958 deg/s and |a| <= 114.592 deg/s^2 (time_optimal)" in deg
    assert "timing c2 within |w| <= 57.2958 deg/s, |a| <= 114.592 deg/s^2 ..." in deg
    assert "w in deg/s, a in deg/s^2" in deg and "rad/s" not in deg
    units_line = re.search(r"\n {12}.*deg/s\^3.*\n", deg)
    assert units_line is not None and "rad/s" not in units_line.group()
    page = (tmp_path / "deg.html").read_text(encoding="utf-8")
    assert "peak |&omega;| (deg/s)" in page and "|&omega; jump| (deg/s)" in page
    assert "&le; 57.2958 deg/s and |&alpha;| &le; 114.592 deg/s&sup2;" in page
    assert "(rad/s)" not in page and "rad/s&sup2;" not in page
    # the samples: the same motion, its rates in deg, the header naming the unit
    rad_rows = (tmp_path / "rad.csv").read_text().splitlines()
    deg_rows = (tmp_path / "deg.csv").read_text().splitlines()
    assert deg_rows[0] == ("t_s,w,x,y,z,wx_deg_s,wy_deg_s,wz_deg_s,ax_deg_s2,ay_deg_s2,az_deg_s2")
    a, b = (np.loadtxt(rows[1:], delimiter=",") for rows in (rad_rows, deg_rows))
    np.testing.assert_array_equal(a[:, :5], b[:, :5])
    np.testing.assert_allclose(b[:, 5:], np.degrees(a[:, 5:]), rtol=1e-11, atol=1e-9)


def test_rates_without_limits_are_shown_in_degrees_too(tmp_path, capsys):
    p = write(tmp_path, KEYS)
    status, out, _ = run(
        capsys, p, "--method", "slerp", "--out", tmp_path / "p.html", "--angle-unit", "deg"
    )
    assert status == 0
    # SLERP's velocity jumps at knot 1, the kink warning in deg/s
    jump = re.search(r"the largest, ([0-9.e+-]+) deg/s at knot 1", out)
    assert jump is not None
    status, rad, _ = run(capsys, p, "--method", "slerp", "--out", tmp_path / "q.html")
    in_rad = re.search(r"the largest, ([0-9.e+-]+) rad/s at knot 1", rad)
    assert float(jump.group(1)) == pytest.approx(math.degrees(float(in_rad.group(1))), rel=1e-3)


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["--angle-unit", "deg", "--omega-max", "1e14", "--alpha-max", "1"],
            "--omega-max 1e+14 is outside 5.72958e-11 to 5.72958e+13 (deg/s)",
        ),
        (["--angle-unit", "grad"], "argument --angle-unit: invalid choice: 'grad'"),
        (["--length-unit", "cm"], "argument --length-unit: invalid choice: 'cm'"),
        (["--samples-format", "kuka"], "--samples-format is the format of --samples FILE.csv"),
        (
            [
                "--samples",
                "s.csv",
                "--rate",
                "10",
                "--method",
                "c2",
                "--seconds-per-segment",
                "1",
                "--samples-format",
                "euler",
            ],
            "argument --samples-format: invalid choice: 'euler'",
        ),
    ],
)
def test_bad_unit_options_are_refused_before_anything_is_written(tmp_path, capsys, argv, message):
    p = write(tmp_path, KEYS)
    try:
        status, _, err = run(capsys, p, "--out", tmp_path / "p.html", *argv)
    except SystemExit as exc:  # argparse's refusals
        status, err = exc.code, capsys.readouterr().err
    assert status == 2 and message in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv"]


def test_the_header_names_the_positions_and_their_unit(tmp_path, capsys):
    kuka = ROOT / "examples" / "formats" / "kuka.csv"
    status, out, _ = run(capsys, kuka, "--method", "slerp", "--out", tmp_path / "p.html")
    assert status == 0 and "3 key poses (kuka) from" in out
    assert "; positions x, y, z in mm" in out.splitlines()[0]
    status, out, _ = run(
        capsys, kuka, "--method", "slerp", "--out", tmp_path / "p.html", "--length-unit", "m"
    )
    assert "; positions x, y, z in m" in out.splitlines()[0]
    page = (tmp_path / "p.html").read_text(encoding="utf-8")
    assert "positions x, y, z in m" in page
    partial = write(tmp_path, "a,b,c,x\n0,0,0,1\n0,0,90,2\n", "partial.csv")
    status, out, _ = run(capsys, partial, "--method", "slerp", "--out", tmp_path / "q.html")
    assert status == 0
    assert (
        "; column(s) x read but no position: a position needs x, y and z (y, z missing)"
        in out.splitlines()[0]
    )


def test_report_length_unit_needs_poses(capsys):
    assert cli.main(["report", "--length-unit", "m", "--no-execute"]) == 2
    assert (
        "--format, --normalize and --length-unit describe the file of --poses"
        in capsys.readouterr().err
    )
