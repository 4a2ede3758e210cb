"""``python -m quatplan check``: what it says of the poses it read (the header line, also the
page's description) and of the samples it wrote."""

from __future__ import annotations


def header_line(args, poses, times, spacing: str) -> str:
    """The line naming the poses read: how many, their format and text encoding, the file, the
    key times (``spacing``: the words for where they came from), the columns not read and the
    positions."""
    encoding = (
        "" if poses.encoding in ("utf-8", "utf-8-sig") else f", text decoded as {poses.encoding}"
    )
    return (
        f"{len(poses.keys)} key poses ({poses.format}{encoding}) from {args.poses}"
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


def samples_line(args, analysis, samples_format: str, base, source, rows: int) -> str:
    """The line saying what ``--samples`` wrote: how many rows of which method at which rate,
    from which time base, its columns and their units."""
    from ..check_page import RATES, sample_columns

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
    return (
        f"wrote {args.samples}: {rows:,} samples of {args.method} at {args.rate:g} Hz "
        f"from {what}: "
        + ",".join(columns)
        + " ("
        + ("world frame" if samples_format == RATES else _samples_words(samples_format))
        + (f"; positions in {analysis.length_unit}" if source.position is not None else "")
        + ")"
        + (f"; positions not written: {source.note}" if source.note else "")
    )


def _samples_words(name: str) -> str:
    """The units of a pose format's samples, and how to read them back where the header is
    another format's too."""
    from ...poses_io import POSE_FORMATS

    again = f"; read it back with --format {name}" if name in ("rotvec", "staubli") else ""
    return f"format {name}: {POSE_FORMATS[name]}{again}"
