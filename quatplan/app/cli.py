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

from .. import METHODS
from . import paper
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
        str(
            format_vectors(
                "Auxiliary quaternions (eq. 9)", snames, r["controls"], paper.PRINTED_CONTROLS
            )
        ),
        "",
        str(
            format_segment_table(
                "Table 1: SLERP (eq. 8) and Hopf map (eq. 10)",
                r["table1_q"],
                r["table1_hopf"],
                paper.PAPER_T,
                printed_q=paper.PRINTED_TABLE1_Q,
                printed_p=paper.PRINTED_TABLE1_HOPF,
            )
        ),
        "",
        str(
            format_segment_table(
                "Table 2: SQUAD (eq. 9) with the S2 of eq. (9), and Hopf map",
                r["table2_q"],
                r["table2_hopf"],
                paper.PAPER_T,
                printed_q=paper.PRINTED_TABLE2_Q,
                printed_p=paper.PRINTED_TABLE2_HOPF,
            )
        ),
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
    checkout = Path(__file__).resolve().parents[2]
    for candidate in (here, checkout):
        if (candidate / "notebooks").is_dir():
            return candidate.resolve()
    return here.resolve()


def run_report(args) -> int:
    from .html_report import PosesRun, ReportError, build_report

    root = project_root(args.root)
    poses = None
    if args.poses is not None and args.no_execute:
        return _error(
            "report",
            "--poses runs the notebooks on the poses; it cannot be combined with --no-execute",
        )
    if args.poses is None and (
        args.format is not None or args.normalize or args.length_unit is not None
    ):
        return _error(
            "report", "--format, --normalize and --length-unit describe the file of --poses"
        )
    # the output before any work: a folder that cannot be made fails now, not after the run
    out = Path(args.out) if args.out else default_report_output(root, args.poses)
    problem = _report_folder_problem(out, root, args.poses)
    if problem:
        return _error(
            "report", f"{problem} (the report replaces its folder as a whole); pass another --out"
        )
    problem = _output_problem(
        out,
        "--out" if args.out else "the report folder (the default of --out)",
        folder=True,
        typed=args.out,
    )
    if problem:
        return _error("report", problem)
    if args.poses is not None:
        from ..poses_io import PosesError, read_poses

        try:
            read = read_poses(
                args.poses,
                format=args.format,
                normalize=args.normalize,
                max_poses=args.max_poses,
                length_unit=args.length_unit,
            )
        except PosesError as exc:
            return _error("report", _poses_message(exc))
        problem = _times_problem(read)
        if problem:
            return _error("report", problem)
        poses = PosesRun.from_poses(read)
    try:
        index = build_report(
            root,
            out,
            write_back=not args.no_write_back and poses is None,
            execute=not args.no_execute,
            jobs=args.jobs,
            progress=lambda line: _say(line, flush=True),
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
        return _error(
            "report",
            f"cannot write the report to {out}: {exc.strerror or exc}; nothing was written",
        )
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


def _poses_message(exc) -> str:
    """A reader's refusal as the command says it: the bound on poses names ``--max-poses``."""
    from ..poses_io import TooManyPosesError
    from .check_page import MAX_CHECK_POSES

    if not isinstance(exc, TooManyPosesError):
        return str(exc)
    where = exc.path if exc.line is None else f"{exc.path} line {exc.line}"
    return (
        f"{where}: more than {exc.bound:,} poses, the bound of --max-poses (default "
        f"{MAX_CHECK_POSES:,}, about 25 MB of memory per 1,000 poses); not read; pass "
        "--max-poses N to read more"
    )


def _times_problem(poses) -> str | None:
    """Why the key times of ``poses`` (read from a file) cannot be used, named by the file's
    lines; None if they can (or there are none). Checked before any work."""
    from ..validation import check_times

    if poses.times is None:
        return None
    try:
        check_times(poses.times, len(poses.keys), lines=poses.lines)
    except ValueError as exc:
        return f"{poses.source} {exc}" if str(exc).startswith("line") else f"{poses.source}: {exc}"
    return None


def _limits_problem(args) -> str | None:
    """Why --omega-max or --alpha-max is out of the range quatplan times within, named as
    typed (in --angle-unit); None if neither is."""
    from ..timing.solve import LIMIT_RANGE
    from ..validation import ANGLE_UNITS

    f = ANGLE_UNITS[args.angle_unit]
    low, high = LIMIT_RANGE
    for option, value, unit in (
        ("--omega-max", args.omega_max, f"{args.angle_unit}/s"),
        ("--alpha-max", args.alpha_max, f"{args.angle_unit}/s^2"),
    ):
        if value is not None and not low <= value / f <= high:
            return (
                f"{option} {value:g} is outside {f * low:g} to {f * high:g} ({unit}): "
                "quatplan times paths within these limits, far beyond any arm's, where the "
                "squared speeds of the timing stay well inside double precision"
            )
    return None


def _limits_in_radians(args):
    """(omega_max, alpha_max) in rad/s and rad/s^2 from the options as typed in
    --angle-unit, or None without them: the one place the command converts."""
    from ..validation import ANGLE_UNITS

    if args.omega_max is None:
        return None
    f = ANGLE_UNITS[args.angle_unit]
    return args.omega_max / f, args.alpha_max / f


def _samples_bound_problem(start: float, end: float, rate: float, bound: int) -> str | None:
    """Why the samples from ``start`` to ``end`` at ``rate`` are too many (the bound of
    ``--max-samples``), or None."""
    from .check_page import sample_row_count

    rows = sample_row_count(start, end, rate)
    if rows <= bound:
        return None
    return (
        f"--samples: {rows:,} rows at {rate:g} Hz over {end - start:g} s, more than "
        f"{bound:,}, the bound of --max-samples (about 170 bytes a row on disk); lower "
        "--rate or pass --max-samples N"
    )


def _output_problem(
    path: Path, option: str, inputs=(), folder: bool = False, typed: str | None = None
) -> str | None:
    """Why ``path`` cannot be written as the output of ``option`` (named as in the message:
    the option as typed, or its default), or None if it can: one of ``inputs`` ((path, name)
    pairs), or a place where no file (``folder``: folder) can be created, found by creating and
    removing one there (:func:`file_output_problem`), before any work and with nothing left.
    The path is shown as ``typed`` if given (``./x.html`` as the user wrote it)."""
    from ._files import file_output_problem, folder_output_problem

    shown = path if typed is None else typed
    for other, name in inputs:
        if _same_file(path, Path(other)):
            return f"{option} {shown}: it is {name}; pass another file name"
    why = folder_output_problem(path) if folder else file_output_problem(path)
    return None if why is None else f"{option} {shown}: {why}"


def run_check(args) -> int:
    from .._spacing import spaced_times
    from ..poses_io import PosesError, read_poses
    from .check_page import (
        RATES,
        analyse_poses,
        build_check_page,
        format_check_text,
        sample_columns,
        sample_source,
        time_base,
        write_atomically,
        write_samples,
    )

    # the options that go together, before anything is read
    if (args.omega_max is None) != (args.alpha_max is None):
        return _check_error(
            "--omega-max and --alpha-max go together: pass both (the angular "
            f"velocity limit in {args.angle_unit}/s and the acceleration limit "
            f"in {args.angle_unit}/s^2, --angle-unit) or neither"
        )
    if (args.samples is None) != (args.rate is None):
        return _check_error("--samples FILE.csv and --rate HZ go together: pass both or neither")
    if args.samples is None and args.samples_format is not None:
        return _check_error(
            "--samples-format is the format of --samples FILE.csv: pass --samples and --rate too"
        )
    if (args.v_max is None) != (args.a_max is None):
        return _check_error(
            "--v-max and --a-max go together: pass both (the TCP's linear "
            "velocity limit in the positions' length unit per second and its "
            "acceleration limit per second squared) or neither"
        )
    if args.v_max is not None and args.omega_max is None:
        return _check_error(
            "--v-max and --a-max time the tool path, positions and "
            "orientations together: pass --omega-max and --alpha-max too"
        )
    problem = _limits_problem(args)
    if problem:
        return _check_error(problem)
    if args.samples is not None and args.method == "all":
        return _check_error(
            "--samples writes one trajectory: pick one --method ("
            + ", ".join(METHODS)
            + "), not all"
        )
    out = Path(args.out) if args.out else default_check_output(args.poses)
    problem = _output_problem(
        out,
        "--out" if args.out else "the page (the default of --out)",
        ((args.poses, f"the input file {args.poses}"),),
        typed=args.out,
    )
    if problem is None and args.samples is not None:
        problem = _output_problem(
            Path(args.samples),
            "--samples",
            ((args.poses, f"the input file {args.poses}"), (out, f"the page {out}")),
            typed=args.samples,
        )
    if problem:
        return _check_error(problem)
    try:
        poses = read_poses(
            args.poses,
            format=args.format,
            normalize=args.normalize,
            max_poses=args.max_poses,
            length_unit=args.length_unit,
        )
    except PosesError as exc:
        return _check_error(_poses_message(exc))
    problem = _times_problem(poses)
    if problem:
        return _check_error(problem)
    keys, times = poses.keys, poses.times
    spacing = ""
    if args.seconds_per_segment is not None:
        if times is not None:
            return _check_error(
                f"{args.poses} has a time column: --seconds-per-segment is for "
                "files without key times"
            )
        times = args.seconds_per_segment * np.arange(len(keys), dtype=float)
        spacing = f", {args.seconds_per_segment:g} s per segment"
    limits = _limits_in_radians(args)
    if args.samples is not None and limits is None and times is None:
        return _check_error(
            f"{args.poses} has no key times, and u (one unit per segment) is "
            "not time: pass --omega-max and --alpha-max (the time-optimal "
            "motion), --seconds-per-segment S, or a time column"
        )
    if args.v_max is not None and poses.positions is None:
        return _check_error(
            f"{args.poses} has no positions (x, y, z columns): --v-max and "
            "--a-max limit the TCP's motion and have nothing to time"
        )
    times, spaced = spaced_times(keys, times, args.spacing)
    spacing += spaced
    if args.samples is not None and limits is None:  # key times: counted before any work
        problem = _samples_bound_problem(
            float(times[0]), float(times[-1]), args.rate, args.max_samples
        )
        if problem:
            return _check_error(problem)
    methods = list(METHODS) if args.method == "all" else [args.method]
    encoding = (
        "" if poses.encoding in ("utf-8", "utf-8-sig") else f", text decoded as {poses.encoding}"
    )
    header = (
        f"{len(keys)} key poses ({poses.format}{encoding}) from {args.poses}"
        + (
            f", at times {times[0]:.15g} to {times[-1]:.15g} s (column "
            f"{poses.time_column}"
            + (f", read in {poses.time_unit}" if poses.time_unit != "s" else "")
            + ")"
            if poses.times is not None
            else ""
        )
        + spacing
        + (
            f"; column(s) {', '.join(poses.ignored)} not read (not in format {poses.format})"
            if poses.ignored
            else ""
        )
        + _positions_words(poses)
    )
    _say(header, flush=True)
    try:
        analysis = analyse_poses(
            keys,
            methods,
            times=times,
            lines=poses.lines,
            omega_max=None if limits is None else limits[0],
            alpha_max=None if limits is None else limits[1],
            progress=lambda line: _say(line, flush=True),
            spacing=args.spacing,
            hold_tol=None if args.hold_tol is None else float(np.radians(args.hold_tol)),
            positions=poses.positions,
            length_unit=poses.length_unit,
            angle_unit=args.angle_unit,
            v_max=args.v_max,
            a_max=args.a_max,
        )
    except ValueError as exc:
        return _check_error(f"{args.poses}: {exc}")
    if not analysis.usable:
        reasons = dict.fromkeys(c.refused for c in analysis.methods.values())
        return _check_error(
            f"{args.poses}: no method can be used for these keys: " + "; ".join(reasons)
        )
    if args.v_max is not None and not any(c.tool for c in analysis.usable.values()):
        reasons = dict.fromkeys(c.tool_error for c in analysis.usable.values())
        return _check_error(
            f"{args.poses}: no method's tool path can be timed within the "
            "limits: " + "; ".join(reasons)
        )
    if (
        limits is not None
        and args.v_max is None
        and not any(c.timing for c in analysis.usable.values())
    ):
        reasons = dict.fromkeys(c.timing_error for c in analysis.usable.values())
        return _check_error(
            f"{args.poses}: no method's path can be timed within the limits: " + "; ".join(reasons)
        )
    rows = 0
    samples_format = poses.format if args.samples_format is None else args.samples_format
    if args.samples is not None:
        try:
            base = time_base(analysis, args.method)
        except ValueError as exc:
            return _check_error(f"--samples: {exc}")
        source = sample_source(analysis, args.method)
        problem = _samples_bound_problem(base.start, base.end, args.rate, args.max_samples)
        if problem:
            return _check_error(problem)
    _say()
    _say(format_check_text(analysis))
    page = build_check_page(
        analysis,
        f"quatplan check: {Path(args.poses).name}",
        source=str(args.poses),
        description=header,
    )
    try:
        write_atomically(out, page)
    except OSError as exc:
        return _check_error(f"cannot write {out}: {exc.strerror or exc}")
    _say(f"\nwrote {out}")
    if args.samples is not None:
        try:
            rows = write_samples(
                args.samples,
                analysis,
                args.method,
                args.rate,
                max_rows=args.max_samples,
                format=samples_format,
                angle_unit=args.angle_unit,
                source=source,
            )
        except OSError as exc:
            return _check_error(f"cannot write {args.samples}: {exc.strerror or exc}")
        what = (
            f"keys {args.seconds_per_segment:g} s apart (--seconds-per-segment)"
            if base.kind == "times"
            and args.seconds_per_segment is not None
            and args.spacing in ("keys", "uniform")
            else base.what
        )
        columns = sample_columns(
            samples_format, source.position is not None, args.angle_unit, analysis.length_unit
        )
        _say(
            f"wrote {args.samples}: {rows:,} samples of {args.method} at {args.rate:g} Hz "
            f"from {what}: "
            + ",".join(columns)
            + " ("
            + ("world frame" if samples_format == RATES else _samples_words(samples_format))
            + (f"; positions in {analysis.length_unit}" if source.position is not None else "")
            + ")"
            + (f"; positions not written: {source.note}" if source.note else "")
        )
    return 0


def _positions_words(poses) -> str:
    """What the header line says of the positions read (or of some of x, y, z alone)."""
    if poses.positions is not None:
        return f"; positions x, y, z in {poses.length_unit}"
    if poses.partial_position:
        missing = [c for c in ("x", "y", "z") if c not in poses.partial_position]
        return (
            f"; column(s) {', '.join(poses.partial_position)} read but no position: a "
            f"position needs x, y and z ({', '.join(missing)} missing)"
        )
    return ""


def _samples_words(name: str) -> str:
    """The units of a pose format's samples, and how to read them back where the header is
    another format's too."""
    from ..poses_io import POSE_FORMATS

    again = f"; read it back with --format {name}" if name in ("rotvec", "staubli") else ""
    return f"format {name}: {POSE_FORMATS[name]}{again}"


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return value


def _nonnegative_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (np.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, got {value}")
    return value


def _at_least_2(text: str) -> int:
    value = _positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"expected at least 2 (poses), got {value}")
    return value


def main(argv=None) -> int:
    from .check_page import MAX_CHECK_POSES, MAX_SAMPLE_ROWS

    parser = argparse.ArgumentParser(prog="python -m quatplan", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("example", help="print the paper's example recomputed beside its printed values")
    rep = sub.add_parser("report", help="execute every notebook and build the offline HTML report")
    rep.add_argument(
        "--out",
        help="folder for the HTML report (default: build/report; with "
        "--poses, build/report-<file stem>)",
    )
    rep.add_argument(
        "--root",
        help="the project folder (default: the current folder if it "
        "holds notebooks/, else this quatplan checkout)",
    )
    rep.add_argument(
        "--no-write-back",
        action="store_true",
        help="do not rewrite notebooks/ and figures/ (only build the HTML)",
    )
    rep.add_argument(
        "--no-execute",
        action="store_true",
        help="export the committed notebooks as they are, without running them"
        " (implies --no-write-back)",
    )
    rep.add_argument(
        "--jobs",
        type=_positive_int,
        default=3,
        help="notebooks executed at the same time (default: 3)",
    )
    from ..poses_io import POSE_FORMATS as _POSE_FORMATS

    rep.add_argument(
        "--poses",
        metavar="FILE.csv",
        help="run every notebook that takes key poses on these (a CSV as for "
        "check, times too if it has them), into its own folder; the committed "
        "notebooks and figures are not touched",
    )
    rep.add_argument(
        "--format",
        choices=list(_POSE_FORMATS),
        default=None,
        metavar="NAME",
        help="the pose format of --poses (default: the one format the header fits)",
    )
    rep.add_argument(
        "--normalize",
        action="store_true",
        help="--poses: normalise quaternions that are off unit norm",
    )
    rep.add_argument(
        "--length-unit",
        choices=("mm", "m"),
        default=None,
        help="--poses: the unit of the x, y, z position columns (default: the "
        "format's, mm for kuka, abb, fanuc, staubli, m for the others); it "
        "labels them, nothing is converted",
    )
    rep.add_argument(
        "--max-poses",
        type=_at_least_2,
        default=MAX_CHECK_POSES,
        metavar="N",
        help=f"--poses: read at most N poses (default: {MAX_CHECK_POSES:,}; about "
        "25 MB of memory per 1,000 poses); more are refused",
    )
    from ..poses_io import POSE_FORMATS

    chk = sub.add_parser(
        "check",
        help="knot tables, path metrics, warnings and an offline page "
        "for a CSV of key poses; with limits, timed; sampled",
    )
    chk.add_argument(
        "poses",
        help="CSV of key poses: a header row naming the columns (see "
        "--format; optionally time), then one pose per row",
    )
    chk.add_argument(
        "--format",
        choices=list(POSE_FORMATS),
        default=None,
        metavar="NAME",
        help="the pose format (default: the one format the header fits): "
        + "; ".join(f"{k}: {v}" for k, v in POSE_FORMATS.items()),
    )
    chk.add_argument("--method", choices=METHOD_CHOICES, default="all")
    chk.add_argument(
        "--out",
        help="HTML page to write (default: <poses stem>.check.html beside"
        " the CSV; never the input itself)",
    )
    chk.add_argument(
        "--normalize",
        action="store_true",
        help="normalise quaternions that are off unit norm (values rounded in print)",
    )
    chk.add_argument(
        "--omega-max",
        type=_positive_float,
        metavar="W",
        help="angular velocity limit (rad/s, or deg/s with --angle-unit deg; on "
        "the norm); with --alpha-max: time each method's path, rest to rest "
        "(time_optimal)",
    )
    chk.add_argument(
        "--alpha-max",
        type=_positive_float,
        metavar="A",
        help="angular acceleration limit (rad/s^2, or deg/s^2 with --angle-unit "
        "deg; on the norm); with --omega-max",
    )
    chk.add_argument(
        "--angle-unit",
        choices=("rad", "deg"),
        default="rad",
        help="the unit of --omega-max and --alpha-max and of every angular rate "
        "printed, on the page and in --samples-format rates (default: rad; "
        "deg: deg/s and deg/s^2); path lengths stay in rad, hold excursions "
        "and Hopf angles in deg",
    )
    chk.add_argument(
        "--length-unit",
        choices=("mm", "m"),
        default=None,
        help="the unit of the x, y, z position columns, read when all three are "
        "there (default: the format's, mm for kuka, abb, fanuc, staubli, m "
        "for the others); it labels them, nothing is converted",
    )
    chk.add_argument(
        "--v-max",
        type=_positive_float,
        metavar="V",
        help="the TCP's linear velocity limit (the positions' length unit per "
        "second, on the norm); with --a-max, --omega-max and --alpha-max "
        "each method's tool path, positions and orientations together, is "
        "timed within all four limits (and --samples writes that motion)",
    )
    chk.add_argument(
        "--a-max",
        type=_positive_float,
        metavar="A",
        help="the TCP's linear acceleration limit (length unit per second "
        "squared, on the norm); with --v-max",
    )
    chk.add_argument(
        "--samples",
        metavar="FILE.csv",
        help="write the trajectory of one --method sampled at --rate, in "
        "--samples-format (default the input's own, so that check reads it "
        "back); time: the time-optimal motion with limits, else the key "
        "times; positions between the keys on the method's tool path "
        "(quatplan.ToolPath), on the key times only (a timed motion times "
        "the orientation alone)",
    )
    chk.add_argument(
        "--samples-format",
        choices=(*POSE_FORMATS, "rates"),
        default=None,
        metavar="NAME",
        help="the columns of --samples: t_s, then a pose format (default: the "
        "input's): the positions x, y, z first where there are any, then its "
        "orientation columns in its units (t_s,X,Y,Z,A,B,C for kuka; Euler "
        "angles in scipy's canonical range, first and last in [-180, 180), "
        "middle in [-90, 90]; quaternions with the motion's continuous sign); "
        "or rates: t_s,w,x,y,z, world angular velocity and acceleration, then "
        "x_<unit>,y_<unit>,z_<unit> with positions",
    )
    chk.add_argument(
        "--rate", type=_positive_float, metavar="HZ", help="sample rate of --samples (Hz)"
    )
    chk.add_argument(
        "--max-poses",
        type=_at_least_2,
        default=MAX_CHECK_POSES,
        metavar="N",
        help=f"read at most N poses (default: {MAX_CHECK_POSES:,}, about 1.15 GB "
        "for all methods; about 25 MB per 1,000 poses); more are refused",
    )
    chk.add_argument(
        "--hold-tol",
        type=_nonnegative_float,
        default=None,
        metavar="DEG",
        help="consecutive poses closer than DEG degrees are a hold: c2 stops at "
        "both, and every method's excursion there is warned about (default: "
        "0.001, above the rounding of every robot export read; 0: exact "
        "repeats only)",
    )
    chk.add_argument(
        "--max-samples",
        type=_positive_int,
        default=MAX_SAMPLE_ROWS,
        metavar="N",
        help=f"write at most N rows of --samples (default: {MAX_SAMPLE_ROWS:,}, "
        "about 170 bytes a row on disk); more are refused before any work "
        "with key times, else before anything is written",
    )
    chk.add_argument(
        "--seconds-per-segment",
        type=_positive_float,
        metavar="S",
        help="for a file without key times: the keys are S seconds apart (rates "
        "in rad/s; a time base for --samples)",
    )
    chk.add_argument(
        "--spacing",
        choices=("keys", "uniform", "chord", "centripetal"),
        default="keys",
        help="the key times the curves are built on: keys (default): the file's "
        "own, or uniform if it has none; uniform: equal intervals over the "
        "same span; chord: intervals in proportion to each segment's turn; "
        "centripetal: to its square root, a path close to SLERP's (the time-"
        "optimal timing with --omega-max and --alpha-max is then the motion's)",
    )
    args = parser.parse_args(argv)
    if args.command == "example":
        _say(example_report())
        return 0
    if args.command == "report":
        return run_report(args)
    return run_check(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
