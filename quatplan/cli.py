"""Command line: ``python -m quatplan {example,report,check}``.

- ``example``: the paper's welding example recomputed beside its printed values.
- ``report``: execute every notebook and build the offline HTML report; ``report --poses
  FILE.csv``: the same on one's own key poses, into its own folder.
- ``check POSES.csv``: the knot smoothness table and sphere curves for one's own key poses.

Exit status: 0 on success, 1 when a notebook fails, 2 for bad input (with a message on stderr).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from . import paper
from ._registry import METHODS
from .tables import format_segment_table, format_vectors

METHOD_CHOICES = (*METHODS, "all")


def example_report() -> str:
    """The text that ``python -m quatplan example`` prints."""
    r = paper.example_results()
    names = [f"Q{i + 1}" for i in range(3)]
    snames = [f"S{i + 1}" for i in range(3)]
    out = [
        "quatplan: the welding example of PU Ya-song et al. (2020), Section 3, recomputed",
        "Key poses: " + "; ".join(f"{a:g} deg about {tuple(ax)}" for ax, a in paper.PAPER_POSES),
        "Conventions: (w, x, y, z), Hamilton product; the paper's q0 is w. "
        "'*': beyond the print's rounding, max|d| > 0.0005.",
        "",
        str(format_vectors("Key quaternions (eq. 6)", names, r["keys"], paper.PRINTED_KEYS)),
        "",
        str(format_vectors("Auxiliary quaternions (eq. 9)", snames, r["controls"],
                           paper.PRINTED_CONTROLS)),
        "",
        str(format_segment_table("Table 1: SLERP (eq. 8) and Hopf map (eq. 10)",
                                 r["table1_q"], r["table1_hopf"], paper.PAPER_T,
                                 printed_q=paper.PRINTED_TABLE1_Q,
                                 printed_p=paper.PRINTED_TABLE1_HOPF)),
        "",
        str(format_segment_table("Table 2: SQUAD (eq. 9) with the S2 of eq. (9), and Hopf map",
                                 r["table2_q"], r["table2_hopf"], paper.PAPER_T,
                                 printed_q=paper.PRINTED_TABLE2_Q,
                                 printed_p=paper.PRINTED_TABLE2_HOPF)),
        "",
        "The printed S2 does not follow from eq. (9); the printed Table 2 follows the printed S2."
        " See README, 'Differences from the paper'.",
    ]
    return "\n".join(out)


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
    checkout = Path(__file__).resolve().parent.parent
    for candidate in (here, checkout):
        if (candidate / "notebooks").is_dir():
            return candidate.resolve()
    return here.resolve()


def run_report(args) -> int:
    from .html_report import PosesRun, ReportError, build_report

    root = project_root(args.root)
    poses = None
    if args.poses is not None:
        from .poses_io import PosesError, read_poses

        if args.no_execute:
            return _error("report", "--poses runs the notebooks on the poses; it cannot be "
                          "combined with --no-execute")
        try:
            poses = PosesRun.from_poses(read_poses(args.poses, format=args.format,
                                                   normalize=args.normalize))
        except PosesError as exc:
            return _error("report", str(exc))
    elif args.format is not None or args.normalize:
        return _error("report", "--format and --normalize describe the file of --poses")
    out = Path(args.out) if args.out else default_report_output(root, args.poses)
    problem = _report_folder_problem(out, root, args.poses)
    if problem:
        return _error("report", f"{problem} (the report replaces its folder as a whole); "
                      "pass another --out")
    try:
        index = build_report(root, out, write_back=not args.no_write_back and poses is None,
                             execute=not args.no_execute, jobs=args.jobs,
                             progress=lambda line: _say(line, flush=True), poses=poses)
    except ReportError as exc:
        print(f"quatplan report: failed: {exc}", file=sys.stderr)
        print("quatplan report: nothing was written; the committed notebooks and figures are "
              "untouched", file=sys.stderr)
        return 1
    _say(f"open {index}")
    return 0


def default_check_output(poses) -> Path:
    """``python -m quatplan check``'s default page: ``<stem>.check.html`` beside the input.

    It is never the input's own name (``x.html`` gives ``x.check.html``).
    """
    p = Path(poses)
    return p.with_name(f"{p.stem}.check.html")


def _same_file(a: Path, b: Path) -> bool:
    """Whether ``a`` and ``b`` name one file (also via ./x, symbolic or hard links)."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.abspath(a) == os.path.abspath(b)


def _say(*parts, **kwargs) -> None:
    """``print`` to stdout that survives a closed pipe (``quatplan check ... | head``): from
    then on the output goes nowhere, and the command still writes its files and exits as it
    would have."""
    try:
        print(*parts, **kwargs)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)


def _error(command: str, message: str) -> int:
    """Bad input: the message on stderr, exit status 2."""
    print(f"quatplan {command}: error: {message}", file=sys.stderr)
    return 2


def _check_error(message: str) -> int:
    return _error("check", message)


def _output_problem(path: Path, what: str, inputs) -> str | None:
    """Why ``path`` cannot be written as ``what`` (an existing directory, or one of
    ``inputs``: (path, name) pairs); None if it can."""
    if path.is_dir():
        return f"the {what} {path} is an existing directory; pass a file name"
    if not path.parent.is_dir():
        return f"the folder of the {what} {path} does not exist"
    for other, name in inputs:
        if _same_file(path, Path(other)):
            return f"the {what} {path} is {name}; pass another file name"
    return None


def run_check(args) -> int:
    from ._spacing import spaced_times
    from .check_page import (
        MAX_SAMPLE_ROWS,
        SAMPLE_COLUMNS,
        analyse_poses,
        build_check_page,
        format_check_text,
        sample_row_count,
        time_base,
        write_atomically,
        write_samples,
    )
    from .poses_io import PosesError, read_poses

    # the options that go together, before anything is read
    if (args.omega_max is None) != (args.alpha_max is None):
        return _check_error("--omega-max and --alpha-max go together: pass both (the angular "
                            "velocity limit in rad/s and the acceleration limit in rad/s^2) "
                            "or neither")
    if (args.samples is None) != (args.rate is None):
        return _check_error("--samples FILE.csv and --rate HZ go together: pass both or "
                            "neither")
    if args.samples is not None and args.method == "all":
        return _check_error("--samples writes one trajectory: pick one --method ("
                            + ", ".join(METHODS) + "), not all")
    out = Path(args.out) if args.out else default_check_output(args.poses)
    if _same_file(out, Path(args.poses)):
        return _check_error(f"the output {out} is the input file {args.poses}; pass another "
                            "--out")
    problem = _output_problem(out, "output", ())
    if problem is None and args.samples is not None:
        problem = _output_problem(Path(args.samples), "samples file",
                                  ((args.poses, f"the input file {args.poses}"),
                                   (out, f"the page {out}")))
    if problem:
        return _check_error(problem)
    try:
        poses = read_poses(args.poses, format=args.format, normalize=args.normalize)
    except PosesError as exc:
        return _check_error(str(exc))
    keys, times = poses.keys, poses.times
    spacing = ""
    if args.seconds_per_segment is not None:
        if times is not None:
            return _check_error(f"{args.poses} has a time column: --seconds-per-segment is for "
                                "files without key times")
        times = args.seconds_per_segment * np.arange(len(keys), dtype=float)
        spacing = f", {args.seconds_per_segment:g} s per segment"
    limits = None if args.omega_max is None else (args.omega_max, args.alpha_max)
    if args.samples is not None and limits is None and times is None:
        return _check_error(f"{args.poses} has no key times, and u (one unit per segment) is "
                            "not time: pass --omega-max and --alpha-max (the time-optimal "
                            "motion), --seconds-per-segment S, or a time column")
    times, spaced = spaced_times(keys, times, args.spacing)
    spacing += spaced
    methods = list(METHODS) if args.method == "all" else [args.method]
    encoding = ("" if poses.encoding in ("utf-8", "utf-8-sig")
                else f", text decoded as {poses.encoding}")
    header = (f"{len(keys)} key poses ({poses.format}{encoding}) from {args.poses}"
              + (f", at times {times[0]:.15g} to {times[-1]:.15g}"
                 if poses.times is not None else "") + spacing)
    _say(header, flush=True)
    try:
        analysis = analyse_poses(keys, methods, times=times, lines=poses.lines,
                                 omega_max=None if limits is None else limits[0],
                                 alpha_max=None if limits is None else limits[1],
                                 progress=lambda line: _say(line, flush=True),
                                 spacing=args.spacing)
    except ValueError as exc:
        return _check_error(f"{args.poses}: {exc}")
    if not analysis.usable:
        reasons = dict.fromkeys(c.refused for c in analysis.methods.values())
        return _check_error(f"{args.poses}: no method can be used for these keys: "
                            + "; ".join(reasons))
    if limits is not None and not any(c.timing for c in analysis.usable.values()):
        reasons = dict.fromkeys(c.timing_error for c in analysis.usable.values())
        return _check_error(f"{args.poses}: no method's path can be timed within the limits: "
                            + "; ".join(reasons))
    rows = 0
    if args.samples is not None:
        try:
            base = time_base(analysis, args.method)
        except ValueError as exc:
            return _check_error(f"--samples: {exc}")
        rows = sample_row_count(base.start, base.end, args.rate)
        if rows > MAX_SAMPLE_ROWS:
            return _check_error(f"--samples: {rows:,} rows at {args.rate:g} Hz over "
                                f"{base.end - base.start:g} s, more than {MAX_SAMPLE_ROWS:,}; "
                                "lower --rate")
    _say()
    _say(format_check_text(analysis))
    page = build_check_page(analysis, f"quatplan check: {Path(args.poses).name}",
                            source=str(args.poses), description=header)
    try:
        write_atomically(out, page)
    except OSError as exc:
        return _check_error(f"cannot write {out}: {exc.strerror or exc}")
    _say(f"\nwrote {out}")
    if args.samples is not None:
        try:
            rows = write_samples(args.samples, analysis, args.method, args.rate)
        except OSError as exc:
            return _check_error(f"cannot write {args.samples}: {exc.strerror or exc}")
        what = (f"keys {args.seconds_per_segment:g} s apart (--seconds-per-segment)"
                if base.kind == "times" and args.seconds_per_segment is not None
                and args.spacing in ("keys", "uniform") else base.what)
        _say(f"wrote {args.samples}: {rows:,} samples of {args.method} at {args.rate:g} Hz "
             f"from {what}: " + ",".join(SAMPLE_COLUMNS) + " (world frame)")
    return 0


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, got {value}")
    return value


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m quatplan", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("example", help="print the paper's example recomputed beside its printed values")
    rep = sub.add_parser("report", help="execute every notebook and build the offline HTML report")
    rep.add_argument("--out", help="folder for the HTML report (default: build/report; with "
                                   "--poses, build/report-<file stem>)")
    rep.add_argument("--root", help="the project folder (default: the current folder if it "
                                    "holds notebooks/, else this quatplan checkout)")
    rep.add_argument("--no-write-back", action="store_true",
                     help="do not rewrite notebooks/ and figures/ (only build the HTML)")
    rep.add_argument("--no-execute", action="store_true",
                     help="export the committed notebooks as they are, without running them"
                          " (implies --no-write-back)")
    rep.add_argument("--jobs", type=_positive_int, default=3,
                     help="notebooks executed at the same time (default: 3)")
    from .poses_io import POSE_FORMATS as _POSE_FORMATS

    rep.add_argument("--poses", metavar="FILE.csv",
                     help="run every notebook that takes key poses on these (a CSV as for "
                          "check, times too if it has them), into its own folder; the committed "
                          "notebooks and figures are not touched")
    rep.add_argument("--format", choices=list(_POSE_FORMATS), default=None, metavar="NAME",
                     help="the pose format of --poses (default: the one format the header fits)")
    rep.add_argument("--normalize", action="store_true",
                     help="--poses: normalise quaternions that are off unit norm")
    from .poses_io import POSE_FORMATS

    chk = sub.add_parser("check", help="knot tables, path metrics, warnings and an offline page "
                                       "for a CSV of key poses; with limits, timed; sampled")
    chk.add_argument("poses", help="CSV of key poses: a header row naming the columns (see "
                                   "--format; optionally time), then one pose per row")
    chk.add_argument("--format", choices=list(POSE_FORMATS), default=None, metavar="NAME",
                     help="the pose format (default: the one format the header fits): "
                          + "; ".join(f"{k}: {v}" for k, v in POSE_FORMATS.items()))
    chk.add_argument("--method", choices=METHOD_CHOICES, default="all")
    chk.add_argument("--out", help="HTML page to write (default: <poses stem>.check.html beside"
                                   " the CSV; never the input itself)")
    chk.add_argument("--normalize", action="store_true",
                     help="normalise quaternions that are off unit norm (values rounded in print)")
    chk.add_argument("--omega-max", type=_positive_float, metavar="W",
                     help="angular velocity limit (rad/s, on the norm); with --alpha-max: time "
                          "each method's path, rest to rest (time_optimal)")
    chk.add_argument("--alpha-max", type=_positive_float, metavar="A",
                     help="angular acceleration limit (rad/s^2, on the norm); with --omega-max")
    chk.add_argument("--samples", metavar="FILE.csv",
                     help="write the trajectory of one --method sampled at --rate: t_s, w, x, "
                          "y, z, world angular velocity (rad/s) and acceleration (rad/s^2); "
                          "time: the time-optimal motion with limits, else the key times")
    chk.add_argument("--rate", type=_positive_float, metavar="HZ",
                     help="sample rate of --samples (Hz)")
    chk.add_argument("--seconds-per-segment", type=_positive_float, metavar="S",
                     help="for a file without key times: the keys are S seconds apart (rates "
                          "in rad/s; a time base for --samples)")
    chk.add_argument("--spacing", choices=("keys", "uniform", "chord", "centripetal"),
                     default="keys",
                     help="the key times the curves are built on: keys (default): the file's "
                          "own, or uniform if it has none; uniform: equal intervals over the "
                          "same span; chord: intervals in proportion to each segment's turn; "
                          "centripetal: to its square root, a path close to SLERP's (the time-"
                          "optimal timing with --omega-max and --alpha-max is then the motion's)")
    args = parser.parse_args(argv)
    if args.command == "example":
        _say(example_report())
        return 0
    if args.command == "report":
        return run_report(args)
    return run_check(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
