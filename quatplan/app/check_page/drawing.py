"""What the check page draws of one curve: decimated samples of its Hopf image, its body axes,
its angular speed and acceleration (at most :data:`~.bounds.DRAW_POINTS` points each)."""

from __future__ import annotations

import numpy as np

from ... import body_axes, hopf
from . import bounds


def drawing(curve) -> dict:
    """Decimated samples to draw: the Hopf image, the body axes, speed and acceleration
    (:attr:`~quatplan.app.check_page.MethodCheck.drawing`)."""
    points = bounds.DRAW_POINTS
    lo, hi = curve.domain
    nseg = curve.n_keys - 1
    u = np.linspace(lo, hi, points)
    if curve.n_keys <= points // 4:
        u = np.union1d(u, curve.knots)
    q = curve(u)
    out = {"hopf": hopf(q), "axes": body_axes(q)}
    if 3 * nseg <= points:
        per = min(201, points // nseg)
        out["omega"] = curve.segment_samples(per, 1)
        out["alpha"] = curve.segment_samples(per, 2)
        out["rates_note"] = f"{per} samples per segment, one-sided at the knots"
    else:
        u = np.linspace(lo, hi, points)
        out["omega"] = [(u, curve(u, 1))]
        out["alpha"] = [(u, curve(u, 2))]
        out["rates_note"] = (
            f"decimated: {points:,} samples evenly in {curve.param} over "
            f"{nseg:,} segments, so jumps at knots are not resolved (the knot "
            "table measures them)"
        )
    return out
