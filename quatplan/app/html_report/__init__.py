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

The modules, by job: :mod:`~quatplan.app.html_report.build` (the build),
:mod:`~quatplan.app.html_report.execute` (executing the notebooks),
:mod:`~quatplan.app.html_report.outputs` (what the build does to outputs),
:mod:`~quatplan.app.html_report.pages` (exporting a page),
:mod:`~quatplan.app.html_report.index` (the index page and its claims tables),
:mod:`~quatplan.app.html_report.poses` (the run on a reader's poses),
:mod:`~quatplan.app.html_report.write` (writing the report and writing back), and
:mod:`~quatplan.app.html_report.errors` (:class:`ReportError`).
"""

from .build import build_report, notebook_paths
from .errors import ReportError
from .execute import CELL_TIMEOUT, JOBS, KERNEL, execute_notebook, execute_notebooks
from .index import index_html
from .outputs import compact_images, plotly_to_html, strip_remote_scripts
from .pages import (
    TEMPLATE_DIR,
    TEMPLATE_NAME,
    export_html,
    markdown_heading_text,
    markdown_html,
    page_headings,
)
from .poses import PosesRun, parameterise
from .write import write_back_to_project

__all__ = [
    "CELL_TIMEOUT",
    "JOBS",
    "KERNEL",
    "TEMPLATE_DIR",
    "TEMPLATE_NAME",
    "PosesRun",
    "ReportError",
    "build_report",
    "compact_images",
    "execute_notebook",
    "execute_notebooks",
    "export_html",
    "index_html",
    "markdown_heading_text",
    "markdown_html",
    "notebook_paths",
    "page_headings",
    "parameterise",
    "plotly_to_html",
    "strip_remote_scripts",
    "write_back_to_project",
]
