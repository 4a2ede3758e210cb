"""Plain-text tables of the report: our numbers beside the paper's printed ones.

Used by the command line (``python -m quatplan example``) and by the notebooks.
"""

from __future__ import annotations

import numpy as np

from .paper import PRINT_HALF_ULP


def _vec(v, digits=4) -> str:
    w = digits + 3
    return "(" + ", ".join(f"{x:{w}.{digits}f}" for x in np.asarray(v, dtype=float)) + ")"


def _flag(diff: float) -> str:
    return "" if diff <= PRINT_HALF_ULP + 1e-12 else "  <-- beyond rounding"


def format_vectors(title: str, names, ours, printed=None) -> str:
    """Rows ``name  ours  [printed  max|diff|]`` of vectors (quaternions or points)."""
    ours = np.asarray(ours, dtype=float)
    names = [str(n) for n in names]
    w = max([4] + [len(n) for n in names])
    lines = [title]
    if printed is None:
        lines += [f"  {n:{w}s} {_vec(a)}" for n, a in zip(names, ours, strict=True)]
        return "\n".join(lines)
    printed = np.asarray(printed, dtype=float)
    width = len(_vec(ours[0]))
    lines.append(f"  {'':{w}s} {'quatplan':>{width}s}   "
                 f"{'paper (printed)':>{len(_vec(printed[0], 3))}s}   max|diff|")
    for n, a, b in zip(names, ours, printed, strict=True):
        d = float(np.abs(a - b).max())
        lines.append(f"  {n:{w}s} {_vec(a)}   {_vec(b, 3)}   {d:.4f}{_flag(d)}")
    return "\n".join(lines)


def format_segment_table(title: str, q, p, t_values, printed_q=None, printed_p=None) -> str:
    """The layout of the paper's Tables 1-2: per segment and local t, quaternion and Hopf point,
    with the printed values and their differences when given."""
    q = np.asarray(q, dtype=float)
    p = np.asarray(p, dtype=float)
    lines = [title]
    for seg in range(q.shape[0]):
        lines.append(f"  segment {seg + 1} (Q{seg + 1} -> Q{seg + 2})")
        for j, t in enumerate(t_values):
            row = f"  t={t:4.2f}  q {_vec(q[seg, j])}"
            if printed_q is not None:
                dq = float(np.abs(q[seg, j] - printed_q[seg, j]).max())
                row += f" paper {_vec(printed_q[seg, j], 3)} |d| {dq:.4f}"
            row += f"   Hopf {_vec(p[seg, j])}"
            if printed_p is not None:
                dp = float(np.abs(p[seg, j] - printed_p[seg, j]).max())
                row += f" paper {_vec(printed_p[seg, j], 3)} |d| {dp:.4f}"
                row += _flag(max(dq, dp))
            lines.append(row)
    return "\n".join(lines)


def _g(x: float, digits: int = 4) -> str:
    """A number for a table: fixed decimals, with tiny rounding shown as 0."""
    return f"{0.0 if abs(x) < 10.0 ** -(digits + 2) else x:.{digits}f}"


def format_method_comparison(results: dict) -> str:
    """A table, one row per method: C1 and C2 at the knots, angular speed and acceleration at
    the two ends, path length, peak speed, acceleration and jerk, the largest velocity jump and
    relative acceleration jump at a knot, and how far the curve leaves a held pose.

    Parameters
    ----------
    results : dict
        As :func:`quatplan.compare_methods` returns (method -> (smoothness, metrics)).
    """
    if not results:
        return "(no methods)"
    p = next(iter(results.values()))[1].param
    head = (f"{'method':12s} {'C1':>3s} {'C2':>3s} {'|w| ends':>15s} {'|a| ends':>15s} "
            f"{'path':>7s} {'peak |w|':>8s} {'peak |a|':>8s} {'peak jerk':>9s} "
            f"{'|w| jump':>8s} {'|a| jump':>8s} {'hold':>6s}")
    units = (f"{'':12s} {'':>3s} {'':>3s} {'rad/' + p:>15s} {'rad/' + p + '^2':>15s} "
             f"{'rad':>7s} {'rad/' + p:>8s} {'rad/' + p + '^2':>8s} {'rad/' + p + '^3':>9s} "
             f"{'rad/' + p:>8s} {'rel.':>8s} {'deg':>6s}")
    lines = [head, units]
    for m, (rep, met) in results.items():
        worst_a = max((k.alpha_jump_rel for k in rep if not k.c2), default=0.0)
        hold = (f"{rep.max_hold_excursion * 180 / np.pi:6.2f}" if rep.holds else f"{'-':>6s}")
        lines.append(
            f"{m:12s} {'yes' if rep.c1 else 'no':>3s} {'yes' if rep.c2 else 'no':>3s} "
            f"{_g(met.start_speed, 3) + ' ' + _g(met.end_speed, 3):>15s} "
            f"{_g(met.start_acceleration, 3) + ' ' + _g(met.end_acceleration, 3):>15s} "
            f"{met.path_length:7.4f} {met.peak_speed:8.4f} {met.peak_acceleration:8.4f} "
            f"{met.peak_jerk:9.3f} {met.max_velocity_jump:8.4f} {worst_a:8.3f} {hold}")
    return "\n".join(lines)


def _cell(x: float, width: int, decimals: int) -> str:
    """``x`` right-aligned in ``width`` characters with ``decimals`` decimals, or in three
    significant digits where fixed-point would not fit or would show a value that is not zero
    as 0 (durations of a microsecond, peaks of a million)."""
    text = f"{x:{width}.{decimals}f}"
    if len(text) > width or (x != 0 and abs(x) < 0.5 * 10.0 ** -decimals):
        text = f"{x:{width}.3g}"
    return text


def format_timings(timings: dict) -> str:
    """A table, one row per method: the time-optimal duration of its path under the limits,
    the bounds it must respect, the peaks of the timed motion and the knots where it stops.

    Parameters
    ----------
    timings : dict
        As :func:`quatplan.metrics.compare_timings` returns.
    """
    head = (f"{'method':12s} {'duration':>9s} {'>= L/W':>7s} {'uniform':>8s}  {'path':>7s} "
            f"{'peak |w|':>8s} {'peak |a|':>8s}  stops at knots")
    units = (f"{'':12s} {'s':>9s} {'s':>7s} {'s':>8s}  {'rad':>7s} {'rad/s':>8s} "
             f"{'rad/s^2':>8s}")
    lines = [head, units]
    for m, x in timings.items():
        mark = "*" if x.path_at_rest else " "
        stops = ", ".join(str(k) for k in x.stops) if x.stops else "none"
        lines.append(f"{m:12s} {_cell(x.duration, 9, 3)} {_cell(x.lower_bound, 7, 3)} "
                     f"{_cell(x.uniform_duration, 8, 3)}{mark} {_cell(x.path_length, 7, 4)} "
                     f"{_cell(x.peak_speed, 8, 4)} {_cell(x.peak_acceleration, 8, 4)}  {stops}")
    lines.append("* the path starts and ends at rest, so its uniform scaling is itself a "
                 "rest-to-rest timing and bounds the optimum from above")
    return "\n".join(lines)
