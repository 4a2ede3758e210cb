"""CONTRIBUTING.md's "How to add a method", followed literally in a temporary copy of the tree:
its module and its test taken from the page, the one line it names added, and nothing else;
then the linter, the formatter's check and the inner loop must pass."""

import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LEFT_OUT = {".venv", ".git", "build", "__pycache__", ".ipynb_checkpoints", ".hypothesis"}


def _walkthrough():
    """(module source, test source, the line for quatplan/__init__.py) from the page."""
    page = (ROOT / "CONTRIBUTING.md").read_text()
    section = page.split("\n## How to add a method\n", 1)[1].split("\n## ", 1)[0]
    blocks = [
        textwrap.dedent(b)
        for b in re.findall(r"^   ```python\n(.*?)^   ```$", section, re.S | re.M)
    ]
    line = re.search(r"add `(from \._nlerp import NlerpCurve as NlerpCurve)`", section).group(1)
    module, test = blocks
    return module, test, line


def _run(args, cwd, env):
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)


@pytest.mark.slow
def test_adding_a_method_is_its_module_its_test_and_one_line(tmp_path):
    module, test, line = _walkthrough()
    tree = tmp_path / "quatplan-copy"
    shutil.copytree(ROOT, tree, ignore=lambda _dir, names: [n for n in names if n in LEFT_OUT])
    (tree / "quatplan" / "_nlerp.py").write_text(module)
    (tree / "tests" / "test_nlerp.py").write_text(test)
    init = tree / "quatplan" / "__init__.py"
    source = init.read_text()
    # at the end of the block of methods (a blank line, then "# isort: on", closes it)
    assert source.count("\n\n# isort: on\n") == 1
    init.write_text(source.replace("\n\n# isort: on\n", f"\n{line}\n\n# isort: on\n", 1))
    # the copy, not the installed checkout, is what every process imports
    env = {**os.environ, "PYTHONPATH": str(tree)}
    env.pop("PYTEST_XDIST_WORKER", None)
    probe = _run(
        [sys.executable, "-c", "import quatplan; print(quatplan.__file__, list(quatplan.METHODS))"],
        tree,
        env,
    )
    assert probe.returncode == 0, probe.stderr
    assert probe.stdout.startswith(str(tree)) and "'nlerp'" in probe.stdout
    for args in (["ruff", "check", "."], ["ruff", "format", "--check", "."]):
        run = _run([sys.executable, "-m", *args], tree, env)
        assert run.returncode == 0, run.stdout + run.stderr
    run = _run(
        [sys.executable, "-m", "pytest", "-m", "not slow", "-q", "-rA", "-p", "no:cacheprovider"],
        tree,
        env,
    )
    summary = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr
    assert run.returncode == 0, "\n".join(run.stdout.splitlines()[-60:]) + run.stderr
    assert "failed" not in summary and "error" not in summary, summary
    for name in ("test_nlerp_follows_slerp_s_arc", "test_opposite_keys_are_refused"):
        assert f"PASSED tests/test_nlerp.py::{name}" in run.stdout
    # and the method's own tests in full, its slow property check included
    own = _run([sys.executable, "-m", "pytest", "-q", "-n", "0", "tests/test_nlerp.py"], tree, env)
    assert own.returncode == 0 and "3 passed" in own.stdout, own.stdout + own.stderr
    # the inner loop's properties ran on the new method too
    assert "PASSED tests/test_properties.py::test_rates_are_derivatives" in run.stdout
