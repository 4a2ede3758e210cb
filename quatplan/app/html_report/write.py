"""Writing the report, whole or not at all: its pages into a staging folder, and the executed
notebooks and their figures back to the project."""

from __future__ import annotations

from pathlib import Path

import nbformat

from .. import html_page
from .._files import atomic_file
from .errors import ReportError
from .index import index_html


def write_pages(staging: Path, paths, exported, poses=None) -> None:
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


def write_back_to_project(root: Path, paths, notebooks, made: Path) -> None:
    """Write the executed notebooks to ``paths`` and the figures in ``made`` to
    ``root/figures`` (which then holds exactly those), each file replaced whole: tests and
    readers may be reading them meanwhile. A figure or a notebook's picture that shows the same
    as the committed one (:mod:`quatplan.app.sameness`: another CPU's last bits) keeps its
    committed bytes, so that a build on any CPU leaves an unchanged report as it was."""
    from ..sameness import keep_committed, same_png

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
