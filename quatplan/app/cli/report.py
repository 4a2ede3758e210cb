"""``python -m quatplan report``: execute every notebook and build the offline HTML report;
``report --poses FILE.csv``: the same on one's own key poses, into its own folder."""

from __future__ import annotations

import sys
from pathlib import Path

from .common import Refused, error, output_problem, read_pose_file, refuse_if, say


def default_report_output(root, poses=None) -> Path:
    """``python -m quatplan report``'s default folder: ``build/report``, or with ``--poses
    FILE.csv`` ``build/report-<file stem>``, under the project folder ``root``."""
    name = "report" if poses is None else f"report-{Path(poses).stem}"
    return Path(root) / "build" / name


def _report_folder_problem(out: Path, root: Path, poses=None) -> str | None:
    """Why ``out`` must not be the report's folder (it is replaced as a whole), or None: the
    project or a folder holding it, a folder holding the poses file, or a folder with other
    things in it than a report (no index.html)."""
    out = Path(out).resolve()
    if out == root or out in root.parents:
        return f"the output {out} holds the project"
    if poses is not None and out in Path(poses).resolve().parents:
        return f"the output {out} holds the poses file {poses}"
    if out.is_dir() and any(out.iterdir()) and not (out / "index.html").is_file():
        return f"the output {out} is a folder with other things in it than a report"
    if out.exists() and not out.is_dir():
        return f"the output {out} is a file"
    return None


def project_root(root=None) -> Path:
    """The project folder of ``report``: ``root`` if given; else the current folder if it holds
    ``notebooks/``, else the checkout this package was installed from (``pip install -e``), so
    that ``report --poses`` works from the folder of one's own poses file too."""
    if root is not None:
        return Path(root).resolve()
    here = Path.cwd()
    checkout = Path(__file__).resolve().parents[3]
    for candidate in (here, checkout):
        if (candidate / "notebooks").is_dir():
            return candidate.resolve()
    return here.resolve()


def _output_folder(args, root: Path) -> Path:
    """The report's folder (``--out`` or its default), checked before any work: a folder that
    cannot be made fails now, not after the run. Raises :class:`Refused`."""
    if args.poses is not None and args.no_execute:
        raise Refused(
            "--poses runs the notebooks on the poses; it cannot be combined with --no-execute"
        )
    if args.poses is None and (
        args.format is not None or args.normalize or args.length_unit is not None
    ):
        raise Refused("--format, --normalize and --length-unit describe the file of --poses")
    out = Path(args.out) if args.out else default_report_output(root, args.poses)
    problem = _report_folder_problem(out, root, args.poses)
    if problem:
        raise Refused(f"{problem} (the report replaces its folder as a whole); pass another --out")
    refuse_if(
        output_problem(
            out,
            "--out" if args.out else "the report folder (the default of --out)",
            folder=True,
            typed=args.out,
        )
    )
    return out


def run_report(args) -> int:
    """``python -m quatplan report`` with the parsed ``args``; returns the exit status."""
    from ..html_report import PosesRun, ReportError, build_report

    root = project_root(args.root)
    try:
        out = _output_folder(args, root)
        poses = None
        if args.poses is not None:
            poses = PosesRun.from_poses(read_pose_file(args.poses, args))
    except Refused as exc:
        return error("report", str(exc))
    try:
        index = build_report(
            root,
            out,
            write_back=not args.no_write_back and poses is None,
            execute=not args.no_execute,
            jobs=args.jobs,
            progress=lambda line: say(line, flush=True),
            poses=poses,
        )
    except ReportError as exc:
        print(f"quatplan report: failed: {exc}", file=sys.stderr)
        print(
            "quatplan report: nothing was written; the committed notebooks and figures are "
            "untouched",
            file=sys.stderr,
        )
        return 1
    except OSError as exc:  # the folder checked above, then taken away during the run
        return error(
            "report",
            f"cannot write the report to {out}: {exc.strerror or exc}; nothing was written",
        )
    say(f"open {index}")
    return 0
