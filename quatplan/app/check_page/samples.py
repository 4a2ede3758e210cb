"""The sampled trajectory of ``python -m quatplan check --samples``: its time base
(:func:`time_base`), its times on the rate's grid (:func:`sample_times`), what it samples
(:func:`sample_source`) and the CSV file (:func:`write_samples`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._files import atomic_file
from . import bounds
from .results import CheckAnalysis
from .sample_format import RATES, sample_columns, sample_formats, sample_values, shortest


@dataclass(frozen=True)
class TimeBase:
    """Where the sampled trajectory's time comes from (see :func:`time_base`)."""

    kind: str  # "motion" (time-optimal), "times" (the key times)
    start: float
    end: float
    what: str  # for messages and the page


def time_base(analysis: CheckAnalysis, method: str) -> TimeBase:
    """The time base of a sampled trajectory: the time-optimal motion with limits, else the key
    times; ``ValueError`` without either (u is not time)."""
    c = analysis.methods[method]
    if c.refused is not None:
        raise ValueError(f"method {method} is refused for these keys: {c.refused}")
    if analysis.limits is not None:
        if analysis.linear_limits is not None:
            if c.tool is None:
                raise ValueError(f"method {method}'s tool path could not be timed: {c.tool_error}")
            return TimeBase(
                "motion",
                0.0,
                c.tool.duration,
                f"the time-optimal tool motion ({c.tool.duration:.6g} s)",
            )
        if c.timing is None:
            raise ValueError(f"method {method}'s path could not be timed: {c.timing_error}")
        return TimeBase(
            "motion", 0.0, c.timing.duration, f"the time-optimal motion ({c.timing.duration:.6g} s)"
        )
    if analysis.times is not None:
        return TimeBase(
            "times",
            float(analysis.times[0]),
            float(analysis.times[-1]),
            "the key times"
            if analysis.spacing == "keys"
            else f"the key times of --spacing {analysis.spacing}",
        )
    raise ValueError(
        "the keys have no times: u (one unit per segment) is not time; pass "
        "--omega-max and --alpha-max (the time-optimal motion), "
        "--seconds-per-segment S, or a time column"
    )


def sample_times(start: float, end: float, rate: float, rows=None) -> np.ndarray:
    """``start, start + 1/rate, ...``: every time on the rate's grid, the last the first at
    or after ``end`` (where the samples hold the end pose); or those of the row indices
    ``rows`` (a range: a block of them)."""
    # k / rate from start * rate: 0.1 + 2 / 10 is 0.30000000000000004, (1 + 2) / 10 is 0.3
    k = np.arange(sample_row_count(start, end, rate)) if rows is None else np.asarray(rows)
    t = (start * rate + k) / rate
    t[k == 0] = start
    return t


def sample_row_count(start: float, end: float, rate: float) -> int:
    """The number of rows :func:`sample_times` gives (without building them)."""
    steps = (end - start) * rate
    return int(math.ceil(steps * (1 - 1e-12))) + 1


@dataclass(frozen=True)
class SampleSource:
    """What a samples file is sampled from: ``orientation(t, order)`` (quaternions ``(..., 4)``
    for order 0, world angular velocity and acceleration ``(..., 3)`` for orders 1 and 2) and
    ``position(t, order)`` (``(..., 3)``) or None; ``t`` on the time base of
    :func:`time_base`. ``note`` says why positions are missing where the keys have them."""

    orientation: object
    position: object = None
    note: str = ""

    def __call__(self, t, order: int = 0):
        """``(orientation, position or None)`` of ``order`` at the times ``t``."""
        return (
            self.orientation(t, order),
            None if self.position is None else self.position(t, order),
        )


def sample_source(analysis: CheckAnalysis, method: str) -> SampleSource:
    """The :class:`SampleSource` of one method: its time-optimal motion with limits (with
    linear limits, the tool motion: positions and orientations timed together), else its curve
    on the key times (:func:`time_base`). Positions (where the keys have them): on the key
    times, the method's position counterpart through the key positions
    (:class:`quatplan.ToolPath`, its ``position(t)`` on the curve's own parameter); of a timed
    motion, its ``position(t)`` where it times a tool path. A motion timed without linear
    limits times the orientation alone and has no positions: ``note`` says so."""
    from .tool import tool_path

    base = time_base(analysis, method)
    c = analysis.methods[method]
    if base.kind == "motion":
        motion = c.tool.motion if c.tool is not None else c.timing.motion
        if getattr(motion, "tool", None) is not None:
            return SampleSource(motion.orientation, motion.position)
        return SampleSource(
            motion,
            None,
            ""
            if analysis.positions is None
            else "the time-optimal motion times the orientation alone (no --v-max "
            "and --a-max), so it has no positions",
        )
    curve = c.curve

    def orientation(t, order):
        return curve(t, order)

    if analysis.positions is None:
        return SampleSource(orientation)
    try:
        path = tool_path(analysis, c)
    except ValueError as exc:
        return SampleSource(orientation, None, f"no position curve for {method}: {exc}")
    return SampleSource(orientation, lambda t, order: path.position(t, order))


def write_samples(
    path,
    analysis: CheckAnalysis,
    method: str,
    rate: float,
    block: int = 65536,
    max_rows: int | None = None,
    format: str = RATES,
    angle_unit: str = "rad",
    source: SampleSource | None = None,
) -> int:
    """Write the sampled trajectory of one method as CSV; return the number of rows.

    Columns :func:`~.sample_format.sample_columns`: time ``t_s`` (s), then in ``format``. A pose
    format of :data:`quatplan.POSE_FORMATS`: the positions (where the source has them), then the
    orientation in the format's columns and units (:func:`quatplan.format_from_keys`: Euler
    angles in scipy's canonical range, quaternions with the motion's own continuous sign), so
    that :func:`quatplan.read_poses` reads the file back (``rx,ry,rz`` with ``format=``).
    :data:`~.sample_format.RATES` (:data:`~.sample_format.SAMPLE_COLUMNS`): the unit quaternion
    ``w, x, y, z``, the world-frame angular velocity and acceleration in ``angle_unit`` (rad/s,
    rad/s^2 or deg/s, deg/s^2), then the positions. Rows at ``rate`` Hz from the first key to the
    last, every row on the rate's grid, the last the first at or after the end, holding the end
    pose (:func:`sample_times`). Time base: :func:`time_base`; values from ``source`` (default
    :func:`sample_source`). Written through a temporary file beside ``path`` (replaced at the
    end), block by block. More than ``max_rows`` rows (default
    :data:`~.bounds.MAX_SAMPLE_ROWS`) are refused with a ``ValueError``. The header is
    ``sample_columns(format, source.position is not None, angle_unit, analysis.length_unit)``.
    """
    from ...validation import angle_unit_scale, check_choice, check_positive

    base = time_base(analysis, method)
    rate = check_positive(rate, "rate")
    check_choice(format, "format", sample_formats())
    angle_unit_scale(angle_unit)
    source = sample_source(analysis, method) if source is None else source
    max_rows = bounds.MAX_SAMPLE_ROWS if max_rows is None else max_rows
    rows = sample_row_count(base.start, base.end, rate)
    if rows > max_rows:  # counted before the times are built
        raise ValueError(
            f"{rows:,} rows at {rate:g} Hz over {base.end - base.start:g} s: "
            f"more than {max_rows:,}; lower the rate"
        )
    columns = sample_columns(format, source.position is not None, angle_unit, analysis.length_unit)
    with atomic_file(path) as f:
        f.write(",".join(columns) + "\n")
        # block by block, the times too: memory does not grow with the rows
        for s in range(0, rows, block):
            ts = sample_times(base.start, base.end, rate, range(s, min(s + block, rows)))
            f.write(_sample_lines(source, base, ts, s + block >= rows, format, angle_unit))
    return int(rows)


def _sample_lines(source: SampleSource, base: TimeBase, ts, last: bool, format, angle_unit):
    """The CSV lines of the samples at the times ``ts`` (the ``last`` block holds the end)."""
    # past the last key (the last row, on the rate's grid) the end pose is held
    at = np.minimum(ts, base.end)
    if last:
        at[-1] = base.end  # the end pose, whatever the last bits
    q, p = source(at, 0)
    rates = (*source(at, 1), *source(at, 2)) if format == RATES else None
    if rates is not None:  # (angular velocity, acceleration, linear v, a)
        rates = (rates[0], rates[2], rates[1], rates[3])
    values = sample_values(q, format, p, rates, angle_unit)
    # times to the last bit in the fewest digits (key times may be clock readings, 1.7e9 s,
    # where 12 digits would repeat samples 4 ms apart); values to 12 digits, never "-0"
    cells = np.char.mod("%.12g", values + 0.0)
    line = shortest(ts)
    for j in range(cells.shape[1]):
        line = np.char.add(np.char.add(line, ","), cells[:, j])
    return "\n".join(line.tolist()) + "\n"
