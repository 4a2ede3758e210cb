"""python -m quatplan check --spacing: curves on the file's times, equal ones or times from the
keys' geometry; and the warning when the file's times make a path detour (issue 15)."""

import numpy as np
import pytest

import quatplan as qp
from quatplan.app import cli, examples
from quatplan.app.spacing import spaced_times

# the first five keys of the weld seam, with a 10 ms first interval (issue 15's times)
KEYS = qp.keys_from_axis_angles(examples.WELD_SEAM_POSES)[:5]
BAD_TIMES = [0.0, 0.01, 1.0, 2.0, 3.0]
EXPONENT = {"uniform": 0.0, "chord": 1.0, "centripetal": 0.5}


def write(tmp_path, times=BAD_TIMES, name="poses.csv"):
    p = tmp_path / name
    head = "time,w,x,y,z\n" if times is not None else "w,x,y,z\n"
    rows = [
        ([] if times is None else [repr(float(t))]) + [repr(float(x)) for x in q]
        for t, q in zip(BAD_TIMES if times is None else times, KEYS, strict=True)
    ]
    p.write_text(head + "".join(",".join(r) + "\n" for r in rows), encoding="utf-8")
    return p


def run(capsys, *argv):
    status = cli.main(["check", *map(str, argv)])
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def path_column(text, method):
    """The path length (rad) of ``method``'s row in the printed metrics table."""
    head = next(
        line for line in text.splitlines() if line.startswith("method ") and " path " in line
    )
    row = next(line for line in text.splitlines() if line.split()[:1] == [method])
    names = (
        head.replace("|w| ends", "w0 w1")
        .replace("|a| ends", "a0 a1")
        .replace("peak |w|", "pw")
        .replace("peak |a|", "pa")
        .replace("peak jerk", "pj")
        .replace("|w| jump", "wj")
        .replace("|a| jump", "aj")
        .split()
    )
    return float(row.split()[names.index("path")])


@pytest.mark.parametrize("spacing", ["keys", "uniform", "chord", "centripetal"])
def test_each_spacing_builds_the_curves_on_its_times(tmp_path, capsys, spacing):
    p = write(tmp_path)
    out = tmp_path / "p.html"
    status, text, err = run(capsys, p, "--method", "c2", "--spacing", spacing, "--out", out)
    assert status == 0, err
    if spacing == "keys":
        times = BAD_TIMES
        assert "--spacing" not in text.split("Warnings")[0]
    else:
        times = qp.centripetal_times(KEYS, 3.0, EXPONENT[spacing])
        header = text.splitlines()[0]
        assert f"key times from --spacing {spacing}" in header and "from 0 to 3 s" in header
        assert f"key times from --spacing {spacing})" in text
        page = out.read_text(encoding="utf-8")
        assert f"key times from --spacing {spacing}" in page
        assert f"key times t (s) of --spacing {spacing}" in page
    expected = qp.path_metrics(KEYS, "c2", times=times, per_segment=201).path_length
    assert path_column(text, "c2") == pytest.approx(expected, abs=5e-5)


def test_uniform_is_equal_intervals_and_geometric_spacings_shorten_the_detour(tmp_path, capsys):
    p = write(tmp_path)
    lengths = {}
    for spacing in ("keys", "uniform", "chord", "centripetal"):
        status, text, _ = run(
            capsys, p, "--method", "c2", "--spacing", spacing, "--out", tmp_path / f"{spacing}.html"
        )
        assert status == 0
        lengths[spacing] = path_column(text, "c2")
    slerp = float(qp.rotation_angle(KEYS[:-1], KEYS[1:]).sum())
    even = qp.path_metrics(KEYS, "c2", times=np.arange(5.0), per_segment=201).path_length
    assert lengths["uniform"] == pytest.approx(even, abs=5e-5)
    assert lengths["keys"] > 3 * slerp
    for spacing in ("uniform", "chord", "centripetal"):
        assert lengths[spacing] < 1.1 * slerp, (spacing, lengths)


def test_a_file_without_times():
    # uniform without times stays u; chord and centripetal take 1 s per segment on average
    assert spaced_times(KEYS, None, "uniform") == (None, "")
    assert spaced_times(KEYS, None, "keys") == (None, "")
    times, note = spaced_times(KEYS, None, "centripetal")
    np.testing.assert_allclose(times, qp.centripetal_times(KEYS, 4.0), rtol=0, atol=1e-15)
    assert "1 s per segment on average" in note
    # with times: the same span from the same start
    times, _ = spaced_times(KEYS, np.asarray(BAD_TIMES) + 100.0, "chord")
    assert times[0] == 100.0 and times[-1] == 103.0
    np.testing.assert_allclose(times - 100.0, qp.centripetal_times(KEYS, 3.0, 1.0), atol=1e-12)


def test_no_times_and_centripetal_spacing_runs_in_seconds(tmp_path, capsys):
    p = write(tmp_path, times=None)
    status, text, err = run(
        capsys, p, "--method", "c2", "--spacing", "centripetal", "--out", tmp_path / "p.html"
    )
    assert status == 0, err
    assert "1 s per segment on average" in text.splitlines()[0]
    page = (tmp_path / "p.html").read_text(encoding="utf-8")
    assert "key times t (s) of --spacing centripetal" in page and "rates are in rad/s" in page


@pytest.mark.parametrize("value", ["optimal", "CENTRIPETAL", ""])
def test_a_bad_spacing_is_refused_with_exit_2(tmp_path, capsys, value):
    p = write(tmp_path)
    with pytest.raises(SystemExit) as exc:
        cli.main(["check", str(p), "--out", str(tmp_path / "p.html"), "--spacing", value])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "argument --spacing: invalid choice" in err and "Traceback" not in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["poses.csv"]


def test_detour_warning_names_the_method_the_lengths_and_the_spacing(tmp_path, capsys):
    p = write(tmp_path)
    status, text, _ = run(capsys, p, "--method", "c2", "--out", tmp_path / "p.html")
    assert status == 0
    warning = next(line for line in text.splitlines() if line.startswith("- c2: the path is"))
    slerp = float(qp.rotation_angle(KEYS[:-1], KEYS[1:]).sum())
    bad = qp.path_metrics(KEYS, "c2", times=BAD_TIMES, per_segment=201).path_length
    good = qp.path_metrics(
        KEYS, "c2", times=qp.centripetal_times(KEYS, 3.0), per_segment=201
    ).path_length
    assert f"({bad:.4g} rad against {slerp:.4g} rad" in warning
    assert (
        f"(--spacing centripetal) c2's path is {good:.4g} rad ({good / slerp:.2f} times SLERP's)"
    ) in warning
    assert "time-optimal timing" in warning and "--omega-max" in warning
    page = (tmp_path / "p.html").read_text(encoding="utf-8")
    assert "c2&#x27;s path is" in page or "c2's path is" in page
    # on centripetal times the path is close to SLERP's: no detour, no hint
    status, text, _ = run(
        capsys, p, "--method", "c2", "--spacing", "centripetal", "--out", tmp_path / "q.html"
    )
    assert status == 0 and "detours" not in text and "--spacing centripetal) c2" not in text


def test_no_hint_where_geometric_times_do_not_help(tmp_path, capsys):
    # keys 50 deg apart about z up to 450 deg: the log spline detours where its logarithm wraps,
    # whatever the times (tests/test_check_page.py): the warning then says nothing of spacing
    keys = qp.from_axis_angle([0, 0, 1], np.arange(0.0, 451.0, 50.0), degrees=True)
    p = tmp_path / "wrap.csv"
    p.write_text(
        "w,x,y,z\n" + "".join(",".join(repr(float(x)) for x in q) + "\n" for q in keys),
        encoding="utf-8",
    )
    status, text, _ = run(capsys, p, "--method", "log_bspline", "--out", tmp_path / "p.html")
    assert status == 0
    warning = next(
        line for line in text.splitlines() if line.startswith("- log_bspline: the path is")
    )
    assert "--spacing" not in warning
