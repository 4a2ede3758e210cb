"""The rows of a pose file: the cells of each read as plain decimal numbers, then the time
column and the position columns taken from them."""

from __future__ import annotations

import math
import re

import numpy as np

from ..validation import first_not_increasing
from ._formats import POSITION_COLUMNS, TIME_COLUMN
from ._refusals import MAX_CELL_CHARS, PosesError

# A plain decimal number, ASCII only (float() would also take '1_0', ' 1', full-width digits).
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def _number_problem(cell, encoding):
    """Why ``cell`` (stripped, non-empty) is not a finite plain number, or None if it is one."""
    if _NUMBER.fullmatch(cell):
        return None if math.isfinite(float(cell)) else f"{cell!r} is not a finite number"
    try:
        if not math.isfinite(float(cell)):
            return f"{cell!r} is not a finite number"
    except ValueError:
        pass
    why = f"{cell!r} is not a number"
    if "," in cell:
        point = cell.replace(",", ".")
        why += (
            f" (write decimals with a point: {point}, not {cell})"
            if _NUMBER.fullmatch(point)
            else " (write decimals with a point, not a comma)"
        )
    odd = next((ch for ch in cell if not ch.isascii()), None)
    if odd is not None:
        why += f" (it has the character {odd!r}, U+{ord(odd):04X}"
        why += ")" if encoding.startswith("utf") else f", decoding the file as {encoding})"
    return why


def _cell_count_problem(cells, width, header_line):
    n = len(cells)
    if n > width:
        extra = cells[width:]
        if all(not c.strip() for c in extra):
            hint = "; remove the trailing comma(s)"
        else:
            hint = (
                "; a decimal comma splits a number in two cells (45,5 reads as 45 and 5): "
                "write decimals with a point, 45.5"
            )
        return f"{n} cells, but the header (line {header_line}) has {width}{hint}"
    return f"{n} cell{'s' if n != 1 else ''}, but the header (line {header_line}) has {width}"


def _row_values(cells, wanted, values, source, lineno, encoding):
    """Append the cells ``wanted`` ([(column, cell index)]) of one row to ``values`` as numbers;
    an empty, too long or not plain finite number cell is refused with its column."""
    for name, j in wanted:
        cell = cells[j].strip()
        if len(cell) > MAX_CELL_CHARS:
            raise PosesError(
                source,
                lineno,
                f"column {name}: the cell has {len(cell)} "
                f"characters, more than the limit of "
                f"{MAX_CELL_CHARS}; not read",
            )
        if not cell:
            raise PosesError(source, lineno, f"column {name} is empty")
        if _NUMBER.fullmatch(cell):
            v = float(cell)
            if math.isfinite(v):
                values.append(v)
                continue
        raise PosesError(source, lineno, f"column {name}: {_number_problem(cell, encoding)}")


def _times(arr, names, k, timing, source, line_arr):
    """The time column (seconds, read-only) of the values ``arr`` (n, columns ``names``; the
    orientation's ``k`` first), or None without one; times that do not increase, or whose
    span overflows, are refused at their line."""
    if TIME_COLUMN not in names[k:]:
        return None
    times = arr[:, k + names[k:].index(TIME_COLUMN)].copy()
    if timing[2] != 1.0:
        times /= timing[2]
    j = first_not_increasing(times)
    if j is not None:
        raise PosesError(
            source,
            int(line_arr[j]),
            f"time {times[j]:g} is not greater than {times[j - 1]:g} on line "
            f"{line_arr[j - 1]}; times must be strictly increasing",
        )
    with np.errstate(over="ignore"):
        span = times[-1] - times[0]
    if not math.isfinite(span):
        raise PosesError(
            source,
            int(line_arr[-1]),
            f"the times span from {times[0]:g} (line {line_arr[0]}) to "
            f"{times[-1]:g}: the span overflows (over 1.8e308)",
        )
    times.setflags(write=False)
    return times


def _positions(arr, names, k):
    """``(positions, partial)``: the x, y, z columns (n, 3), read-only, or None; and the
    position columns there are when not all three are (checked as numbers, not used)."""
    at = [k + j for j, c in enumerate(names[k:]) if c in POSITION_COLUMNS]
    if len(at) != len(POSITION_COLUMNS):
        return None, tuple(names[j] for j in at)
    order = [at[[names[j] for j in at].index(c)] for c in POSITION_COLUMNS]
    positions = arr[:, order].copy()
    positions.setflags(write=False)
    return positions, None
