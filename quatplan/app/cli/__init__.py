"""Command line: ``python -m quatplan {example,report,check}``.

- ``example``: the paper's welding example recomputed beside its printed values.
- ``report``: execute every notebook and build the offline HTML report; ``report --poses
  FILE.csv``: the same on one's own key poses, into its own folder.
- ``check POSES.csv``: the knot smoothness table and sphere curves for one's own key poses.

Exit status: 0 on success, 1 when a notebook fails, 2 for bad input (with a message on stderr).

The modules: :mod:`~quatplan.app.cli.parser` (the arguments), :mod:`~quatplan.app.cli.example`,
:mod:`~quatplan.app.cli.report` and :mod:`~quatplan.app.cli.check` (a command each, the last
with :mod:`~quatplan.app.cli.check_options` and :mod:`~quatplan.app.cli.check_words`), and
:mod:`~quatplan.app.cli.common` (what they share). The heavy modules (the report builder, the
check page) are imported inside the functions that run a command, so ``--help`` stays fast.
"""

from __future__ import annotations

from .check import run_check
from .check_options import default_check_output
from .common import say
from .example import example_report
from .parser import METHOD_CHOICES, build_parser
from .report import default_report_output, project_root, run_report

__all__ = [
    "METHOD_CHOICES",
    "build_parser",
    "default_check_output",
    "default_report_output",
    "example_report",
    "main",
    "project_root",
    "run_check",
    "run_report",
]


def main(argv=None) -> int:
    """``python -m quatplan``: parse ``argv`` (default: the command line), run its command and
    return the exit status."""
    args = build_parser(__doc__.splitlines()[0]).parse_args(argv)
    if args.command == "example":
        say(example_report())
        return 0
    if args.command == "report":
        return run_report(args)
    return run_check(args)
