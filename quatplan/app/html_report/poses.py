"""A report on a reader's poses (``report --poses``): the poses, what each notebook gets
injected by papermill, and what the pages and the index say of them."""

from __future__ import annotations

import html
from dataclasses import dataclass
from pathlib import Path

import nbformat
import numpy as np

from .errors import ReportError
from .execute import KERNEL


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
        from ...poses_io import POSE_FORMATS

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
        """The index's section on the poses; ``entries`` as
        :func:`~quatplan.app.html_report.index.index_html` takes them, each with ``ran`` (it
        ran on these poses) and ``takes_times`` (its parameters have TIMES)."""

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

        from ..examples import is_weld_seam
        from ..paper import is_paper_example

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


def as_committed_cell(exc: ReportError, injected: int) -> ReportError:
    """A failure in a parameterised notebook, its cell numbered as in the committed notebook
    (the injected parameters cell is not there)."""
    cell = exc.cell
    if cell is None:
        return exc
    if cell == injected:
        return ReportError(exc.notebook, None, f"the injected parameters: {exc.message}")
    return ReportError(exc.notebook, cell - 1 if cell > injected else cell, exc.message)
