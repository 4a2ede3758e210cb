"""Which curves of a figure lie on one another, so that one would hide the other, and how a
legend says so."""

from __future__ import annotations

import numpy as np

#: Two curves closer than this fraction of the largest value drawn lie on one another (about a
#: pixel of a figure's axes): :func:`coinciding`.
COINCIDE = 0.005
#: A curve within NEAR of the largest value of another on at least NEAR_SHARE of its samples
#: is mostly hidden by it (a line is about 1% of an axes tall): :func:`coinciding`.
NEAR, NEAR_SHARE = 0.015, 0.75
#: Dash length (points) of a curve drawn over one it lies on.
COINCIDING_DASH = 3.0


def coinciding(drawn: dict) -> dict:
    """Which curves lie on, or mostly near, an earlier one, so that one would hide the other.

    Parameters
    ----------
    drawn : dict of name -> list of (x, y)
        Each curve's pieces; two curves are compared where their pieces have the same ``x``.

    Returns
    -------
    dict of name -> (earlier name, "on" or "near")
        "on": within :data:`COINCIDE` of the largest value of all the curves at every point
        (SQUAD and the timed SQUAD at equal intervals are one curve); "near": within
        :data:`NEAR` of it on at least :data:`NEAR_SHARE` of the samples (the spline and the log
        spline on the weld seam). The earlier curve is the first such that is not itself on or
        near another one. A reader of a figure needs to be told, or one curve hides the other.
    """
    tops = [np.nanmax(np.abs(y)) for pieces in drawn.values() for _, y in pieces if y.size]
    top = max((t for t in tops if np.isfinite(t)), default=0.0)
    names = list(drawn)
    found = {}
    for j, name in enumerate(names):
        for base in names[:j]:
            if base in found:
                continue
            a, b = drawn[base], drawn[name]
            if len(a) != len(b) or not all(
                xa.shape == xb.shape and np.array_equal(xa, xb)
                for (xa, _), (xb, _) in zip(a, b, strict=True)
            ):
                continue
            gaps = np.concatenate([np.abs(ya - yb) for (_, ya), (_, yb) in zip(a, b, strict=True)])
            gaps = gaps[np.isfinite(gaps)]
            if not gaps.size:
                continue
            if gaps.max() <= COINCIDE * top:
                found[name] = (base, "on")
                break
            if np.mean(gaps <= NEAR * top) >= NEAR_SHARE:
                found[name] = (base, "near")
                break
    return found


def coinciding_label(name, found, where=""):
    """A legend label: ``name (on base)`` or ``name (near base)`` (``... in where`` with
    ``where``), for ``found`` as :func:`coinciding` gives it for ``name``; None gives ``name``."""
    if found is None:
        return name
    base, how = found
    return f"{name} ({how} {base}{' in ' + where if where else ''})"
