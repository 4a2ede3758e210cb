"""``python -m quatplan check``: the options checked before anything is read (those that go
together, the limits, the outputs), and the bounds on the samples."""

from __future__ import annotations

from pathlib import Path

from ... import METHODS
from .common import output_problem


def default_check_output(poses) -> Path:
    """``python -m quatplan check``'s default page: ``<stem>.check.html`` beside the input.

    It is never the input's own name (``x.html`` gives ``x.check.html``).
    """
    p = Path(poses)
    return p.with_name(f"{p.stem}.check.html")


def options_problem(args) -> str | None:
    """Why the options do not go together, or a limit is out of range; None if neither."""
    if (args.omega_max is None) != (args.alpha_max is None):
        return (
            "--omega-max and --alpha-max go together: pass both (the angular "
            f"velocity limit in {args.angle_unit}/s and the acceleration limit "
            f"in {args.angle_unit}/s^2, --angle-unit) or neither"
        )
    if (args.samples is None) != (args.rate is None):
        return "--samples FILE.csv and --rate HZ go together: pass both or neither"
    if args.samples is None and args.samples_format is not None:
        return "--samples-format is the format of --samples FILE.csv: pass --samples and --rate too"
    if (args.v_max is None) != (args.a_max is None):
        return (
            "--v-max and --a-max go together: pass both (the TCP's linear "
            "velocity limit in the positions' length unit per second and its "
            "acceleration limit per second squared) or neither"
        )
    if args.v_max is not None and args.omega_max is None:
        return (
            "--v-max and --a-max time the tool path, positions and "
            "orientations together: pass --omega-max and --alpha-max too"
        )
    problem = _limits_problem(args)
    if problem:
        return problem
    if args.samples is not None and args.method == "all":
        return (
            "--samples writes one trajectory: pick one --method ("
            + ", ".join(METHODS)
            + "), not all"
        )
    return None


def _limits_problem(args) -> str | None:
    """Why --omega-max or --alpha-max is out of the range quatplan times within, named as
    typed (in --angle-unit); None if neither is."""
    from ...timing import LIMIT_RANGE
    from ...validation import ANGLE_UNITS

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


def limits_in_radians(args):
    """(omega_max, alpha_max) in rad/s and rad/s^2 from the options as typed in
    --angle-unit, or None without them: the one place the command converts."""
    from ...validation import ANGLE_UNITS

    if args.omega_max is None:
        return None
    f = ANGLE_UNITS[args.angle_unit]
    return args.omega_max / f, args.alpha_max / f


def outputs_problem(args, out: Path) -> str | None:
    """Why the page ``out`` or the ``--samples`` file cannot be written (the input itself, each
    other, or a place where no file can be created), or None."""
    problem = output_problem(
        out,
        "--out" if args.out else "the page (the default of --out)",
        ((args.poses, f"the input file {args.poses}"),),
        typed=args.out,
    )
    if problem is None and args.samples is not None:
        problem = output_problem(
            Path(args.samples),
            "--samples",
            ((args.poses, f"the input file {args.poses}"), (out, f"the page {out}")),
            typed=args.samples,
        )
    return problem


def samples_bound_problem(start: float, end: float, rate: float, bound: int) -> str | None:
    """Why the samples from ``start`` to ``end`` at ``rate`` are too many (the bound of
    ``--max-samples``), or None."""
    from ..check_page import sample_row_count

    rows = sample_row_count(start, end, rate)
    if rows <= bound:
        return None
    return (
        f"--samples: {rows:,} rows at {rate:g} Hz over {end - start:g} s, more than "
        f"{bound:,}, the bound of --max-samples (about 170 bytes a row on disk); lower "
        "--rate or pass --max-samples N"
    )
