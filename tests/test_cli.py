"""python -m quatplan example"""

import subprocess
import sys

import pytest

from quatplan.app import cli


def test_example_prints_every_table():
    text = cli.example_report()
    for heading in (
        "Key quaternions (eq. 6)",
        "Auxiliary quaternions (eq. 9)",
        "Table 1: SLERP",
        "Table 2: SQUAD",
    ):
        assert heading in text
    s2 = next(line for line in text.splitlines() if line.strip().startswith("S2"))
    assert "-0.7252" not in s2 and " 0.7252 -0.1104 -0.0178  0.6794 " in s2
    assert s2.endswith("0.00979 *")  # beyond rounding
    q1 = next(line for line in text.splitlines() if line.strip().startswith("Q1"))
    assert not q1.endswith("*")
    assert "  within the print's rounding: max|d| <= 0.0005; * beyond it" in text


def test_module_entry_point_runs():
    out = subprocess.run(
        [sys.executable, "-m", "quatplan", "example"], capture_output=True, text=True, check=True
    )
    assert "Table 2: SQUAD" in out.stdout


def test_unknown_command_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["frobnicate"])
    assert exc.value.code == 2
    assert "invalid choice" in capsys.readouterr().err


def test_report_finds_its_project_from_any_folder(tmp_path, monkeypatch):
    from support import ROOT

    from quatplan.app.cli import project_root

    monkeypatch.chdir(tmp_path)  # no notebooks/ here: this checkout
    assert project_root() == ROOT
    (tmp_path / "notebooks").mkdir()  # a project of one's own: it
    assert project_root() == tmp_path.resolve()
    assert project_root(str(ROOT / "notebooks")) == ROOT / "notebooks"  # as given
