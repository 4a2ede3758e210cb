"""``python -m quatplan report --poses FILE.csv``: the whole report on a reader's poses.

Two real runs (the weld seam with its times, and the paper's poses in KUKA's format without
times), a file that is refused, and a notebook that fails on the poses (on a small project).
"""

import hashlib
import html
import re

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output
from support import ROOT

from quatplan.app import cli
from quatplan.app._files import is_temporary
from quatplan.app.html_report import PosesRun, ReportError, build_report, notebook_paths


def committed_files():
    """Every file of the committed notebooks and figures, by content. Another test worker may
    be writing the same figures meanwhile (nbval runs the notebooks in place), with identical
    bytes: its temporary files in flight are not the report's."""
    return {
        str(p.relative_to(ROOT)): hashlib.sha256(p.read_bytes()).hexdigest()
        for folder in ("notebooks", "figures")
        for p in sorted((ROOT / folder).rglob("*"))
        if p.is_file() and not is_temporary(p)
    }


def plain(page) -> str:
    """A page's text, tags removed, whitespace normalised."""
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", page.read_text("utf-8"))).split())


def run_report(tmp_path_factory, capsys, csv, *extra):
    out = tmp_path_factory.mktemp("poses") / "report"
    before = committed_files()
    code = cli.main(["report", "--poses", str(ROOT / csv), "--out", str(out), *extra])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert committed_files() == before  # write-back never
    return out, captured.out


PAGES = sorted(p.stem for p in notebook_paths(ROOT))
RUN = [
    "03-paper-example",
    "04-sphere-curves",
    "05-angular-velocity",
    "07-interpolators-compared",
    "08-time-aware-keys",
    "09-from-path-to-motion",
]


def check_pages(out, run=RUN):
    """Every page, notebook and the index exist; the run notebooks carry the injected
    parameters, the others are the committed notebooks."""
    assert sorted(p.stem for p in out.glob("*.html")) == sorted(PAGES + ["index"])
    assert sorted(p.stem for p in out.glob("*.ipynb")) == PAGES
    for name in PAGES:
        nb = nbformat.read(out / f"{name}.ipynb", as_version=4)
        injected = [c for c in nb.cells if "injected-parameters" in c.metadata.get("tags", [])]
        if name in run:
            assert len(injected) == 1 and "KEYS = [[" in injected[0].source, name
            assert "This notebook ran on the key poses of" in plain(out / f"{name}.html")
        else:
            assert not injected
            assert nb == nbformat.read(ROOT / "notebooks" / f"{name}.ipynb", as_version=4)
            assert "This notebook ran on" not in plain(out / f"{name}.html")
    assert (out / "static" / "plotly.min.js").is_file()


@pytest.mark.slow  # executes notebooks
def test_report_on_the_weld_seam(tmp_path_factory, capsys):
    out, stdout = run_report(tmp_path_factory, capsys, "examples/weld-seam.csv")
    check_pages(out)
    index = plain(out / "index.html")
    assert "on the poses of weld-seam.csv" in index
    assert (
        "the key poses of weld-seam.csv : 7 poses, read as axis-angle" in index
        and "with key times from 0 to 7.2 s" in index
    )
    assert "They are the weld seam of notebooks 07 to 09." in index
    assert (
        "Notebooks 03, 04, 05, 07, 08 and 09 take key poses: each ran with KEYS and TIMES" in index
    )
    assert "Notebooks 01, 02, 06 and 10 take no poses: shown as committed" in index
    assert (
        "Notebook 11 times the tool path and needs positions (x, y, z columns), which the "
        "file has not: shown as committed" in index
    )
    assert "This table is about the paper's example" in index
    assert 'href="03-paper-example.html#' not in (out / "index.html").read_text("utf-8")
    assert "6 run on the 7 poses of weld-seam.csv" in stdout
    injected = nbformat.read(out / "08-time-aware-keys.ipynb", as_version=4).cells[2].source
    assert "TIMES = [0.0, 1.0, 1.6, 3.6, 5.6, 6.2, 7.2]" in injected
    page_03 = plain(out / "03-paper-example.html")
    assert "comparing with the paper's printed values: False" in page_03


@pytest.mark.slow  # executes notebooks
def test_report_on_the_weld_seam_with_positions(tmp_path_factory, capsys):
    """examples/weld-seam-tool.csv, the seam as a KUKA export with the TCP's positions: notebook
    11 runs on them too (with their length unit) and recognises the seam."""
    out, stdout = run_report(tmp_path_factory, capsys, "examples/weld-seam-tool.csv")
    check_pages(out, RUN + ["11-tool-path"])
    index = plain(out / "index.html")
    assert "Notebooks 03, 04, 05, 07, 08, 09 and 11 take key poses" in index
    assert "needs positions" not in index
    nb = nbformat.read(out / "11-tool-path.ipynb", as_version=4)
    injected = nb.cells[2].source
    assert "POSITIONS = [[0.0, 0.0, 0.0], [200.0, 0.0, 0.0]" in injected
    assert 'LENGTH_UNIT = "mm"' in injected or "LENGTH_UNIT = 'mm'" in injected
    page = plain(out / "11-tool-path.html")
    assert "weld seam: 7 keys with positions in mm" in page
    assert "7 run on the 7 poses of weld-seam-tool.csv" in stdout


@pytest.mark.slow  # executes notebooks
def test_report_on_the_papers_poses_in_kuka_format(tmp_path, capsys):
    """examples/formats/kuka.csv holds the paper's poses as KUKA A, B, C angles (to 10
    digits): notebook 03 recognises them and compares with the printed values. Run on a
    project that holds notebooks 03 and 08 only (the weld-seam test above runs them all, and
    the battery runs every notebook on the paper's keys as a reader would paste them)."""
    import shutil

    root = tmp_path / "project"
    (root / "notebooks").mkdir(parents=True)
    (root / "figures").mkdir()
    for name in ("03-paper-example", "08-time-aware-keys"):
        shutil.copy2(ROOT / "notebooks" / f"{name}.ipynb", root / "notebooks")
    out = tmp_path / "report"
    code = cli.main(
        [
            "report",
            "--root",
            str(root),
            "--poses",
            str(ROOT / "examples" / "formats" / "kuka.csv"),
            "--format",
            "kuka",
            "--out",
            str(out),
        ]
    )
    assert code == 0, capsys.readouterr().err
    index = plain(out / "index.html")
    assert "the key poses of kuka.csv : 3 poses, read as kuka" in index
    assert "without key times" in index and "They are the paper's example" in index
    assert (
        "The file has no times: notebook 08, which takes them, uses one second per segment" in index
    )
    assert "each ran with KEYS injected" in index
    page_03 = plain(out / "03-paper-example.html")
    assert "comparing with the paper's printed values: True" in page_03
    assert "no key times given: one second per segment" in plain(out / "08-time-aware-keys.html")
    for name in ("03-paper-example", "08-time-aware-keys"):  # the project's own: untouched
        assert (root / "notebooks" / f"{name}.ipynb").read_bytes() == (
            ROOT / "notebooks" / f"{name}.ipynb"
        ).read_bytes()


def test_a_bad_file_is_refused_and_nothing_is_written(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("axis_x,axis_y,axis_z,angle_deg\n1,0,0,30\n0,0,0,40\n")
    before = committed_files()
    code = cli.main(["report", "--poses", str(bad), "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert code == 2
    assert "bad.csv line 3" in err and "axis" in err
    assert not (tmp_path / "r").exists()
    assert committed_files() == before
    code = cli.main(
        [
            "report",
            "--poses",
            str(ROOT / "examples" / "weld-seam.csv"),
            "--no-execute",
            "--out",
            str(tmp_path / "r"),
        ]
    )
    assert code == 2 and "--no-execute" in capsys.readouterr().err
    code = cli.main(["report", "--format", "kuka", "--out", str(tmp_path / "r")])
    assert code == 2 and "--poses" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_an_output_folder_that_is_not_a_report_is_refused(tmp_path, capsys):
    """The report replaces its folder as a whole: never the project, the folder of the poses
    file, or a folder with other things in it."""
    poses = tmp_path / "mine" / "seam.csv"
    poses.parent.mkdir()
    poses.write_text((ROOT / "examples" / "weld-seam.csv").read_text())
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("keep me")
    for out in (ROOT, ROOT.parent, poses.parent, tmp_path / "other", poses):
        code = cli.main(["report", "--poses", str(poses), "--out", str(out)])
        assert code == 2 and "pass another --out" in capsys.readouterr().err, out
    assert (tmp_path / "other" / "notes.txt").read_text() == "keep me" and poses.is_file()


def test_an_unwritable_output_folder_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    """Issue 15: ``report --poses F --out /sys/rep`` ran every notebook, then died with a
    PermissionError traceback (FileNotFoundError for /proc). Now the folder is tried first (a
    folder created and removed where it would go; root too cannot do that in /sys or /proc):
    exit 2, one line naming --out, the path and why; nothing read, run or written."""
    import quatplan.app.html_report as hr
    import quatplan.poses_io as pio

    def never(*args, **kwargs):
        raise AssertionError("work was done before the output was checked")

    monkeypatch.setattr(pio, "read_poses", never)
    monkeypatch.setattr(hr, "build_report", never)
    poses = tmp_path / "seam.csv"
    poses.write_text((ROOT / "examples" / "weld-seam.csv").read_text())
    a_file = tmp_path / "a-file.txt"
    a_file.write_text("keep me")
    before = sorted(tmp_path.iterdir())
    for out, reason in (
        ("/sys/rep", "cannot create a folder in /sys: "),
        ("/sys/a/b/rep", "cannot create a folder in /sys: "),
        ("/proc/rep", "cannot create a folder in /proc: "),
        (str(a_file / "rep"), f"{a_file} is a file, not a folder"),
    ):
        for argv in (["--poses", str(poses)], []):
            code = cli.main(["report", *argv, "--out", out])
            err = capsys.readouterr().err
            assert code == 2 and err.startswith(f"quatplan report: error: --out {out}: {reason}")
            assert err.count("\n") == 1 and "Traceback" not in err, err
    assert sorted(tmp_path.iterdir()) == before and a_file.read_text() == "keep me"


def test_poses_above_the_bound_are_refused(tmp_path, capsys):
    from quatplan.app.check_page import MAX_CHECK_POSES

    poses = tmp_path / "six.csv"
    poses.write_text("w,x,y,z\n" + "1,0,0,0\n0,1,0,0\n" * 3)
    code = cli.main(
        ["report", "--poses", str(poses), "--max-poses", "5", "--out", str(tmp_path / "r")]
    )
    err = capsys.readouterr().err
    assert code == 2 and err == (
        f"quatplan report: error: {poses} line 7: more than 5 poses, "
        f"the bound of --max-poses (default {MAX_CHECK_POSES:,}, "
        "about 25 MB of memory per 1,000 poses); not read; pass "
        "--max-poses N to read more\n"
    )
    assert not (tmp_path / "r").exists()


def test_default_folder():
    assert cli.default_report_output(ROOT) == ROOT / "build" / "report"
    assert (
        cli.default_report_output(ROOT, "examples/weld-seam.csv")
        == ROOT / "build" / "report-weld-seam"
    )


def _project(tmp_path):
    """Two notebooks: one without poses, one whose third cell fails on four keys."""
    root = tmp_path / "project"
    (root / "notebooks").mkdir(parents=True)
    (root / "figures").mkdir()
    done = new_code_cell("1 + 1", execution_count=1)  # committed with its output
    done.outputs = [new_output("execute_result", {"text/plain": "2"}, execution_count=1)]
    plain_nb = new_notebook(cells=[new_markdown_cell("# 01 no poses"), done])
    takes = new_notebook(
        cells=[
            new_markdown_cell("# 02 takes poses\n\n## A section"),
            new_code_cell("POSES = None\nKEYS = None"),
            new_code_cell("n = len(KEYS)"),
            new_code_cell("assert n == 3, f'{n} keys'"),
        ]
    )
    takes.cells[1].metadata["tags"] = ["parameters"]
    for name, nb in (("01-plain", plain_nb), ("02-takes", takes)):
        nb.metadata["kernelspec"] = {
            "name": "python3",
            "display_name": "Python 3",
            "language": "python",
        }
        nbformat.write(nb, root / "notebooks" / f"{name}.ipynb")
    return root


@pytest.mark.slow  # executes notebooks
def test_a_failing_notebook_is_named_with_its_own_cell_number(tmp_path, capsys):
    import numpy as np

    root = _project(tmp_path)
    out = tmp_path / "r"
    snapshot = {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    four = PosesRun("four.csv", np.tile([1.0, 0.0, 0.0, 0.0], (4, 1)))
    with pytest.raises(ReportError) as exc:
        build_report(root, out, write_back=False, progress=lambda line: None, poses=four)
    # cell 3 of the committed notebook (the injected cell is not counted)
    assert exc.value.notebook == "02-takes.ipynb" and exc.value.cell == 3
    assert "AssertionError: 4 keys" in str(exc.value)
    assert not out.exists()
    assert {p: p.read_bytes() for p in root.rglob("*") if p.is_file()} == snapshot
    with pytest.raises(ValueError, match="write_back=False"):
        build_report(root, out, poses=four)

    csv = tmp_path / "four.csv"
    csv.write_text("w,x,y,z\n" + "1,0,0,0\n" * 4)
    code = cli.main(["report", "--root", str(root), "--poses", str(csv), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and "02-takes.ipynb, cell 3: AssertionError: 4 keys" in err
    assert "nothing was written" in err and not out.exists()

    three = PosesRun("three.csv", np.tile([1.0, 0.0, 0.0, 0.0], (3, 1)))
    index = build_report(root, out, write_back=False, progress=lambda line: None, poses=three)
    text = plain(index)
    assert "Notebook 02 takes key poses" in text and "Notebook 01 takes no poses" in text
