"""``python -m quatplan``'s arguments: one parser, a sub-parser a command."""

from __future__ import annotations

import argparse

import numpy as np

from ... import METHODS

METHOD_CHOICES = (*METHODS, "all")


def build_parser(description: str) -> argparse.ArgumentParser:
    """The parser of ``python -m quatplan {example,report,check}``; ``description`` heads its
    help."""
    parser = argparse.ArgumentParser(prog="python -m quatplan", description=description)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("example", help="print the paper's example recomputed beside its printed values")
    rep = sub.add_parser("report", help="execute every notebook and build the offline HTML report")
    _report_options(rep)
    _report_poses_options(rep)
    chk = sub.add_parser(
        "check",
        help="knot tables, path metrics, warnings and an offline page "
        "for a CSV of key poses; with limits, timed; sampled",
    )
    _check_input_options(chk)
    _check_limit_options(chk)
    _check_samples_options(chk)
    _check_bound_options(chk)
    return parser


def _report_options(rep) -> None:
    """Where the report goes, and how it is built."""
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


def _report_poses_options(rep) -> None:
    """``report --poses FILE.csv`` and how the file is read."""
    from ...poses_io import POSE_FORMATS
    from ..check_page import MAX_CHECK_POSES

    rep.add_argument(
        "--poses",
        metavar="FILE.csv",
        help="run every notebook that takes key poses on these (a CSV as for "
        "check, times too if it has them), into its own folder; the committed "
        "notebooks and figures are not touched",
    )
    rep.add_argument(
        "--format",
        choices=list(POSE_FORMATS),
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


def _check_input_options(chk) -> None:
    """The poses file, how it is read, the methods and the page."""
    from ...poses_io import POSE_FORMATS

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


def _check_limit_options(chk) -> None:
    """The limits of the timing (the orientation's, the TCP's) and their units."""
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


def _check_samples_options(chk) -> None:
    """``--samples``: the trajectory sampled to a file."""
    from ...poses_io import POSE_FORMATS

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


def _check_bound_options(chk) -> None:
    """The bounds on what is read and written, and the key times."""
    from ..check_page import MAX_CHECK_POSES, MAX_SAMPLE_ROWS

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


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def _positive_float(text: str) -> float:
    value = _number(text)
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return value


def _nonnegative_float(text: str) -> float:
    value = _number(text)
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
