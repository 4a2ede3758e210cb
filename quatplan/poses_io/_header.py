"""The header of a pose file: the lines before it (Excel's ``sep=,``; a KUKA controller file is
refused as such), its column names, its time column, and the columns to read."""

from __future__ import annotations

import re

from ._formats import TIME_COLUMN
from ._refusals import MAX_CELL_CHARS, PosesError
from ._rows import _NUMBER
from ._sniff import _choose_format
from ._units import _time_header

#: The first words of a KUKA KRL file's lines (a ``.dat`` or ``.src`` from the controller).
#: A word is followed by a space, so that a CSV header (``pos,w,x,y,z``) never matches.
_KRL = re.compile(
    r"^(&ACCESS|&REL|&PARAM|&COMMENT|(DEFDAT|DEF|DECL|E6POS|E6AXIS|FRAME|POS)\s)", re.IGNORECASE
)


def _before_header(stripped, source, lineno) -> bool:
    """Whether a line before the header is to be skipped: Excel's ``sep=,`` (its separator
    line). Another separator, or a KUKA controller file's line, is refused with what it is."""
    bare = stripped.strip('"')  # also written quoted: "sep=,"
    if bare.lower().startswith("sep="):
        sep = bare[4:].strip()
        if sep == ",":
            return True
        raise PosesError(
            source,
            lineno,
            f"the file declares Excel's separator {sep!r} "
            f"({stripped}): cells must be separated by commas; "
            "save it as CSV with commas",
        )
    if _KRL.match(stripped):
        raise PosesError(
            source,
            lineno,
            f"{stripped[:40]!r} is a line of a KUKA controller "
            "file (KRL .dat/.src: DEFDAT, DECL E6POS ...), not a "
            "CSV of poses; export the poses as CSV with the header "
            "X,Y,Z,A,B,C (format kuka), one pose per row",
        )
    return False


def _read_header(cells, format, source, lineno, encoding):
    """(format spec, [(column, cell index)] to read, number of cells, (time header, unit,
    seconds per unit) or None, ignored columns) from the header row."""
    typed = [c.strip() for c in cells]
    names = [c.lower() for c in typed]
    _check_names(names, source, lineno)
    time = _time_column(names, typed, source, lineno)
    if time is not None:
        names[time[0]] = TIME_COLUMN
    seen = _column_indices(names, source, lineno)
    spec, cols, position = _choose_format(names, format, source, lineno, encoding)
    read = list(cols) + ([TIME_COLUMN] if TIME_COLUMN in seen else []) + list(position)
    ignored = tuple(typed[j] for j, n in enumerate(names) if n not in read)
    timing = None if time is None else (typed[time[0]], time[1], time[2])
    return spec, [(c, seen[c]) for c in read], len(names), timing, ignored


def _check_names(names, source, lineno):
    """Refuse a header with an empty or too long column name, or one of numbers only."""
    for j, name in enumerate(names):
        if not name:
            trailing = " (a trailing comma?)" if j == len(names) - 1 else ""
            raise PosesError(
                source,
                lineno,
                f"column {j + 1} of the header has no name"
                f"{trailing}: the header is {','.join(names)}",
            )
        if len(name) > MAX_CELL_CHARS:
            raise PosesError(
                source,
                lineno,
                f"column {j + 1} of the header has a name of "
                f"{len(name)} characters, more than the limit of "
                f"{MAX_CELL_CHARS}",
            )
    if all(_NUMBER.fullmatch(n) for n in names):
        raise PosesError(
            source,
            lineno,
            "the first row holds numbers, not column names: the "
            "file needs a header row naming the columns, such as "
            "w,x,y,z or a,b,c",
        )


def _time_column(names, typed, source, lineno):
    """(index, unit, seconds per unit) of the one time column, or None; two are refused."""
    time = None
    for j, name in enumerate(names):
        found = _time_header(name)
        if found is None:
            continue
        if time is not None:
            raise PosesError(
                source,
                lineno,
                f"two time columns: {typed[time[0]]} (column "
                f"{time[0] + 1}) and {typed[j]} (column {j + 1})",
            )
        time = (j, *found)
    return time


def _column_indices(names, source, lineno):
    """{name: cell index}; a name that appears twice is refused."""
    seen = {}
    for j, name in enumerate(names):
        if name in seen:
            raise PosesError(
                source,
                lineno,
                f"column {name} appears twice in the header (columns {seen[name] + 1} and {j + 1})",
            )
        seen[name] = j
    return seen
