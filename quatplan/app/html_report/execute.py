"""Executing the report's notebooks: each in a fresh kernel on local IPC sockets, a few at a
time, a failure named by its notebook and cell."""

from __future__ import annotations

import asyncio
import re
import tempfile
import time
from pathlib import Path

import nbformat
from nbconvert.preprocessors import CoalesceStreamsPreprocessor

from .errors import ReportError

KERNEL = "python3"
CELL_TIMEOUT = 600
#: Notebooks executed at the same time (the build machine has 2 cores; a kernel spends much of
#: its start-up waiting on imports).
JOBS = 3

_ANSI = re.compile(r"\x1b\[[0-9;]*m")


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


def check_executed(path: Path, nb) -> None:
    """Refuse a committed notebook that has a code cell without outputs (not executed)."""
    for j, cell in enumerate(nb.cells):
        if cell.cell_type == "code" and cell.source.strip() and cell.get("execution_count") is None:
            raise ReportError(
                path.name,
                j,
                "not executed: the committed notebook has no outputs "
                "here (run python -m quatplan report)",
            )
