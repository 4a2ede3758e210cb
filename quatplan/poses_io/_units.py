"""The units of a pose file: of its positions (named, never converted) and of its time column
(read from the column's header, converted to seconds)."""

from __future__ import annotations

import re
from types import MappingProxyType

from ._formats import _FORMATS

#: Headers read as the time column, with the unit they name (seconds without one; ROS's
#: ``%time``, from ``rostopic echo -p``, is in nanoseconds): ``t``, ``time``, ``timestamp``,
#: ``stamp``, each optionally with ``[s]``, ``(ms)``, ``_us``, ...
_TIME_HEADER = re.compile(
    r"(%time|time|t|timestamp|stamp)"
    r"(?:\s*[\[(]\s*(s|sec|ms|us|\u00b5s|ns)\s*[\])]|_(s|sec|ms|us|ns))?"
)
#: Seconds per unit of a time header.
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e3, "us": 1e6, "\u00b5s": 1e6, "ns": 1e9}


#: The units a position may be read in (``read_poses(length_unit=)``, ``check --length-unit``).
LENGTH_UNITS = ("mm", "m")
#: The unit of each format's ``x, y, z`` unless another is named: what the robot writes
#: (KUKA, ABB, FANUC, Staubli: mm; Universal Robots, ROS: m; m for the plain formats). Read-only.
DEFAULT_LENGTH_UNITS = MappingProxyType({name: f.length_unit for name, f in _FORMATS.items()})


def _time_header(name):
    """(unit, seconds per unit) if ``name`` (stripped, lower case) names a time column."""
    m = _TIME_HEADER.fullmatch(name)
    if m is None:
        return None
    unit = m.group(2) or m.group(3) or ("ns" if m.group(1) == "%time" else "s")
    return unit, _TIME_UNITS[unit]
