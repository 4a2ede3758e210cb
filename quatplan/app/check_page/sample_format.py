"""The columns and cells of a samples file (``check --samples``, ``--samples-format``): a pose
format of :data:`quatplan.POSE_FORMATS` (:func:`sample_columns`, :func:`sample_values`), or
:data:`RATES`, the rates beside the quaternion."""

from __future__ import annotations

import numpy as np

from ...validation import ANGLE_UNITS

SAMPLE_COLUMNS = (
    "t_s",
    "w",
    "x",
    "y",
    "z",
    "wx_rad_s",
    "wy_rad_s",
    "wz_rad_s",
    "ax_rad_s2",
    "ay_rad_s2",
    "az_rad_s2",
)
#: ``check --samples-format``: a pose format of :data:`quatplan.POSE_FORMATS` (the input's by
#: default), or this: :data:`SAMPLE_COLUMNS`, the rates beside the quaternion.
RATES = "rates"
#: Formats whose header is written in capitals, as their controllers write it.
_UPPER_CASE = ("kuka", "fanuc")


def sample_formats() -> tuple:
    """What ``check --samples-format`` takes: every pose format, then :data:`RATES`."""
    from ...poses_io import POSE_FORMATS

    return (*POSE_FORMATS, RATES)


def sample_columns(
    format: str = RATES,
    positions: bool = False,
    angle_unit: str = "rad",
    length_unit: str | None = None,
) -> tuple:
    """The header of a samples file (:func:`~quatplan.app.check_page.write_samples`).

    Parameters
    ----------
    format : str
        A pose format: ``t_s``, then ``x, y, z`` with ``positions``, then the format's
        documented columns (``t_s,X,Y,Z,A,B,C`` for ``"kuka"``, ``t_s,x,y,z,q1,q2,q3,q4`` for
        ``"abb"``; ``"quaternion"`` is ``w,x,y,z``, or ``qw,qx,qy,qz`` beside a position, so
        that the file reads back). :data:`RATES`: :data:`SAMPLE_COLUMNS`, their rates named in
        ``angle_unit`` (``wx_deg_s``, ``ax_deg_s2``), then with ``positions``
        ``x_<unit>, y_<unit>, z_<unit>`` and the TCP's linear velocity and acceleration
        ``vx_<unit>_s .. az_<unit>_s2`` (after the others, so that the rate columns keep
        their places).
    positions : bool
        Whether the samples carry positions.
    angle_unit : {"rad", "deg"}
        The unit of the rate columns of :data:`RATES` (the pose formats keep their own units).
    length_unit : {"mm", "m"}, optional
        The unit of the positions, named in the :data:`RATES` header.
    """
    from ...poses_io import POSITION_COLUMNS, format_columns

    if format == RATES:
        rates = tuple(c.replace("_rad_", f"_{angle_unit}_") for c in SAMPLE_COLUMNS)
        if not positions:
            return rates
        return (
            rates
            + tuple(f"{c}_{length_unit}" for c in POSITION_COLUMNS)
            + tuple(
                f"{k}{c}_{length_unit}_{per}"
                for k, per in (("v", "s"), ("a", "s2"))
                for c in POSITION_COLUMNS
            )
        )
    cols = format_columns(format, positions)
    if format in _UPPER_CASE:
        cols = tuple(c.upper() for c in cols)
    return ("t_s",) + cols


def sample_values(q, format: str, positions=None, rates=None, angle_unit: str = "rad"):
    """The cells (n, k) of samples in ``format`` (:func:`sample_columns`, without ``t_s``):
    ``positions`` (n, 3) or None as they are; ``q`` (n, 4) through
    :func:`quatplan.poses_io.format_from_keys` for a pose format; for :data:`RATES` the
    quaternion, ``rates`` = (angular velocity, acceleration (rad), linear velocity,
    acceleration) with the angular ones in ``angle_unit``, then the positions and the linear
    rates."""
    from ...poses_io import format_from_keys

    if format == RATES:
        scale = ANGLE_UNITS[angle_unit]
        parts = [q, scale * rates[0], scale * rates[1]]
        linear = [] if positions is None else [positions, rates[2], rates[3]]
        return np.column_stack(parts + linear)
    return np.column_stack(
        ([] if positions is None else [positions]) + [format_from_keys(q, format)]
    )


def shortest(values: np.ndarray) -> np.ndarray:
    """Each number in the fewest digits that read back to it (15, else 17): 0.04, not
    0.040000000000000001."""
    out = np.char.mod("%.15g", values)
    long = out.astype(float) != values
    if long.any():
        out = out.astype("<U25")
        out[long] = np.char.mod("%.17g", values[long])
    return out
