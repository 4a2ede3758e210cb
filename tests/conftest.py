"""Shared fixtures and helpers for the quatplan tests."""

import copy
import os
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

from quatplan.app.paper import paper_key_poses

# The test session keeps compiled bytecode (__pycache__, ignored by git) even where the
# environment sets PYTHONDONTWRITEBYTECODE, as this project's machine does: otherwise every
# process (pytest and each xdist worker) compiles the package and re-rewrites the asserts of
# every test module, 2 s each, a third of the inner loop's time; and every kernel and CLI
# process the tests start (about a hundred) compiles the package again.
sys.dont_write_bytecode = False
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)

# Every random test is reproducible: hypothesis derandomised, numpy seeded explicitly. Nothing
# is stored between runs (database=None), and what hypothesis still caches (the constants it
# collects from the source) goes to build/, never into the work tree: CI checks that the tests
# leave the work tree as they found it.
set_hypothesis_home_dir(Path(__file__).resolve().parent.parent / "build" / "hypothesis")
settings.register_profile(
    "full", derandomize=True, deadline=None, max_examples=60, print_blob=True, database=None
)
# The inner loop (-m "not slow") runs the properties too, on a few examples each
settings.register_profile("fast", settings.get_profile("full"), max_examples=4)
settings.load_profile("full")


def pytest_configure(config):
    """The "fast" hypothesis profile for the inner loop (a mark expression that leaves out the
    slow tests), the "full" one otherwise; ``--hypothesis-profile NAME`` chooses explicitly."""
    if config.getoption("hypothesis_profile", None):
        return  # hypothesis's own plugin loads it
    inner = "not slow" in (config.getoption("markexpr", "") or "")
    settings.load_profile("fast" if inner else "full")


@pytest.fixture
def rng():
    return np.random.default_rng(20201111)


@pytest.fixture
def paper_keys():

    return paper_key_poses()


# ---- the built report, shared by the report and browser tests (built once per session) -----
import shutil  # noqa: E402

from support import ROOT  # noqa: E402

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


#: The test files that take longest (measured: 18 to 100 s of test time each on 2 cores, once
#: the real-build test was gone), longest first. They run first, so that pytest-xdist's workers
#: end together: each worker takes the next whole file (or battery class) when it is free, and
#: the many short files fill the gaps at the end instead of one long file running alone.
LONGEST_FIRST = (
    "tests/test_notebooks_rerun.py",
    "tests/test_browser.py",
    "tests/test_jupyterlab.py",
    "tests/test_report_poses.py",
    "tests/test_cli_check.py",
    "tests/test_timing_oracles.py",
    "tests/test_timing.py",
    "tests/test_report_build.py",
)


def _tolerant_compare(compare):
    """nbval's ``compare_outputs``, with PNGs and plotly figures compared as pictures
    (:mod:`quatplan.app.sameness`): where a cell's picture is the same as the committed one to
    another CPU's last bits, the committed one stands in for it; everything else (text, HTML,
    LaTeX, and any picture that changed more) is compared strictly by nbval."""
    from quatplan.app.sameness import TOLERANT, same_data

    def compare_outputs(self, test, ref, skip_compare=None):
        test = copy.deepcopy(test)
        for t, r in zip(test, ref, strict=False):
            td, rd = t.get("data"), r.get("data")
            if td and rd:
                for mime in TOLERANT:
                    if (
                        mime in td
                        and mime in rd
                        and td[mime] != rd[mime]
                        and same_data(td, rd, mime)
                    ):
                        td[mime] = copy.deepcopy(rd[mime])
        return compare(self, test, ref, skip_compare)

    compare_outputs.tolerant = True
    return compare_outputs


def pytest_collection_modifyitems(config, items):
    """nbval's notebook cells and the tests of the exported report (a 2.5 s build) count as
    slow: ``-m "not slow"`` is the fast inner loop. The longest files run first.

    nbval compares PNG outputs too. By default it skips them, because matplotlib's bytes can
    differ between machines; here the notebooks' PNGs are compared as pictures, with the
    tolerance of :mod:`quatplan.app.sameness` for another CPU's last bits (plotly figures too): a
    run that would change a figure shown in a notebook fails. (nbval does not see the
    notebooks' metadata or the 120-dpi files in figures/: CI checks those by running the report
    and comparing. This file applies when pytest collects tests/, as the README's test command
    does.)"""
    for item in items:
        if type(item).__module__.startswith("nbval"):
            notebook = item.parent
            notebook.skip_compare = tuple(k for k in notebook.skip_compare if k != "image/png")
            cls = type(item)
            if not getattr(cls.compare_outputs, "tolerant", False):
                cls.compare_outputs = _tolerant_compare(cls.compare_outputs)
        if type(item).__module__.startswith("nbval") or "built_report" in getattr(
            item, "fixturenames", ()
        ):
            item.add_marker(pytest.mark.slow)
    rank = {name: j for j, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(rank)))  # stable


@pytest.fixture(scope="session")
def built_report(tmp_path_factory):
    """The report exported from the committed notebooks, without executing them again (nbval
    executes each notebook once per session and compares its outputs strictly)."""
    from quatplan.app.html_report import build_report

    out = tmp_path_factory.mktemp("report") / "report"
    lines = []
    index = build_report(ROOT, out, write_back=False, execute=False, progress=lines.append)
    return index.parent, lines


@pytest.fixture(scope="session")
def browser():
    """Headless Debian Chromium driven by playwright (no browser download)."""
    if not os.path.exists(CHROMIUM):
        pytest.fail("Chromium not found: run setup.sh (it installs Debian's chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()
