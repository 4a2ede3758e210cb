"""What a figure draws is the same on any CPU: values on a grid far below a pixel, and axis
limits at round numbers outside the data."""

from __future__ import annotations

import numpy as np

from ..sameness import GRID_BITS


def on_grid(values) -> np.ndarray:
    """Values as they are drawn: rounded to a grid of ``2**-GRID_BITS`` (about 1e-6) of their
    scale, so that the last bits of a computation do not reach a picture.

    numpy computes sines, exponentials and the like with the widest SIMD the CPU has, and the
    last bits differ between CPUs (AVX-512 against AVX2, say). Drawn as they are, those bits
    can move an axis limit and with it a snapped line by a pixel, or store a mathematically
    zero coordinate as 1e-16 in one run and 0 in another. On the grid, values that agree to
    about 1e-10 of their scale are the same numbers: the axis limits, the plotly JSON and
    nearly every pixel come out the same on any CPU (what is left, the report compares within
    a tolerance: :mod:`quatplan.app.sameness`). The grid is 1e-6 of the scale, far below a pixel.

    The scale is the power of two at or above 1.37 times the largest magnitude (exact:
    ``np.frexp``; the factor keeps round values such as 1 and 0.5 away from a change of
    scale). Non-finite values (NaN gaps between pieces) stay as they are.

    Parameters
    ----------
    values : array-like

    Returns
    -------
    ndarray, float64, the shape of ``values``; exactly representable in float32.
    """
    a = np.array(values, dtype=float)
    finite = np.isfinite(a)
    if not finite.any():
        return a
    top = float(np.abs(a[finite]).max())
    if top == 0.0:
        return a
    _, exponent = np.frexp(1.37 * top)  # 1.37 * top < 2**exponent, exactly
    step = np.ldexp(1.0, int(exponent) - GRID_BITS)
    a[finite] = np.round(a[finite] / step) * step + 0.0  # + 0.0: no -0 (its bytes differ)
    return a


def settle_limits(ax, margin: float = 0.05, data=None) -> None:
    """Fix the axis limits of a 2-D ``ax`` to round numbers just outside its data (or
    ``data``, a matplotlib ``Bbox``: the union of the data of axes that share their limits).

    matplotlib's autoscaling puts the limits at the data's extremes plus a margin, to the last
    bit, and the axes' lines and ticks are snapped to pixels from them: a last-bit change of
    the largest value (another CPU) can move a line by a pixel. Here each limit is rounded
    outward to a step of about 1% of the span (1, 2 or 5 times a power of ten), so the limits,
    and everything snapped to them, are the same unless the data move by about that much.
    """
    lim = ax.dataLim if data is None else data
    for (lo, hi), setter in (((lim.x0, lim.x1), ax.set_xlim), ((lim.y0, lim.y1), ax.set_ylim)):
        if not (np.isfinite(lo) and np.isfinite(hi)):
            continue
        span = hi - lo
        if span <= 0:
            span = max(abs(hi), 1.0)
        pad = margin * span
        step = 10.0 ** np.floor(np.log10(span / 100.0))
        step *= next(m for m in (1.0, 2.0, 5.0, 10.0) if span / (step * m) <= 200.0)
        low = np.floor((lo - pad) / step) * step
        high = np.ceil((hi + pad) / step) * step
        setter(float(low) + 0.0, float(high) + 0.0)
