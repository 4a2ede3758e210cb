"""Choosing the format of a pose file from its header: the one format it fits, or a refusal
naming the formats it fits (several) or the closest ones (none), with hints."""

from __future__ import annotations

import re

from ._formats import _FORMATS, POSITION_COLUMNS, TIME_COLUMN, _allowed, _describe_formats
from ._refusals import PosesError
from ._units import _time_header


def _fitting(have):
    """(spec, columns, position allowed) of every spelling of a format that a header of the
    columns ``have`` fits: its columns, and nothing but the time and position columns besides."""
    return [
        (spec, cols, pos)
        for spec in _FORMATS.values()
        for cols, pos in spec.variants()
        if set(cols) <= have <= _allowed(cols, pos)
    ]


def _position_columns(have, position):
    return [c for c in POSITION_COLUMNS if position and c in have]


def _choose_format(names, format, source, lineno, encoding):
    """(format spec, orientation columns, position columns) for a header; or PosesError."""
    have = set(names)
    shown = ",".join(names)
    if format is not None:
        return _named_format(names, format, source, lineno)
    fits = _fitting(have)
    if len(fits) == 1:
        spec, cols, pos = fits[0]
        return spec, cols, _position_columns(have, pos)
    if len(fits) > 1:
        listed = " and ".join(f"{s.name} ({s.description})" for s, _, _ in fits)
        raise PosesError(
            source,
            lineno,
            f"the header {shown} fits {len(fits)} formats: {listed}; pass "
            + " or ".join(f"--format {s.name}" for s, _, _ in fits)
            + " (format= in Python)",
        )
    hint = _hints(names, encoding)
    raise PosesError(
        source,
        lineno,
        f"the header {shown} fits no pose format.{_closest(names)}{hint} {_describe_formats()}",
    )


def _named_format(names, format, source, lineno):
    """:func:`_choose_format` for a format named: its columns must be there."""
    have = set(names)
    spec = _FORMATS[format]
    best = None
    for cols, pos in spec.variants():
        missing = [c for c in cols if c not in have]
        if not missing:
            return spec, cols, _position_columns(have, pos)
        if best is None or len(missing) < len(best[1]):
            best = (cols, missing)
    cols, missing = best
    raise PosesError(
        source,
        lineno,
        f"format {format} needs the column(s) {','.join(cols)}; missing "
        f"{', '.join(missing)} (the header has {','.join(names)})",
    )


def _closest(names):
    """`` Closest: ...`` naming the formats closest to a header that fits none, with what is
    missing or extra for each ('' when no format shares a column with it)."""
    have = set(names)
    scored = []
    for spec in _FORMATS.values():
        for cols, pos in spec.variants():
            common = [c for c in cols if c in have]
            if not common:
                continue
            allowed = _allowed(cols, pos)
            missing = [c for c in cols if c not in have]
            extra = [c for c in names if c not in allowed]
            scored.append(
                (len(missing) + len(extra), -len(common), spec.name, cols, missing, extra)
            )
    if not scored:
        return ""
    scored.sort(key=lambda s: (s[0], s[1]))
    best_score = scored[0][0]
    parts = []
    seen = set()
    for score, _, name, _cols, missing, extra in scored:
        if score > best_score + 1 or name in seen or len(parts) == 3:
            continue
        seen.add(name)
        why = []
        if missing:
            why.append(f"missing column(s) {', '.join(missing)}")
        if extra:
            why.append(
                f"column(s) {', '.join(extra)} not in it (pass --format {name} to ignore them)"
                if not missing
                else f"column(s) {', '.join(extra)} not in it"
            )
        parts.append(f"{name} ({'; '.join(why)})")
    return " Closest: " + ", ".join(parts) + "."


def _hints(names, encoding):
    """What else may be wrong with a header that fits no format: other separators, unit
    suffixes or dotted prefixes (:func:`_near_miss_hint`), the encoding it was decoded in."""
    hint = ""
    if len(names) == 1 and any(sep in names[0] for sep in ";\t "):
        hint = (
            " The header is a single cell: cells must be separated by commas, not "
            "semicolons, tabs or spaces."
        )
    hint += _near_miss_hint(names)
    if not encoding.startswith("utf") and any(not n.isascii() for n in names):
        hint += f" (The file was decoded as {encoding}.)"
    return hint


#: Unit suffixes a header may carry that the formats do not: ``A [deg]``, ``rx (rad)``, ``b_deg``.
_UNIT_SUFFIX = re.compile(r"\s*(?:[\[(]\s*[^\])]*[\])]|_(?:deg|rad|degrees|radians))$")


def _near_miss_hint(names):
    """A hint when the header would fit a format without its unit suffixes, or without the
    dotted prefixes of a ROS topic export (``field.pose.orientation.x``)."""
    for what, stripped in (
        ("without the unit suffixes", [_UNIT_SUFFIX.sub("", n) for n in names]),
        (
            "without the dotted prefixes (a ROS topic export?)",
            # ROS stamps count nanoseconds
            [
                {"stamp": "time_ns"}.get(n.rsplit(".", 1)[-1], n.rsplit(".", 1)[-1])
                if "." in n
                else n
                for n in names
            ],
        ),
    ):
        if stripped == names:
            continue
        fits = []
        have = {TIME_COLUMN if _time_header(n) else n for n in stripped}
        for spec, _, _ in _fitting(have):
            if spec.name not in fits:
                fits.append(spec.name)
        if fits:
            return (
                f" {what[0].upper()}{what[1:]} it reads as {' or '.join(fits)}: rename "
                f"the columns {','.join(stripped)} (the units are the format's: see "
                "below)."
            )
    return ""
