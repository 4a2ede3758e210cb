"""``python -m quatplan check POSES.csv``: the knot smoothness table, path metrics, warnings
and an offline page for one's own key poses; with limits, timed; with ``--samples``, sampled.

Each step refuses bad input with :class:`~quatplan.app.cli.common.Refused` (exit status 2)
before the work it would waste: the options before anything is read, the key times before
the analysis, the samples' bounds before anything is written."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ... import METHODS
from .check_options import (
    default_check_output,
    limits_in_radians,
    options_problem,
    outputs_problem,
    samples_bound_problem,
)
from .check_words import header_line, samples_line
from .common import Refused, error, read_pose_file, refuse_if, say


def run_check(args) -> int:
    """``python -m quatplan check`` with the parsed ``args``; returns the exit status."""
    try:
        return _check(args)
    except Refused as exc:
        return error("check", str(exc))


def _check(args) -> int:
    from ..check_page import build_check_page, format_check_text, write_atomically

    refuse_if(options_problem(args))  # the options that go together, before anything is read
    out = Path(args.out) if args.out else default_check_output(args.poses)
    refuse_if(outputs_problem(args, out))
    poses = read_pose_file(args.poses, args)
    limits = limits_in_radians(args)
    times, spacing = _key_times(args, poses, limits)
    header = header_line(args, poses, times, spacing)
    say(header, flush=True)
    analysis = _analysis(args, poses, times, limits)
    samples_format = poses.format if args.samples_format is None else args.samples_format
    if args.samples is not None:
        plan = _samples_plan(args, analysis)
    say()
    say(format_check_text(analysis))
    page = build_check_page(
        analysis,
        f"quatplan check: {Path(args.poses).name}",
        source=str(args.poses),
        description=header,
    )
    try:
        write_atomically(out, page)
    except OSError as exc:
        raise Refused(f"cannot write {out}: {exc.strerror or exc}") from None
    say(f"\nwrote {out}")
    if args.samples is not None:
        _write_samples(args, analysis, samples_format, *plan)
    return 0


def _key_times(args, poses, limits):
    """The key times the curves are built on (``--seconds-per-segment``, then ``--spacing``)
    and the header's words for them, the options that need key times checked against them."""
    from ..spacing import spaced_times

    keys, times = poses.keys, poses.times
    spacing = ""
    if args.seconds_per_segment is not None:
        if times is not None:
            raise Refused(
                f"{args.poses} has a time column: --seconds-per-segment is for "
                "files without key times"
            )
        times = args.seconds_per_segment * np.arange(len(keys), dtype=float)
        spacing = f", {args.seconds_per_segment:g} s per segment"
    if args.samples is not None and limits is None and times is None:
        raise Refused(
            f"{args.poses} has no key times, and u (one unit per segment) is "
            "not time: pass --omega-max and --alpha-max (the time-optimal "
            "motion), --seconds-per-segment S, or a time column"
        )
    if args.v_max is not None and poses.positions is None:
        raise Refused(
            f"{args.poses} has no positions (x, y, z columns): --v-max and "
            "--a-max limit the TCP's motion and have nothing to time"
        )
    times, spaced = spaced_times(keys, times, args.spacing)
    if args.samples is not None and limits is None:  # key times: counted before any work
        refuse_if(
            samples_bound_problem(float(times[0]), float(times[-1]), args.rate, args.max_samples)
        )
    return times, spacing + spaced


def _analysis(args, poses, times, limits):
    """Every chosen method on the keys (progress lines as it goes); refused where no method
    can be used, or, with limits, none can be timed."""
    from ..check_page import analyse_poses

    try:
        analysis = analyse_poses(
            poses.keys,
            list(METHODS) if args.method == "all" else [args.method],
            times=times,
            lines=poses.lines,
            omega_max=None if limits is None else limits[0],
            alpha_max=None if limits is None else limits[1],
            progress=lambda line: say(line, flush=True),
            spacing=args.spacing,
            hold_tol=None if args.hold_tol is None else float(np.radians(args.hold_tol)),
            positions=poses.positions,
            length_unit=poses.length_unit,
            angle_unit=args.angle_unit,
            v_max=args.v_max,
            a_max=args.a_max,
        )
    except ValueError as exc:
        raise Refused(f"{args.poses}: {exc}") from None
    usable = analysis.usable.values()
    if not analysis.usable:
        reasons = dict.fromkeys(c.refused for c in analysis.methods.values())
        raise Refused(f"{args.poses}: no method can be used for these keys: " + "; ".join(reasons))
    if args.v_max is not None and not any(c.tool for c in usable):
        reasons = dict.fromkeys(c.tool_error for c in usable)
        raise Refused(
            f"{args.poses}: no method's tool path can be timed within the "
            "limits: " + "; ".join(reasons)
        )
    if limits is not None and args.v_max is None and not any(c.timing for c in usable):
        reasons = dict.fromkeys(c.timing_error for c in usable)
        raise Refused(
            f"{args.poses}: no method's path can be timed within the limits: " + "; ".join(reasons)
        )
    return analysis


def _samples_plan(args, analysis):
    """The time base and the source of ``--samples``, their count within ``--max-samples``:
    checked before anything is written."""
    from ..check_page import sample_source, time_base

    try:
        base = time_base(analysis, args.method)
    except ValueError as exc:
        raise Refused(f"--samples: {exc}") from None
    source = sample_source(analysis, args.method)
    refuse_if(samples_bound_problem(base.start, base.end, args.rate, args.max_samples))
    return base, source


def _write_samples(args, analysis, samples_format: str, base, source) -> None:
    """Write ``--samples`` and say what was written."""
    from ..check_page import write_samples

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
        raise Refused(f"cannot write {args.samples}: {exc.strerror or exc}") from None
    say(samples_line(args, analysis, samples_format, base, source, rows))
