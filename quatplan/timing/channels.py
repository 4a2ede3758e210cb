"""What a path is timed on: its channels, each a :class:`~quatplan.timing.path.Channel` of rates
per unit of the curve's parameter: a curve's orientation (:func:`orientation_channel`) and a
tool path's position (:func:`position_channel`)."""

from __future__ import annotations

import numpy as np

from .._curve import Curve
from ..toolpath import ToolPath
from .path import Channel, sided


def orientation_channel(curve, knots) -> Channel:
    """The curve's orientation as a channel: its world angular velocity and acceleration per
    unit of its parameter, checked for shape and finiteness. A :class:`quatplan.Curve` is asked
    on explicit segments (one call per evaluation); anything else through
    ``curve(s, order, frame="world", side=...)``."""

    def checked(out, s, order):
        out = np.asarray(out, dtype=float)
        if out.shape != s.shape + (3,):
            raise ValueError(
                f"Expected curve(s, {order}) to return shape {s.shape + (3,)}, got {out.shape}"
            )
        if not np.isfinite(out).all():
            raise ValueError(f"curve(s, {order}) returned NaN or inf")
        return out

    if isinstance(curve, Curve):
        width = np.diff(knots)

        def rates(s, seg, order):
            h = np.clip((s - knots[seg]) / width[seg], 0.0, 1.0)
            return checked(curve.on_segments(seg, h, order, "world"), s, order)

        def both(s, seg):
            h = np.clip((s - knots[seg]) / width[seg], 0.0, 1.0)
            w, a = curve.rates_on_segments(seg, h, "world")
            return checked(w, s, 1), checked(a, s, 2)

        return Channel("orientation", rates, 1.0, both)

    def call(s, order, side):
        try:
            out = curve(s, order, frame="world", side=side)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"curve(s, {order}) failed on the timing grid: {exc}") from None
        return checked(out, s, order)

    return Channel("orientation", sided(call, knots), 1.0)


def position_channel(path: ToolPath, knots, scale: float) -> Channel:
    """A tool path's position as a channel: its velocity and acceleration per unit of the
    parameter, ``scale`` length units to a radian in the path's metric."""
    width = np.diff(knots)

    def rates(s, seg, order):
        h = np.clip((s - knots[seg]) / width[seg], 0.0, 1.0)
        return path.on_segments(seg, h, order)

    def both(s, seg):
        return rates(s, seg, 1), rates(s, seg, 2)

    return Channel("position", rates, scale, both)
