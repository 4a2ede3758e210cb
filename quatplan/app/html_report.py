"""``python -m quatplan report``: execute every notebook and build an offline HTML report.

The notebooks are executed in a temporary copy of the project, a few at a time (they are
independent: each reads only the package and ``benchmarks/results``), so that a failing cell
leaves the committed notebooks and figures untouched. Only when every notebook has run is
anything written: the executed notebooks back to ``notebooks/``, the figures they wrote to
``figures/`` (which then holds exactly those), and under the output folder (``build/report``
by default) one HTML page per notebook, a copy of each notebook to download, and an index whose
front table is :data:`quatplan.app.claims.CLAIMS`.

What the build does to the notebooks it writes back, beyond executing them:

- consecutive stream outputs are merged (their split depends on flush timing);
- PNG outputs are stored as 256-colour palette PNGs when that is smaller (about 2.5 times
  smaller for the report's line plots, with no visible change). The package's figures come out
  of the kernel that way already, so nbval compares them byte for byte (tests/conftest.py).

The pages load everything from the report's ``static/`` folder (:mod:`quatplan.app.html_page`):
plotly.js once, MathJax, the styles (JupyterLab's, pruned to the rules the pages can use). A
figure that a notebook shows with :func:`quatplan.app.plotting.show_figure` carries plotly's JSON;
the page gets a ``<div>`` and a script that draws it with the shared plotly.js (its PNG is left
out of the page). Other images are files in ``<notebook>_files/``. Opening a page makes no
network request.

``python -m quatplan report --poses FILE.csv`` (:class:`PosesRun`, ``build_report(...,
poses=...)``) runs every notebook whose parameter cell has ``KEYS`` on a reader's poses instead:
papermill injects ``KEYS`` (and ``TIMES``) in a cell after the parameter cell, the other
notebooks are exported as committed, the index says whose poses these are, and nothing is
written back.

Kernels talk to the build over local IPC sockets, not TCP (so ipykernel has no reason to warn
about unencrypted TCP); the build prints one progress line per notebook and nothing else. Each
page is exported in a worker thread as soon as its notebook has run, while others still run.
"""

from __future__ import annotations

import asyncio
import base64
import copy
import html
import re
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import nbformat
import numpy as np
from nbconvert.preprocessors import CoalesceStreamsPreprocessor

from . import html_page
from ._files import atomic_file, temporary_name
from .claims import CLAIMS, PAPERS
from .sameness import PLOTLY_MIME

TEMPLATE_DIR = Path(__file__).resolve().parent / "templates"
TEMPLATE_NAME = "quatplan_report"
KERNEL = "python3"
CELL_TIMEOUT = 600
#: Notebooks executed at the same time (the build machine has 2 cores; a kernel spends much of
#: its start-up waiting on imports).
JOBS = 3
_CONTENTS = "<!--quatplan:contents-->"

#: Remote scripts that outputs may carry (plotly adds MathJax from a CDN to HTML figures).
_REMOTE_SCRIPT = re.compile(r"<script[^>]*\bsrc=\"https?://[^\"]*\"[^>]*>\s*</script>", re.I)
_REMOTE_TAG = re.compile(r"<(script|link|img)[^>]*\b(src|href)=\"https?://", re.I)
_HEADING = re.compile(r"<h([1-6])\s+id=\"([^\"]+)\"[^>]*>(.*?)</h\1>", re.S)
_ANCHOR_LINK = re.compile(r"<a class=\"anchor-link\"[^>]*>.*?</a>", re.S)
_TAG = re.compile(r"<[^>]+>")
_ANSI = re.compile(r"\x1b\[[0-9;]*m")


class ReportError(RuntimeError):
    """A notebook failed, or the report cannot be built; names the notebook and the cell."""

    def __init__(self, notebook: str, cell: int | None, message: str):
        self.notebook, self.cell, self.message = notebook, cell, message
        where = f"{notebook}, cell {cell}" if cell is not None else notebook
        super().__init__(f"{where}: {message}")


def notebook_paths(root: Path) -> list[Path]:
    """The report's notebooks in reading order: ``notebooks/NN-*.ipynb``."""
    paths = sorted((Path(root) / "notebooks").glob("[0-9][0-9]-*.ipynb"))
    if not paths:
        raise ReportError(
            str(Path(root) / "notebooks"), None, "no notebooks named NN-*.ipynb found"
        )
    return paths


# ---- execution -------------------------------------------------------------------------------


def _kernel_manager(sockets: Path, j: int):
    """A kernel manager on IPC sockets in ``sockets`` (TCP if that path is too long for one)."""
    from jupyter_client.manager import AsyncKernelManager

    prefix = Path(sockets) / f"k{j}"
    if len(str(prefix)) <= 80:  # a Unix socket path has at most 107 bytes; ports add a suffix
        return AsyncKernelManager(kernel_name=KERNEL, transport="ipc", ip=str(prefix))
    return AsyncKernelManager(kernel_name=KERNEL)


def _failed_cell(nb) -> int | None:
    """Index (0-based, all cells counted) of the first cell with an error output."""
    for j, cell in enumerate(nb.cells):
        if any(o.get("output_type") == "error" for o in cell.get("outputs", [])):
            return j
    return None


def _error_output(nb, cell):
    if cell is None:
        return None
    return next(o for o in nb.cells[cell].outputs if o.get("output_type") == "error")


async def _execute_async(path: Path, workdir: Path, km, log: Path) -> nbformat.NotebookNode:
    """Run one notebook in a new kernel of ``km``. The kernel process's own output (not the
    notebook's, which comes over its channels) goes to the file ``log``: ipykernel can log a
    harmless traceback as it shuts down (a socket closed under a last status message), which
    must not reach the report's quiet output. A kernel that dies or times out has its log's end
    quoted."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:  # timestamps of earlier runs would make committed files churn
        cell.metadata.pop("execution", None)
    client = NotebookClient(
        nb,
        km=km,
        timeout=CELL_TIMEOUT,
        kernel_name=KERNEL,
        record_timing=False,
        resources={"metadata": {"path": str(workdir)}},
    )
    try:
        with open(log, "w", encoding="utf-8") as out:
            await client.async_execute(cleanup_kc=True, stdout=out, stderr=out)
    except CellExecutionError as exc:
        cell = _failed_cell(nb)
        error = _error_output(nb, cell)
        message = (
            f"{error.get('ename', 'Error')}: {error.get('evalue', '')}"
            if error
            else _ANSI.sub("", str(exc)).strip().splitlines()[-1]
        )
        raise ReportError(path.name, cell, message) from None
    except Exception as exc:  # a kernel that dies or times out
        said = Path(log).read_text(encoding="utf-8", errors="replace").strip()
        tail = f"; the kernel's last output: {said[-500:]}" if said else ""
        raise ReportError(
            path.name, _failed_cell(nb), f"{type(exc).__name__}: {exc}{tail}"
        ) from None
    # How printed text is split into stream outputs depends on flush timing: merge consecutive
    # streams so that the committed notebook is the same on every run (nbval merges them too).
    CoalesceStreamsPreprocessor().preprocess(nb, {})
    return nb


def _run(make):
    """``asyncio.run(make())``; where an event loop already runs in this thread (a Jupyter
    kernel, playwright's sync API in a test session), in a thread of its own."""
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return asyncio.run(make())
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="quatplan-loop") as pool:
        return pool.submit(lambda: asyncio.run(make())).result()


def execute_notebook(path: Path, workdir: Path) -> nbformat.NotebookNode:
    """Run a notebook top to bottom in a fresh kernel with ``workdir`` as its directory.

    Raises
    ------
    ReportError
        A cell failed (names the notebook and the cell), or the kernel died or timed out.
    """
    with tempfile.TemporaryDirectory(prefix="qp-kernel-") as sockets:
        return _run(
            lambda: _execute_async(
                Path(path),
                Path(workdir),
                _kernel_manager(Path(sockets), 0),
                Path(sockets) / "k0.log",
            )
        )


def execute_notebooks(
    paths, workdir: Path, jobs: int = JOBS, progress=print, sockets=None, then=None
):
    """Run notebooks, ``jobs`` at a time, each in its own kernel; return them in input order.

    Parameters
    ----------
    paths : sequence of Path
    workdir : Path
        The kernels' working directory.
    jobs : int
        Kernels at a time.
    progress : callable
        Receives one line per notebook as it finishes.
    sockets : Path, optional
        Folder for the kernels' IPC sockets (default: a temporary one).
    then : callable, optional
        ``then(index, nb)``, called for each notebook as soon as it has run, in one worker
        thread (so it overlaps with the kernels still running); its result is returned with
        the notebook.

    Returns
    -------
    list
        The executed notebooks, or ``(nb, then(index, nb))`` pairs.

    Raises
    ------
    ReportError
        The first notebook, in input order, that failed. Every notebook runs to its end (or its
        first failing cell) before this raises, so that no kernel is left behind.
    """
    from concurrent.futures import ThreadPoolExecutor

    paths = [Path(p) for p in paths]
    if jobs < 1:
        raise ValueError(f"jobs must be at least 1, got {jobs!r}")

    async def run_all(sock: Path, pool):
        gate = asyncio.Semaphore(jobs)
        finished = [0]
        loop = asyncio.get_running_loop()

        async def one(j, path):
            async with gate:
                t0 = time.perf_counter()
                nb = await _execute_async(
                    path, workdir, _kernel_manager(sock, j), sock / f"k{j}.log"
                )
                finished[0] += 1
                progress(
                    f"[{finished[0]}/{len(paths)}] {path.name} ran in "
                    f"{time.perf_counter() - t0:.1f} s"
                )
            if then is None:
                return nb
            return nb, await loop.run_in_executor(pool, then, j, nb)

        # Start the biggest notebooks first (their outputs, mostly figures, are what takes
        # time), so that no long one is left running alone at the end.
        order = sorted(range(len(paths)), key=lambda j: -paths[j].stat().st_size)
        tasks = {j: asyncio.ensure_future(one(j, paths[j])) for j in order}
        return await asyncio.gather(*(tasks[j] for j in range(len(paths))), return_exceptions=True)

    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="quatplan-export") as pool:
        if sockets is None:
            with tempfile.TemporaryDirectory(prefix="qp-kernel-") as tmp:
                results = _run(lambda: run_all(Path(tmp), pool))
        else:
            results = _run(lambda: run_all(Path(sockets), pool))
    for r in results:
        if isinstance(r, BaseException):
            raise r
    return results


def _check_executed(path: Path, nb) -> None:
    for j, cell in enumerate(nb.cells):
        if cell.cell_type == "code" and cell.source.strip() and cell.get("execution_count") is None:
            raise ReportError(
                path.name,
                j,
                "not executed: the committed notebook has no outputs "
                "here (run python -m quatplan report)",
            )


# ---- what the build does to outputs ----------------------------------------------------------


def compact_images(nb) -> int:
    """Store PNG outputs as 256-colour palette PNGs where that is smaller
    (:func:`quatplan.app.plotting.compact_png`); return how many. The package's own figures come
    out of the kernel compact already, so that nbval can compare them byte for byte. Any other
    PNG (a figure shown with ``plt.show()``) is compacted here, so the committed bytes differ
    from a run's and nbval fails on it: the report's notebooks show figures through
    ``plotting.save_figure(..., show=True)`` and ``plotting.show_figure`` only (tested)."""
    from .plotting import compact_png

    changed = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "image/png" not in data:
                continue
            raw = base64.b64decode("".join(data["image/png"]))
            small = compact_png(raw)
            if small is not raw:
                data["image/png"] = base64.b64encode(small).decode("ascii")
                changed += 1
    return changed


def strip_remote_scripts(nb) -> int:
    """Remove remote ``<script src="http...">`` tags from HTML outputs; return how many."""
    removed = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "text/html" in data:
                text = data["text/html"]
                text = "".join(text) if isinstance(text, list) else text
                new, n = _REMOTE_SCRIPT.subn("", text)
                if n:
                    data["text/html"] = new
                    removed += n
    return removed


def plotly_to_html(nb) -> int:
    """Replace each output's plotly JSON (and its PNG) by HTML that draws it; return how many.

    The figures' ``<div>`` ids are ``figure-1``, ``figure-2``, ... in page order. The page
    must load plotly.js (:func:`quatplan.app.html_page.head` with ``plotly=True``).
    """
    from .plotting import figure_html

    n = 0
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if PLOTLY_MIME in data:
                n += 1
                fig = copy.deepcopy(data[PLOTLY_MIME])
                out["data"] = {
                    "text/html": figure_html(fig, f"figure-{n}"),
                    "text/plain": data.get("text/plain", ""),
                }
    return n


# ---- pages -----------------------------------------------------------------------------------


def _title(nb, fallback: str) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return fallback


def _summary_markdown(nb) -> str:
    """The first paragraph after the title of the first markdown cell."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            paras = [p for p in cell.source.split("\n\n") if p.strip() and not p.startswith("#")]
            if paras:
                return paras[0].strip()
    return ""


def markdown_html(text: str) -> str:
    """Markdown as HTML, by nbconvert's renderer (mistune); ``$...$`` is left for MathJax."""
    from nbconvert.filters.markdown_mistune import markdown2html_mistune

    return markdown2html_mistune(text).strip()


def _plain(fragment: str) -> str:
    return " ".join(html.unescape(_TAG.sub("", fragment)).split())


def page_headings(page: str):
    """The headings of an exported page that carry an ``id``.

    Returns
    -------
    list of (level, id, html, text)
        ``html`` is the heading's content without its anchor link; ``text`` the same as plain,
        whitespace-normalised text (``$...$`` kept).
    """
    out = []
    for m in _HEADING.finditer(page):
        inner = _ANCHOR_LINK.sub("", m.group(3)).strip()
        out.append((int(m.group(1)), html.unescape(m.group(2)), inner, _plain(inner)))
    return out


def markdown_heading_text(line: str) -> str:
    """A markdown heading line as :func:`page_headings` reports its text."""
    return _plain(markdown_html(line))


def export_html(
    nb,
    title: str,
    prev=None,
    next=None,
    download: str | None = None,
    files_dir: str | None = None,
    banner: str = "",
):
    """One HTML page for an executed notebook.

    Parameters
    ----------
    nb : NotebookNode
        Not modified.
    title : str
    prev, next : (href, text) or None
        Neighbouring pages.
    download : str or None
        File name of the notebook's copy beside the page.
    files_dir : str or None
        Folder (relative to the page) for the page's images, which are then files rather than
        base64 inside the page (a quarter smaller). None: embed them.
    banner : str
        HTML shown under the top navigation (``report --poses``: whose poses these are).

    Returns
    -------
    body : str
        The page: the notebook in JupyterLab's style, navigation, a contents list of its
        sections, figures drawn by the shared plotly.js, maths by the shared MathJax.
    files : dict of str -> bytes
        The images, by path relative to the page (empty when ``files_dir`` is None).
    """
    from nbconvert import HTMLExporter
    from traitlets.config import Config

    nb = nbformat.from_dict(copy.deepcopy(nb))
    strip_remote_scripts(nb)
    figures = plotly_to_html(nb)
    resources = {
        "metadata": {"name": title},
        "quatplan": {
            "head": html_page.head(plotly=figures > 0, notebook=True),
            "top": html_page.nav(prev, next, download=download) + banner,
            "after_first_cell": _CONTENTS,
            "bottom": html_page.nav(prev, next, bottom=True),
        },
    }
    config = Config()
    if files_dir is not None:
        config.ExtractOutputPreprocessor.enabled = True
        resources.update(
            unique_key=Path(files_dir).name.removesuffix("_files"), output_files_dir=files_dir
        )
    exporter = HTMLExporter(
        template_name=TEMPLATE_NAME, config=config, extra_template_basedirs=[str(TEMPLATE_DIR)]
    )
    body, res = exporter.from_notebook_node(nb, resources=resources)
    toc = [(level, anchor, inner) for level, anchor, inner, _ in page_headings(body)]
    body = body.replace(_CONTENTS, html_page.contents(toc), 1)
    if _REMOTE_TAG.search(body):
        raise ReportError(title, None, "the HTML page still loads something remote")
    return body, dict(res.get("outputs", {}))


# ---- a report on a reader's poses (report --poses) --------------------------------------------


@dataclass(frozen=True, eq=False)
class PosesRun:
    """A reader's key poses for ``python -m quatplan report --poses``.

    Every notebook whose parameter cell has ``KEYS`` runs with ``KEYS`` (and ``TIMES``, where
    its parameter cell has them) injected by papermill; one whose parameter cell has
    ``POSITIONS`` (the tool path's, 11) runs only on poses with positions, which it gets with
    their ``LENGTH_UNIT``; the others are shown as committed.

    Attributes
    ----------
    name : str
        The file name the index shows.
    keys : ndarray, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``.
    times : ndarray, shape (n,), or None
    format : str
        A key of :data:`quatplan.poses_io.POSE_FORMATS`.
    positions : ndarray, shape (n, 3), or None
        The key positions, in ``length_unit``.
    length_unit : str or None
    """

    name: str
    keys: np.ndarray
    times: np.ndarray | None = None
    format: str = "quaternion"
    positions: np.ndarray | None = None
    length_unit: str | None = None

    @classmethod
    def from_poses(cls, poses) -> PosesRun:
        """From :func:`quatplan.poses_io.read_poses`'s result."""
        return cls(
            Path(str(poses.source)).name,
            np.asarray(poses.keys, float),
            None if poses.times is None else np.asarray(poses.times, float),
            poses.format,
            None if poses.positions is None else np.asarray(poses.positions, float),
            poses.length_unit,
        )

    def parameters(self, path) -> dict | None:
        """What is injected into the notebook at ``path``: ``KEYS`` (with ``POSES = None``) and,
        where the notebook takes them, ``TIMES`` (None without times); None for a notebook
        whose parameter cell has no ``KEYS``."""
        import papermill

        known = papermill.inspect_notebook(str(path))
        if "KEYS" not in known or ("POSITIONS" in known and self.positions is None):
            return None
        params = {"POSES": None, "KEYS": self.keys.tolist()}
        if "TIMES" in known:
            params["TIMES"] = None if self.times is None else self.times.tolist()
        if "POSITIONS" in known:
            params["POSITIONS"] = self.positions.tolist()
            params["LENGTH_UNIT"] = self.length_unit
        return params

    def lacks_positions(self, path) -> bool:
        """Whether the notebook at ``path`` takes key poses with positions (``POSITIONS``) and
        these poses have none (it is then shown as committed)."""
        import papermill

        known = papermill.inspect_notebook(str(path))
        return self.positions is None and "KEYS" in known and "POSITIONS" in known

    def _facts(self) -> str:
        from ..poses_io import POSE_FORMATS

        n = len(self.keys)
        times = (
            "without key times"
            if self.times is None
            else f"with key times from {self.times[0]:.15g} to {self.times[-1]:.15g} s"
        )
        fmt = POSE_FORMATS.get(self.format, "")
        return (
            f"<b>{html.escape(self.name)}</b>: {n} pose{'s' if n != 1 else ''}, read as "
            f"<code>{html.escape(self.format)}</code> ({html.escape(fmt)}), {times}"
        )

    def banner(self) -> str:
        """The line under each run page's navigation."""
        return (
            '<p class="qp-muted" style="font-family: system-ui, sans-serif; margin: 0 0 '
            f'0.8em">This notebook ran on the key poses of {self._facts()}, injected after '
            'its own parameter cell. <a href="index.html#poses">About these poses</a>.</p>'
        )

    def describe_html(self, entries) -> str:
        """The index's section on the poses; ``entries`` as :func:`index_html` takes them, each
        with ``ran`` (it ran on these poses) and ``takes_times`` (its parameters have TIMES)."""

        def notebooks(ran, verbs):
            """'Notebook 02 takes' or 'Notebooks 03, 04 and 05 take'."""
            names = [
                e["notebook"].split("-", 1)[0]
                for e in entries
                if e.get("ran") == ran and not e.get("lacks_positions")
            ]
            if len(names) == 1:
                return f"Notebook {names[0]} {verbs[0]}"
            return f"Notebooks {', '.join(names[:-1])} and {names[-1]} {verbs[1]}"

        from .examples import is_weld_seam
        from .paper import is_paper_example

        with_times = " and <code>TIMES</code>" if self.times is not None else ""
        takes_times = [e["notebook"].split("-", 1)[0] for e in entries if e.get("takes_times")]
        known = ""
        if is_paper_example(self.keys, self.times):
            known = (
                " They are the paper's example: notebook 03 compares them with the printed values."
            )
        elif is_weld_seam(self.keys, self.times):
            known = " They are the weld seam of notebooks 07 to 09."
        committed = ""
        if any(not e.get("ran") and not e.get("lacks_positions") for e in entries):
            committed = (
                f" {notebooks(False, ('takes', 'take'))} no poses: shown as committed, "
                "on the paper's example."
            )
        if any(e.get("lacks_positions") for e in entries):
            names = [e["notebook"].split("-", 1)[0] for e in entries if e.get("lacks_positions")]
            committed += (
                f" Notebook {', '.join(names)} times the tool path and needs positions "
                "(x, y, z columns), which the file has not: shown as committed, on "
                "the weld seam."
            )
        no_times = ""
        if self.times is None and takes_times:
            no_times = (
                f" The file has no times: notebook {', '.join(takes_times)}, which "
                "takes them, uses one second per segment."
            )
        return (
            f"<p>These pages are the report run on the key poses of {self._facts()}."
            f"{known}</p>\n"
            f"<p>{notebooks(True, ('takes', 'take'))} key poses: each ran with "
            f"<code>KEYS</code>{with_times} injected by papermill, in a cell tagged "
            "<code>injected-parameters</code> after the notebook's own parameter cell. Where "
            "a notebook compares the paper's example with a second motion, yours is the "
            "second. The comparisons with the paper's printed values, and their checks, "
            "apply only to the paper's poses; on other poses they are left out."
            f"{no_times}{committed}</p>"
        )


def parameterise(path: Path, params: dict) -> int:
    """Inject ``params`` into the notebook at ``path`` with papermill (a cell tagged
    ``injected-parameters`` after the cell tagged ``parameters``), in place; return the index
    of the injected cell."""
    from papermill.parameterize import parameterize_notebook

    nb = nbformat.read(path, as_version=4)
    nb.metadata.setdefault("papermill", {})
    untagged = [c for c in nb.cells if "tags" not in c.metadata]
    for cell in untagged:  # papermill looks for tags on every cell
        cell.metadata["tags"] = []
    nb = parameterize_notebook(nb, params, kernel_name=KERNEL, language="python")
    for cell in untagged:
        if not cell.metadata.get("tags"):
            del cell.metadata["tags"]
    nbformat.write(nb, path)
    return next(
        j for j, c in enumerate(nb.cells) if "injected-parameters" in c.metadata.get("tags", [])
    )


def _verdict_class(verdict: str) -> str:
    return "qp-verdict qp-verdict-" + re.sub(r"[^a-z]+", "-", verdict.lower()).strip("-")


def _claims_table(rows) -> str:
    """One paper's claims as a table, in a box of its own that scrolls if a narrow window
    cannot hold it."""
    return (
        '<div class="qp-wide"><table class="qp-claims"><thead><tr><th>claim</th>'
        "<th>the paper says</th><th>we find</th><th>verdict</th><th>evidence</th>"
        "</tr></thead><tbody>\n" + "\n".join(rows) + "\n</tbody></table></div>"
    )


def index_html(entries, claims=CLAIMS, poses: PosesRun | None = None) -> str:
    """The report's front page: the claims table and the list of notebooks.

    Parameters
    ----------
    entries : list of dict
        One per page, in reading order, with keys ``page`` (file name), ``notebook`` (stem),
        ``title``, ``summary`` (markdown), ``download`` (file name) and ``headings``
        (:func:`page_headings` of the page).
    claims : sequence of :class:`quatplan.app.claims.Claim`
        Claims whose notebook is not among ``entries`` are left out.
    poses : PosesRun, optional
        The report is on a reader's poses (``report --poses``): the index says whose, which
        notebooks ran on them, and that the claims table is about the paper's example; its
        evidence column names the sections without linking them (these pages show the
        reader's poses, the evidence is in the report on the paper's example).

    Raises
    ------
    ReportError
        A claim names a section its notebook does not have.
    """
    by_stem = {e["notebook"]: e for e in entries}
    rows = {key: [] for key in PAPERS}
    for c in claims:
        entry = by_stem.get(c.notebook)
        if entry is None:
            continue
        want = markdown_heading_text(c.section)
        found = [h for h in entry["headings"] if h[3] == want]
        if not found:
            raise ReportError(
                "index",
                None,
                f"claim {c.claim!r}: {c.notebook} has no section headed {c.section!r}",
            )
        _, anchor, inner, _ = found[0]
        href = html.escape(f"{entry['page']}#{anchor}", quote=True)
        number = c.notebook.split("-", 1)[0]
        evidence = (
            f"{number} · {inner}"
            if poses is not None
            else f'<a href="{href}">{number} · {inner}</a>'
        )
        rows[c.paper].append(
            f"<tr><td>{markdown_html(c.claim)}</td><td>{markdown_html(c.paper_says)}</td>"
            f"<td>{markdown_html(c.we_find)}</td>"
            f'<td><span class="{_verdict_class(c.verdict)}">{html.escape(c.verdict)}</span></td>'
            f"<td>{evidence}</td></tr>"
        )
    parts = [
        """<p>An executable, tested reproduction of PU Ya-song, ZHANG Wen-bin, LIN Xiao-jun,
GUO De-wei, MIN Jie, &ldquo;Application of Hopf mapping in quaternion orientation planning of
manipulator&rdquo;, <i>Journal of Mechanical &amp; Electrical Engineering</i> 37(11):1387-1392,
2020 (DOI 10.3969/j.issn.1001-4551.2020.11.023). Every number of the paper is recomputed from
the key poses as its text states them; printed values are rounded to 3 decimals, so a
difference up to 0.0005 is rounding. Every page opens offline.</p>"""
    ]
    toc = []
    if poses is not None:
        toc.append((2, "poses", "Whose poses"))
        parts.append('<h2 id="poses">Whose poses</h2>')
        parts.append(poses.describe_html(entries))
    lead = True  # the verdicts are explained above the first table
    for key, paper_rows in rows.items():
        if not paper_rows:
            continue
        heading, anchor, cites = PAPERS[key]
        toc.append((2, anchor, heading))
        parts.append(f'<h2 id="{anchor}">{html.escape(heading)}</h2>')
        if cites:
            parts.append(f"<p>{cites}</p>")
        if not lead:
            parts.append(_claims_table(paper_rows))
            continue
        lead = False
        if poses is not None:
            parts.append(
                "<p><b>This table is about the paper&#39;s example</b> (its three key "
                "poses), not about the poses above: it is the same in every report. Its "
                "evidence is in the report on the paper&#39;s example "
                "(<code>python -m quatplan report</code>, build/report); the sections "
                "it names are on these pages too, but show the poses above.</p>"
            )
        parts.append(
            '<p class="qp-muted">Verdicts: <b>reproduced</b> (within rounding); '
            "<b>reproduced with errata</b> (after correcting misprints that the paper's "
            "own numbers expose); <b>not reproduced</b>; <b>refuted in general</b> "
            "(true of the example, false as a method). The last column "
            + ("names" if poses is not None else "links to")
            + " the evidence.</p>"
        )
        parts.append(_claims_table(paper_rows))
    toc.append((2, "notebooks", "The notebooks"))
    parts.append('<h2 id="notebooks">The notebooks</h2>\n<ol class="qp-notebooks">')
    for e in entries:
        parts.append(
            f'<li><a href="{html.escape(e["page"], quote=True)}">{html.escape(e["title"])}</a>'
            f' <span class="qp-muted">(<a href="{html.escape(e["download"], quote=True)}" '
            f"download>{html.escape(e['download'])}</a>)</span>"
            f"{markdown_html(e['summary'])}</li>"
        )
    parts.append("</ol>")
    first = (entries[0]["page"], entries[0]["title"]) if entries else None
    title = "quatplan: a reproduction of Pu et al. (2020)"
    if poses is not None:
        title += f", on the poses of {poses.name}"
    return html_page.page(title, "\n".join(parts), next=first, index=None, toc=toc)


def _export_page(j: int, path: Path, nb, titles, pages, banner: str = ""):
    """Page ``j`` of the report: its HTML, its images, and its entry for the index."""
    compact_images(nb)
    prev = ("index.html", "index") if j == 0 else (pages[j - 1], titles[j - 1])
    nxt = (pages[j + 1], titles[j + 1]) if j + 1 < len(pages) else None
    body, files = export_html(
        nb,
        titles[j],
        prev=prev,
        next=nxt,
        download=path.name,
        files_dir=f"{path.stem}_files",
        banner=banner,
    )
    entry = {
        "page": pages[j],
        "notebook": path.stem,
        "title": titles[j],
        "summary": _summary_markdown(nb),
        "download": path.name,
        "headings": page_headings(body),
    }
    return body, files, entry


def _as_committed_cell(exc: ReportError, injected: int) -> ReportError:
    """A failure in a parameterised notebook, its cell numbered as in the committed notebook
    (the injected parameters cell is not there)."""
    cell = exc.cell
    if cell is None:
        return exc
    if cell == injected:
        return ReportError(exc.notebook, None, f"the injected parameters: {exc.message}")
    return ReportError(exc.notebook, cell - 1 if cell > injected else cell, exc.message)


def _write_pages(staging: Path, paths, exported, poses=None) -> None:
    """Pages, their images, notebook copies, the index and ``static/`` into ``staging``."""
    staging.mkdir(parents=True)
    for path, (nb, (body, files, entry)) in zip(paths, exported, strict=True):
        (staging / entry["page"]).write_text(body, encoding="utf-8")
        for name, data in sorted(files.items()):
            target = staging / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        nbformat.write(nb, staging / path.name)
    entries = [entry for _, (_, _, entry) in exported]
    (staging / "index.html").write_text(index_html(entries, poses=poses), encoding="utf-8")
    bodies = [b for _, (b, _, _) in exported]
    plotly = any(f'src="{html_page.STATIC}/plotly.min.js"' in b for b in bodies)
    try:
        html_page.write_static(staging, plotly=plotly, pages=bodies)
    except html_page.MissingAsset as exc:
        raise ReportError("report", None, str(exc)) from None


def _write_back(root: Path, paths, notebooks, made: Path) -> None:
    """Write the executed notebooks to ``paths`` and the figures in ``made`` to
    ``root/figures`` (which then holds exactly those), each file replaced whole: tests and
    readers may be reading them meanwhile. A figure or a notebook's picture that shows the same
    as the committed one (:mod:`quatplan.app.sameness`: another CPU's last bits) keeps its
    committed bytes, so that a build on any CPU leaves an unchanged report as it was."""
    from .sameness import keep_committed, same_png

    for path, nb in zip(paths, notebooks, strict=True):
        if path.exists():
            keep_committed(nb, nbformat.read(path, as_version=4))
        with atomic_file(path) as f:
            nbformat.write(nb, f)
    figures = root / "figures"
    figures.mkdir(exist_ok=True)
    names = {p.name for p in made.iterdir()}
    for old in figures.glob("fig*.png"):
        if old.name not in names:
            old.unlink()
    for name in sorted(names):
        png = (made / name).read_bytes()
        if (figures / name).exists() and same_png(png, (figures / name).read_bytes()):
            continue
        with atomic_file(figures / name, "wb") as f:
            f.write(png)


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
        work = Path(tmp) / "project"
        (work / "figures").mkdir(parents=True)
        shutil.copytree(root / "notebooks", work / "notebooks")
        if (root / "benchmarks" / "results").is_dir():
            shutil.copytree(root / "benchmarks" / "results", work / "benchmarks" / "results")
        titles = [_title(nbformat.read(p, as_version=4), p.stem) for p in paths]
        pages = [p.stem + ".html" for p in paths]
        params = [None if poses is None else poses.parameters(p) for p in paths]
        lacks = [poses is not None and poses.lacks_positions(p) for p in paths]
        banner = "" if poses is None else poses.banner()

        def export(j, nb):
            body, files, entry = _export_page(
                j, paths[j], nb, titles, pages, banner if params[j] is not None else ""
            )
            entry.update(
                ran=params[j] is not None,
                takes_times=params[j] is not None and "TIMES" in params[j],
                lacks_positions=lacks[j],
            )
            return body, files, entry

        def as_committed(j):
            nb = nbformat.read(paths[j], as_version=4)
            _check_executed(paths[j], nb)
            return nb, export(j, nb)

        if poses is not None:
            run = [j for j in range(len(paths)) if params[j] is not None]
            if not run:
                raise ReportError(
                    "report", None, "no notebook takes key poses (a parameter cell with KEYS)"
                )
            injected = {
                paths[j].name: parameterise(work / "notebooks" / paths[j].name, params[j])
                for j in run
            }
            (Path(tmp) / "k").mkdir()
            try:
                ran = execute_notebooks(
                    [work / "notebooks" / paths[j].name for j in run],
                    work / "notebooks",
                    jobs=jobs,
                    progress=progress,
                    sockets=Path(tmp) / "k",
                    then=lambda i, nb: export(run[i], nb),
                )
            except ReportError as exc:
                if exc.notebook not in injected:
                    raise
                raise _as_committed_cell(exc, injected[exc.notebook]) from None
            exported = [None] * len(paths)
            for j, result in zip(run, ran, strict=True):
                exported[j] = result
            exported = [as_committed(j) if e is None else e for j, e in enumerate(exported)]
        elif execute:
            # each page is exported as soon as its notebook has run, while others still run
            (Path(tmp) / "k").mkdir()
            exported = execute_notebooks(
                [work / "notebooks" / p.name for p in paths],
                work / "notebooks",
                jobs=jobs,
                progress=progress,
                sockets=Path(tmp) / "k",
                then=export,
            )
        else:
            exported = [as_committed(j) for j in range(len(paths))]
        # Everything ran: write the report next to its final place, then swap it in; on any
        # failure here the staging folder goes too, so nothing is left half-written.
        staging = temporary_name(out)
        try:
            _write_pages(staging, paths, exported, poses)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        if execute and write_back:
            _write_back(root, paths, [nb for nb, _ in exported], work / "figures")
        if out.exists():
            shutil.rmtree(out)
        staging.replace(out)
    how = f"{jobs} at a time" if execute else "committed outputs, not executed"
    if poses is not None:
        n_run = sum(p is not None for p in params)
        how = (
            f"{n_run} run on the {len(poses.keys)} poses of {poses.name}, {jobs} at a time; "
            f"{len(paths) - n_run} as committed"
        )
    progress(
        f"report: {len(paths)} notebooks ({how}) in {time.perf_counter() - total:.1f} s,"
        f" written to {out}"
    )
    return out / "index.html"
