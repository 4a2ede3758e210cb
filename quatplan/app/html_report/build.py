"""Building the report: the notebooks executed in a temporary copy of the project (or
exported as committed), every page exported, then the report swapped in whole."""

from __future__ import annotations

import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import nbformat

from .._files import temporary_name
from .errors import ReportError
from .execute import JOBS, check_executed, execute_notebooks
from .pages import export_page, notebook_title
from .poses import PosesRun, as_committed_cell, parameterise
from .write import write_back_to_project, write_pages


def notebook_paths(root: Path) -> list[Path]:
    """The report's notebooks in reading order: ``notebooks/NN-*.ipynb``."""
    paths = sorted((Path(root) / "notebooks").glob("[0-9][0-9]-*.ipynb"))
    if not paths:
        raise ReportError(
            str(Path(root) / "notebooks"), None, "no notebooks named NN-*.ipynb found"
        )
    return paths


def build_report(
    root: Path,
    out: Path,
    write_back: bool = True,
    progress=print,
    execute: bool = True,
    jobs: int = JOBS,
    poses: PosesRun | None = None,
) -> Path:
    """Execute every notebook and build the HTML report.

    Parameters
    ----------
    root : Path
        The project folder (holding ``notebooks/``, ``figures/``, ``benchmarks/results/``).
    out : Path
        Folder for the HTML report; replaced as a whole when the build succeeds.
    write_back : bool
        Write the executed notebooks to ``root/notebooks`` and their figures to
        ``root/figures``. Tests build with ``False``.
    progress : callable
        Receives one line per notebook, then a summary line.
    execute : bool
        ``False``: export the committed notebooks as they are (they must have been executed),
        without running them; nothing is written back.
    jobs : int
        Notebooks executed at the same time.
    poses : PosesRun, optional
        A report on a reader's poses (``report --poses``): the notebooks that take poses run
        with them injected (:meth:`PosesRun.parameters`), the others are exported as committed,
        and the index says whose poses these are. Needs ``write_back=False`` and
        ``execute=True``: the committed notebooks and figures are never touched.

    Returns
    -------
    Path
        ``out / "index.html"``.

    Raises
    ------
    ReportError
        A notebook failed (nothing has been written; with ``poses`` the cell is numbered as in
        the committed notebook), or the output cannot be built.
    ValueError
        ``poses`` with ``write_back`` or without ``execute``.
    """
    if poses is not None and (write_back or not execute):
        raise ValueError(
            "poses: a report on other poses executes the notebooks and never "
            "writes them back; pass write_back=False, execute=True"
        )
    root = Path(root).resolve()
    out = Path(out).resolve()
    paths = notebook_paths(root)
    total = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="quatplan-report-") as tmp:
        work = _working_copy(root, Path(tmp) / "project")
        book = _Book.of(paths, poses)
        if execute:
            # each page is exported as soon as its notebook has run, while others still run
            (Path(tmp) / "k").mkdir()
            exported = book.run(work / "notebooks", Path(tmp) / "k", jobs, progress)
        else:
            exported = [book.as_committed(j) for j in range(len(paths))]
        # Everything ran: write the report next to its final place, then swap it in; on any
        # failure here the staging folder goes too, so nothing is left half-written.
        staging = temporary_name(out)
        try:
            write_pages(staging, paths, exported, poses)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        if execute and write_back:
            write_back_to_project(root, paths, [nb for nb, _ in exported], work / "figures")
        if out.exists():
            shutil.rmtree(out)
        staging.replace(out)
    progress(_summary(book, execute, jobs, time.perf_counter() - total, out))
    return out / "index.html"


def _summary(book: _Book, execute: bool, jobs: int, seconds: float, out: Path) -> str:
    """The build's last progress line: how many notebooks, how they ran, how long, where."""
    how = f"{jobs} at a time" if execute else "committed outputs, not executed"
    poses, n = book.poses, len(book.paths)
    if poses is not None:
        n_run = sum(p is not None for p in book.params)
        how = (
            f"{n_run} run on the {len(poses.keys)} poses of {poses.name}, {jobs} at a time; "
            f"{n - n_run} as committed"
        )
    return f"report: {n} notebooks ({how}) in {seconds:.1f} s, written to {out}"


def _working_copy(root: Path, work: Path) -> Path:
    """The copy of the project the notebooks run in: its notebooks, its benchmark results and
    an empty ``figures/``."""
    (work / "figures").mkdir(parents=True)
    shutil.copytree(root / "notebooks", work / "notebooks")
    if (root / "benchmarks" / "results").is_dir():
        shutil.copytree(root / "benchmarks" / "results", work / "benchmarks" / "results")
    return work


@dataclass(frozen=True)
class _Book:
    """The report's notebooks and how each becomes a page: its title, its page's name, and on a
    reader's poses what it gets injected (None: it is shown as committed)."""

    paths: list
    titles: list
    pages: list
    params: list
    lacks: list
    poses: PosesRun | None

    @classmethod
    def of(cls, paths, poses: PosesRun | None) -> _Book:
        return cls(
            paths,
            [notebook_title(nbformat.read(p, as_version=4), p.stem) for p in paths],
            [p.stem + ".html" for p in paths],
            [None if poses is None else poses.parameters(p) for p in paths],
            [poses is not None and poses.lacks_positions(p) for p in paths],
            poses,
        )

    def export(self, j: int, nb):
        """Page ``j`` of the executed (or committed) notebook ``nb``: (body, files, entry)."""
        ran = self.params[j] is not None
        banner = self.poses.banner() if ran else ""
        body, files, entry = export_page(j, self.paths[j], nb, self.titles, self.pages, banner)
        entry.update(
            ran=ran,
            takes_times=ran and "TIMES" in self.params[j],
            lacks_positions=self.lacks[j],
        )
        return body, files, entry

    def as_committed(self, j: int):
        """The committed notebook ``j`` (it must have been executed) and its page."""
        nb = nbformat.read(self.paths[j], as_version=4)
        check_executed(self.paths[j], nb)
        return nb, self.export(j, nb)

    def run(self, notebooks: Path, sockets: Path, jobs: int, progress):
        """Execute the notebooks in ``notebooks`` (the working copy's), each page exported as
        soon as its notebook has run; on a reader's poses only those that take them, with the
        poses injected, the others as committed."""
        run, injected = list(range(len(self.paths))), {}
        if self.poses is not None:
            run = [j for j, params in enumerate(self.params) if params is not None]
            if not run:
                raise ReportError(
                    "report", None, "no notebook takes key poses (a parameter cell with KEYS)"
                )
            injected = {
                self.paths[j].name: parameterise(notebooks / self.paths[j].name, self.params[j])
                for j in run
            }
        try:
            ran = execute_notebooks(
                [notebooks / self.paths[j].name for j in run],
                notebooks,
                jobs=jobs,
                progress=progress,
                sockets=sockets,
                then=lambda i, nb: self.export(run[i], nb),
            )
        except ReportError as exc:
            if exc.notebook not in injected:
                raise
            raise as_committed_cell(exc, injected[exc.notebook]) from None
        exported = dict(zip(run, ran, strict=True))
        return [exported.get(j) or self.as_committed(j) for j in range(len(self.paths))]
