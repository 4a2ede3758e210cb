"""``check --spacing``: key times from the keys' geometry instead of the file's, and the note
the check's header gives for them (the exponents of :func:`quatplan.centripetal_times`)."""

from __future__ import annotations

from .. import centripetal_times
from ..validation import check_choice

#: The spacings ``--spacing`` offers beside ``keys`` (the file's own times), as the exponent of
#: :func:`quatplan.centripetal_times`.
SPACINGS = {"uniform": 0.0, "chord": 1.0, "centripetal": 0.5}


def spaced_times(keys, times, spacing: str):
    """The key times of ``python -m quatplan check --spacing SPACING``, and a note saying so.

    ``keys``: the file's own ``times`` (None: none, the parameter is u). ``uniform``: equal
    intervals over the same span (None stays None: u is uniform). ``chord`` and
    ``centripetal``: :func:`centripetal_times` with exponent 1 or 0.5 over the same span, from
    the same first time; without times over ``n - 1`` seconds, one per segment on average.
    The note is '' for ``keys`` (and for ``uniform`` without times), else a phrase for the
    header beginning with ", ".
    """
    check_choice(spacing, "spacing", ("keys", *SPACINGS))
    if spacing == "keys" or (spacing == "uniform" and times is None):
        return times, ""
    n = len(keys)
    start, span = (
        (0.0, float(n - 1)) if times is None else (float(times[0]), float(times[-1] - times[0]))
    )
    new = start + centripetal_times(keys, span, SPACINGS[spacing])
    new[-1] = start + span if times is None else float(times[-1])
    what = {
        "uniform": "equal intervals",
        "chord": "intervals in proportion to each segment's turn (chord length)",
        "centripetal": "intervals in proportion to the square root of each segment's turn "
        "(centripetal)",
    }[spacing]
    base = "" if times is not None else " (the file has no times: 1 s per segment on average)"
    return new, (
        f", key times from --spacing {spacing}: {what}, from {new[0]:.15g} to "
        f"{new[-1]:.15g} s{base}"
    )
