"""Key poses in the file formats robot users paste, for ``python -m quatplan check``.

A pose file is CSV text: a header row naming the columns, then one key pose per row. Lines
that are blank or start with ``#`` are skipped; line numbers in messages are those of the file.
The orientation columns decide the format (or ``--format NAME`` / ``format=`` names it):

============  ===============================  =======  ======  ==================================
format        columns (documented order)       units    x,y,z   convention
============  ===============================  =======  ======  ==================================
quaternion    ``w,x,y,z`` or ``qw,qx,qy,qz``   --       m (not  unit quaternion, scalar ``w``; any
                                                        beside  column order, so ROS's ``x,y,z,w``
                                                        w,x,y,z reads too
abb           ``q1,q2,q3,q4``                  --       mm      ABB RAPID ``orient``: q1..q4 =
                                                                w,x,y,z
axis-angle    ``axis_x,axis_y,axis_z,          degrees  m       rotation by ``angle_deg`` about the
              angle_deg``                                       axis (any length but zero)
rotvec        ``rx,ry,rz``                     radians  m       rotation vector = unit axis * angle
                                                                (Universal Robots)
kuka          ``a,b,c``                        degrees  mm      R = Rz(A) Ry(B) Rx(C): intrinsic
                                                                Z-Y'-X'' (= extrinsic: C about
                                                                fixed x, then B about fixed y, then
                                                                A about fixed z)
fanuc         ``w,p,r``                        degrees  mm      R = Rz(R) Ry(P) Rx(W): extrinsic
                                                                x-y-z (W about fixed x first; =
                                                                intrinsic Z-Y'-X'' with R, P, W)
staubli       ``rx,ry,rz``                     degrees  mm      R = Rx(rx) Ry(ry) Rz(rz): intrinsic
                                                                X-Y'-Z'' (= extrinsic: rz about
                                                                fixed z, then ry about fixed y,
                                                                then rx about x)
rpy           ``roll,pitch,yaw``               radians  m       R = Rz(yaw) Ry(pitch) Rx(roll):
                                                                extrinsic x-y-z (ROS, tf2
                                                                ``setRPY``)
============  ===============================  =======  ======  ==================================

The ``x,y,z`` column is the default unit of the position columns (what the robot writes;
:data:`DEFAULT_LENGTH_UNITS`); ``read_poses(length_unit="m")`` (``check --length-unit m``) names
another. The unit only labels the positions: they are returned as written, never converted.

``R = Rz(A) Ry(B) Rx(C)`` is a product of rotation matrices acting on column vectors (``v' = R
v``), with ``Rz(A)`` the right-handed rotation by A about z. All conversions are done by
:class:`scipy.spatial.transform.Rotation` (``from_euler`` with ``"ZYX"`` for kuka, ``"xyz"``
for fanuc and rpy, ``"XYZ"`` for staubli; ``from_rotvec`` for rotvec and axis-angle).

Header rules
------------
- Column names are case-insensitive, surrounding whitespace is ignored, columns may come in any
  order. Cells may be quoted (``"0.5"``); cells are separated by commas only. Excel's
  ``sep=,`` line before the header is skipped (another separator is refused, and so is a KUKA
  controller file, ``.dat``/``.src``, named as such).
- An optional ``time`` column holds the key times (finite, strictly increasing).
- Position columns ``x, y, z`` are allowed beside every format except the quaternion written
  ``w,x,y,z`` (where x, y, z are the quaternion), and read as :attr:`Poses.positions` when all
  three are there. So ``w,x,y,z`` is a quaternion, ``x,y,z,a,b,c`` is kuka with a position,
  ``x,y,z,qw,qx,qy,qz`` a quaternion with a position, ``w,p,r`` fanuc. Some of them only
  (``a,b,c,x``) still read, as files did before positions were read: their cells must hold
  finite numbers, they give no position (``positions`` None) and are named in
  :attr:`Poses.partial_position` (``check`` says so).
- Without a format named, the header must fit exactly one format: its orientation columns, and
  nothing but ``time`` and position columns besides. ``rx,ry,rz`` fits both rotvec and staubli
  and is refused with both candidates; a header that fits none is refused with the closest
  formats and the list of all formats.
- With a format named, its columns must be present (the message names the missing ones); other
  columns are then ignored without being read.

Refusals
--------
Every problem raises :class:`PosesError` (a ``ValueError``) whose message starts with the file
as given and, where there is one, the line: ``poses.csv line 7: column b: 'abc' is not a
number``. Refused are: a file that cannot be read, is over :data:`MAX_FILE_BYTES`, is not text
or whose text encoding cannot be told (UTF-8, with or without byte-order mark, and UTF-16/32
with a byte-order mark are read directly; other encodings are detected with charset-normalizer);
an empty file, only a header, fewer than 2 poses or more than :data:`MAX_POSES`; a line over
:data:`MAX_LINE_CHARS` characters; a row with more cells than the header (a decimal comma,
``45,5``, splits a number in two) or fewer; an empty cell, a cell that is not a plain decimal
number or not finite (``nan``, ``inf``, ``1e999``), a cell over :data:`MAX_CELL_CHARS`
characters; a zero axis; a zero quaternion (ROS's default ``(0, 0, 0, 0)``); a quaternion off
unit norm by more than :data:`quatplan.UNIT_NORM_TOL` unless ``normalize=True``; times that do
not increase or whose span overflows. Huge values do not overflow: quaternions and axes are
scaled before the norm, rotation vectors and axis angles are reduced (modulo 4 pi, 720 deg)
before scipy sees them.
"""

from __future__ import annotations

import codecs
import contextlib
import csv
import math
import os
import re
from array import array
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .validation import UNIT_NORM_TOL, ZERO_NORM_TOL, as_float_array, check_quaternion

#: Files larger than this (bytes) are refused before reading.
MAX_FILE_BYTES = 200_000_000
#: Lines longer than this (characters) are refused before they are split into cells.
MAX_LINE_CHARS = 4096
#: Cells longer than this (characters, after stripping whitespace) are refused, not parsed.
MAX_CELL_CHARS = 64
#: At most this many poses are read from one file (the reader keeps 8 bytes per cell read).
MAX_POSES = 1_000_000

TIME_COLUMN = "time"
#: Headers read as the time column, with the unit they name (seconds without one; ROS's
#: ``%time``, from ``rostopic echo -p``, is in nanoseconds): ``t``, ``time``, ``timestamp``,
#: ``stamp``, each optionally with ``[s]``, ``(ms)``, ``_us``, ...
_TIME_HEADER = re.compile(
    r"(%time|time|t|timestamp|stamp)"
    r"(?:\s*[\[(]\s*(s|sec|ms|us|\u00b5s|ns)\s*[\])]|_(s|sec|ms|us|ns))?"
)
#: Seconds per unit of a time header.
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e3, "us": 1e6, "\u00b5s": 1e6, "ns": 1e9}
POSITION_COLUMNS = ("x", "y", "z")


@dataclass(frozen=True)
class _Format:
    name: str
    columns: tuple  # the documented column order (what keys_from_format takes)
    alternatives: tuple  # other spellings of the same columns, in the same order
    position: bool  # x, y, z position columns may sit beside (not for w,x,y,z)
    description: str
    length_unit: str  # the unit of its x, y, z unless read_poses(length_unit=) says

    def variants(self):
        """(columns, position allowed) for each spelling of the columns."""
        out = [(self.columns, self.position)]
        out += [(alt, True) for alt in self.alternatives]
        return out


_FORMATS = {
    f.name: f
    for f in (
        _Format(
            "quaternion",
            ("w", "x", "y", "z"),
            (("qw", "qx", "qy", "qz"),),
            False,
            "w,x,y,z (or qw,qx,qy,qz), any column order: unit quaternion, scalar w "
            "(ROS's x,y,z,w order reads too)",
            "m",
        ),
        _Format(
            "abb",
            ("q1", "q2", "q3", "q4"),
            (),
            True,
            "q1,q2,q3,q4 = w,x,y,z: ABB RAPID orient, unit quaternion",
            "mm",
        ),
        _Format(
            "axis-angle",
            ("axis_x", "axis_y", "axis_z", "angle_deg"),
            (),
            True,
            "axis_x,axis_y,axis_z,angle_deg: rotation axis (not zero) and angle in degrees",
            "m",
        ),
        _Format(
            "rotvec",
            ("rx", "ry", "rz"),
            (),
            True,
            "rx,ry,rz in radians: rotation vector, unit axis times angle (Universal Robots)",
            "m",
        ),
        _Format(
            "kuka",
            ("a", "b", "c"),
            (),
            True,
            "a,b,c in degrees: R = Rz(A) Ry(B) Rx(C), intrinsic Z-Y'-X''",
            "mm",
        ),
        _Format(
            "fanuc",
            ("w", "p", "r"),
            (),
            True,
            "w,p,r in degrees: R = Rz(R) Ry(P) Rx(W), extrinsic x-y-z",
            "mm",
        ),
        _Format(
            "staubli",
            ("rx", "ry", "rz"),
            (),
            True,
            "rx,ry,rz in degrees: R = Rx(rx) Ry(ry) Rz(rz), intrinsic X-Y'-Z''",
            "mm",
        ),
        _Format(
            "rpy",
            ("roll", "pitch", "yaw"),
            (),
            True,
            "roll,pitch,yaw in radians: R = Rz(yaw) Ry(pitch) Rx(roll), extrinsic x-y-z (ROS)",
            "m",
        ),
    )
}

#: The pose formats: name -> description (columns, units, convention). Read-only.
POSE_FORMATS = MappingProxyType({name: f.description for name, f in _FORMATS.items()})
#: The units a position may be read in (``read_poses(length_unit=)``, ``check --length-unit``).
LENGTH_UNITS = ("mm", "m")
#: The unit of each format's ``x, y, z`` unless another is named: what the robot writes
#: (KUKA, ABB, FANUC, Staubli: mm; Universal Robots, ROS: m; m for the plain formats). Read-only.
DEFAULT_LENGTH_UNITS = MappingProxyType({name: f.length_unit for name, f in _FORMATS.items()})

# scipy's from_euler: upper case = intrinsic (rotating axes), lower case = extrinsic (fixed).
# "ZYX" with (A, B, C) is Rz(A) Ry(B) Rx(C); "xyz" with (W, P, R) is Rz(R) Ry(P) Rx(W);
# "XYZ" with (rx, ry, rz) is Rx(rx) Ry(ry) Rz(rz).
_EULER = {
    "kuka": ("ZYX", True),
    "fanuc": ("xyz", True),
    "staubli": ("XYZ", True),
    "rpy": ("xyz", False),
}

# A plain decimal number, ASCII only (float() would also take '1_0', ' 1', full-width digits).
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
# Control characters that do not belong in a text file (tab, LF and CR do).
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x0c\x0e-\x1f\x7f-\x9f\u2028\u2029]")


class PosesError(ValueError):
    """Bad input in a poses file; the message names the file, the line and the reason.

    Attributes
    ----------
    path : str
        The file as given.
    line : int or None
        The line of the file (1-based), or None for a problem of the whole file.
    reason : str
        The message without the file and line.
    """

    def __init__(self, path, line, reason):
        self.path, self.line, self.reason = path, line, reason
        where = f"{path}" if line is None else f"{path} line {line}"
        super().__init__(f"{where}: {reason}")


class TooManyPosesError(PosesError):
    """More poses in the file than ``read_poses(max_poses=...)`` allows; ``bound`` is that
    number (the command line names its option for it)."""

    def __init__(self, path, line, bound):
        self.bound = bound
        super().__init__(path, line, f"more than {bound:,} poses (max_poses); not read")


@dataclass(frozen=True, eq=False)
class Poses:
    """Key poses read from a file by :func:`read_poses`.

    Attributes
    ----------
    keys : ndarray, shape (n, 4)
        Unit quaternions ``(w, x, y, z)``, one per pose, read-only.
    times : ndarray, shape (n,), or None
        The ``time`` column (strictly increasing), read-only, or None without one.
    format : str
        The format the file was read as, a key of :data:`POSE_FORMATS`.
    lines : ndarray of int, shape (n,)
        The line of the file (1-based) of each pose, read-only.
    source : str or path-like
        The path as given to :func:`read_poses`.
    encoding : str
        The text encoding the file was decoded with (``"utf-8"`` for most files).
    time_column : str or None
        The header of the time column as the file spells it (``t [ms]``, ``timestamp``, ...).
    time_unit : str
        The unit that header names (``"s"`` without one; ``"ns"`` for ROS's ``%time``);
        ``times`` are in seconds whatever it is.
    ignored : tuple of str
        Columns of the file that a forced ``format`` does not read.
    positions : ndarray, shape (n, 3), or None
        The ``x, y, z`` columns (float64, read-only) in the file's own length unit, not
        converted; None when the file has not all three of them.
    length_unit : str or None
        The unit of ``positions``: ``"mm"`` or ``"m"`` (the format's default,
        :data:`DEFAULT_LENGTH_UNITS`, unless ``read_poses(length_unit=)`` named one); None
        without positions.
    partial_position : tuple of str
        Position columns of the file (lower case) that were checked as numbers but are
        no position, since a position needs all of ``x, y, z``: ``("x",)`` for ``a,b,c,x``.
    """

    keys: np.ndarray
    times: np.ndarray | None
    format: str
    lines: np.ndarray
    source: object
    encoding: str = "utf-8"
    time_column: str | None = None
    time_unit: str = "s"
    ignored: tuple = ()
    positions: np.ndarray | None = None
    length_unit: str | None = None
    partial_position: tuple = ()

    def __len__(self) -> int:
        return len(self.keys)


class _RowError(Exception):
    """A conversion problem in row ``index`` of a values array (internal)."""

    def __init__(self, index, reason):
        super().__init__(reason)
        self.index, self.reason = index, reason


# --------------------------------------------------------------------------------------------
# Conversions (vectorised; rows are (n, k) arrays in a format's documented column order).
# --------------------------------------------------------------------------------------------


def _scaled_norm(v):
    """(m, s) with ``||v|| = m * s`` and ``v / m`` of norm ``s``: no overflow, no underflow."""
    m = np.max(np.abs(v), axis=-1)
    safe = np.where(m > 0, m, 1.0)
    s = np.linalg.norm(v / safe[:, None], axis=-1)
    return m, s, safe


def _quaternions(q, normalize):
    m, s, safe = _scaled_norm(q)
    with np.errstate(over="ignore"):
        n = m * s  # inf only beyond 1.8e308: still not 1
    zero = n < ZERO_NORM_TOL
    if zero.any():
        i = int(np.argmax(zero))
        raise _RowError(
            i,
            "zero quaternion (0, 0, 0, 0): it has no rotation (an orientation "
            "never set, such as ROS's default message?)"
            if m[i] == 0
            else f"zero quaternion: its norm {n[i]:.3g} is below {ZERO_NORM_TOL:g}",
        )
    off = np.abs(n - 1.0) > UNIT_NORM_TOL
    if off.any() and not normalize:
        i = int(np.argmax(off))
        shown = f"{n[i]:.7g}" if math.isfinite(n[i]) else "over 1.8e308"
        raise _RowError(
            i,
            f"quaternion norm {shown}, not 1 (tolerance {UNIT_NORM_TOL:g}); "
            "pass --normalize (normalize=True) to accept values rounded in print",
        )
    return q / safe[:, None] / s[:, None]


def _unit_axes(axis):
    m, s, safe = _scaled_norm(axis)
    with np.errstate(over="ignore"):
        n = m * s
    zero = n < ZERO_NORM_TOL
    if zero.any():
        i = int(np.argmax(zero))
        raise _RowError(i, "zero rotation axis; an axis needs a direction")
    return axis / safe[:, None] / s[:, None]


def _rotvecs_reduced(v):
    """Rotation vectors with the same rotation and angle in [0, 4 pi): no overflow in scipy."""
    m, s, safe = _scaled_norm(v)
    with np.errstate(over="ignore"):
        angle = m * s
    bad = ~np.isfinite(angle)
    if bad.any():
        raise _RowError(
            int(np.argmax(bad)),
            "the rotation vector is too long: its length overflows (over 1.8e308)",
        )
    unit = v / safe[:, None] / np.where(s > 0, s, 1.0)[:, None]
    return unit * np.fmod(angle, 4 * np.pi)[:, None]


def _convert(name, values, normalize):
    """Unit quaternions (n, 4) from the rows (n, k) of format ``name``; raises _RowError."""
    from scipy.spatial.transform import Rotation

    if name in ("quaternion", "abb"):
        return _quaternions(values, normalize)
    if name == "axis-angle":
        axes = _unit_axes(values[:, :3])
        angles = np.radians(np.fmod(values[:, 3], 720.0))
        rot = Rotation.from_rotvec(axes * angles[:, None])
    elif name == "rotvec":
        rot = Rotation.from_rotvec(_rotvecs_reduced(values))
    else:
        seq, degrees = _EULER[name]
        rot = Rotation.from_euler(seq, values, degrees=degrees)
    return np.asarray(rot.as_quat(scalar_first=True), dtype=np.float64).reshape(-1, 4)


def _convert_checked(name, values, normalize):
    """:func:`_convert` that turns any numpy/scipy failure into a _RowError of its row."""
    if len(values) == 0:
        return np.zeros((0, 4))
    try:
        with np.errstate(all="ignore"):
            keys = _convert(name, values, normalize)
    except _RowError:
        raise
    except Exception as exc:  # noqa: BLE001 - any library failure must name its row
        for i in range(len(values)):  # slow path, only after a failure: find the row
            try:
                with np.errstate(all="ignore"):
                    _convert(name, values[i : i + 1], normalize)
            except _RowError as row:
                raise _RowError(i, row.reason) from None
            except Exception as one:  # noqa: BLE001
                raise _RowError(i, f"cannot convert the {name} values: {one}") from None
        raise _RowError(0, f"cannot convert the {name} values: {exc}") from None
    n = np.linalg.norm(keys, axis=-1)
    bad = ~(np.isfinite(keys).all(axis=-1) & (np.abs(n - 1.0) <= 1e-9))
    if bad.any():
        raise _RowError(
            int(np.argmax(bad)),
            f"the {name} values do not give a rotation (the conversion is not a unit quaternion)",
        )
    return keys


def _check_format_name(format, argument="format"):
    if not isinstance(format, str) or format not in _FORMATS:
        raise ValueError(f"Expected {argument} to be one of {', '.join(_FORMATS)}, got {format!r}")
    return _FORMATS[format]


def keys_from_format(values, format, normalize: bool = False) -> np.ndarray:
    """Unit quaternions from rows of a pose format's columns (the Euler helper).

    Parameters
    ----------
    values : array-like, shape (..., k)
        The format's columns in its documented order (see :data:`POSE_FORMATS` and the module
        docstring), in its units: ``(w, x, y, z)`` for ``"quaternion"``, ``(q1, q2, q3, q4)``
        for ``"abb"``, ``(axis_x, axis_y, axis_z, angle_deg)`` for ``"axis-angle"``,
        ``(rx, ry, rz)`` radians for ``"rotvec"``, ``(a, b, c)`` degrees for ``"kuka"``,
        ``(w, p, r)`` degrees for ``"fanuc"``, ``(rx, ry, rz)`` degrees for ``"staubli"``,
        ``(roll, pitch, yaw)`` radians for ``"rpy"``.
    format : str
        A key of :data:`POSE_FORMATS`.
    normalize : bool
        For ``"quaternion"`` and ``"abb"``: accept quaternions off unit norm by more than
        :data:`quatplan.UNIT_NORM_TOL` and normalise them. No effect on the other formats.

    Returns
    -------
    keys : ndarray, shape (..., 4)
        Unit quaternions ``(w, x, y, z)``. The sign is the input's for the quaternion formats
        and scipy's otherwise (``q`` and ``-q`` are the same rotation).

    Raises
    ------
    ValueError
        Naming ``values`` and the index of the row: an unknown format, a wrong last axis, NaN
        or inf, a zero axis, a zero or (without ``normalize``) non-unit quaternion.

    Examples
    --------
    >>> keys_from_format([[90, 0, 0]], "kuka").round(4)          # A = 90 deg: about z
    array([[0.7071, 0.    , 0.    , 0.7071]])
    >>> keys_from_format([0, 0, 3.141592653589793], "rotvec").round(4)
    array([0., 0., 0., 1.])
    """
    spec = _check_format_name(format)
    if not isinstance(normalize, (bool, np.bool_)):
        raise ValueError(f"Expected normalize to be True or False, got {normalize!r}")
    arr = as_float_array(values, "values", last=len(spec.columns))
    flat = arr.reshape(-1, len(spec.columns))
    try:
        keys = _convert_checked(spec.name, flat, bool(normalize))
    except _RowError as exc:
        where = (
            ""
            if arr.ndim == 1
            else "["
            + ", ".join(str(int(i)) for i in np.unravel_index(exc.index, arr.shape[:-1]))
            + "]"
        )
        raise ValueError(
            f"values{where} ({spec.name}: {','.join(spec.columns)}): {exc.reason}"
        ) from None
    return keys.reshape(arr.shape[:-1] + (4,))


#: The Euler formats as extrinsic Tait-Bryan axes (0 = x) and whether their angles are in the
#: reverse order: intrinsic "ZYX" (A, B, C) is extrinsic x-y-z with (C, B, A).
_TAIT_BRYAN = {"ZYX": ((0, 1, 2), True), "xyz": ((0, 1, 2), False), "XYZ": ((2, 1, 0), True)}


def _tait_bryan(q, seq):
    """Angles (n, 3), radians, of unit quaternions (n, 4) ``(w, x, y, z)`` for a scipy Euler
    sequence of :data:`_TAIT_BRYAN`: scipy's half-sum / half-difference formula with no
    gimbal-lock case, so near the lock the ill-determined combination of the outer angles
    (error about eps over the distance to the lock) moves the rotation only by rounding."""
    (i, j, k), reverse = _TAIT_BRYAN[seq]
    v = q[:, 1:]
    sign = (i - j) * (j - k) * (k - i) // 2
    a = q[:, 0] - v[:, j]
    b = v[:, i] + sign * v[:, k]
    c = v[:, j] + q[:, 0]
    d = sign * v[:, k] - v[:, i]
    middle = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b)) - np.pi / 2
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    out = np.column_stack([half_sum - half_diff, middle, sign * (half_sum + half_diff)])
    out[:, [0, 2]] = (out[:, [0, 2]] + np.pi) % (2 * np.pi) - np.pi
    return out[:, ::-1] if reverse else out


def format_from_keys(q, format) -> np.ndarray:
    """Rows of a pose format's columns from unit quaternions: the inverse of
    :func:`keys_from_format`.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Unit quaternions ``(w, x, y, z)``.
    format : str
        A key of :data:`POSE_FORMATS`.

    Returns
    -------
    values : ndarray, shape (..., k)
        The format's columns in its documented order and units (degrees or radians as the
        format defines them). ``"quaternion"`` and ``"abb"``: ``q`` itself (renormalised),
        its sign kept (a motion's samples stay continuous). ``"rotvec"``: scipy's rotation
        vector, angle in [0, pi]. ``"axis-angle"``: its unit axis and angle in degrees,
        [0, 180]; the identity gets the axis (1, 0, 0) (the reader needs an axis). Euler
        formats: scipy's canonical
        range, the first and last angle in [-180, 180) (radians for ``"rpy"``: [-pi, pi)), the
        middle one in [-90, 90], by scipy's quaternion formula (Bernardes and Viollet 2022)
        but without its gimbal-lock threshold: scipy's ``as_euler`` sets the last angle to 0
        within 1e-7 rad of the lock (middle angle +-90 deg) and so misses the rotation by up
        to about 1e-7 rad there; here every rotation is kept to rounding. At the lock itself
        the turn about the common axis is split between the first and last angle as the
        formula gives (any split is the same rotation).

    Raises
    ------
    ValueError
        Naming ``q``: an unknown format, a wrong last axis, NaN or inf, zero or not unit norm.

    Examples
    --------
    >>> format_from_keys([0.7071067811865476, 0, 0, 0.7071067811865476], "kuka").round(9)
    array([90.,  0.,  0.])
    >>> format_from_keys([1.0, 0, 0, 0], "axis-angle")
    array([1., 0., 0., 0.])
    """
    from scipy.spatial.transform import Rotation

    spec = _check_format_name(format)
    arr = check_quaternion(q, "q")
    flat = arr.reshape(-1, 4)
    if spec.name in ("quaternion", "abb"):
        out = flat.copy()
    else:
        rot = Rotation.from_quat(flat, scalar_first=True)
        if spec.name in ("rotvec", "axis-angle"):
            out = rot.as_rotvec()
            if spec.name == "axis-angle":
                angle = np.linalg.norm(out, axis=-1)
                axis = np.where(
                    angle[:, None] > 0,
                    out / np.where(angle > 0, angle, 1.0)[:, None],
                    np.array([1.0, 0.0, 0.0]),
                )
                # degrees(pi) is 180.00000000000003: kept within [0, 180]
                out = np.column_stack([axis, np.minimum(np.degrees(angle), 180.0)])
        else:
            seq, degrees = _EULER[spec.name]
            out = _tait_bryan(flat, seq)
            if degrees:
                out = np.degrees(out)
    return np.asarray(out, dtype=np.float64).reshape(arr.shape[:-1] + (len(spec.columns),))


def to_scipy(q, normalize: bool = False):
    """A :class:`scipy.spatial.transform.Rotation` from quaternions ``(w, x, y, z)``.

    Parameters
    ----------
    q : array-like, shape (..., 4)
        Scalar-first unit quaternions (quatplan's convention; scipy's default is scalar-last).
    normalize : bool
        Accept and normalise quaternions off unit norm by more than
        :data:`quatplan.UNIT_NORM_TOL`.

    Returns
    -------
    rotation : scipy.spatial.transform.Rotation
        One rotation for shape (4,), a batch of shape ``q.shape[:-1]`` otherwise.

    Raises
    ------
    ValueError
        Naming ``q`` and the index: wrong shape, NaN or inf, zero, or not unit norm.

    Examples
    --------
    >>> to_scipy([0.7071067811865476, 0, 0, 0.7071067811865476]).as_rotvec().round(4)
    array([0.    , 0.    , 1.5708])
    """
    from scipy.spatial.transform import Rotation

    arr = check_quaternion(q, "q", normalize=normalize)
    return Rotation.from_quat(arr, scalar_first=True)


def from_scipy(rotation) -> np.ndarray:
    """Quaternions ``(w, x, y, z)`` of a :class:`scipy.spatial.transform.Rotation`.

    Parameters
    ----------
    rotation : scipy.spatial.transform.Rotation
        One rotation or a batch.

    Returns
    -------
    q : ndarray, shape (4,) or rotation.shape + (4,)
        Scalar-first unit quaternions, with scipy's sign (not made canonical).

    Raises
    ------
    ValueError
        If ``rotation`` is not a scipy ``Rotation``.

    Examples
    --------
    >>> from scipy.spatial.transform import Rotation
    >>> from_scipy(Rotation.from_euler("z", 90, degrees=True)).round(4)
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    from scipy.spatial.transform import Rotation

    if not isinstance(rotation, Rotation):
        raise ValueError(
            "Expected rotation to be a scipy.spatial.transform.Rotation, got "
            f"{type(rotation).__name__}"
        )
    return np.array(rotation.as_quat(scalar_first=True), dtype=np.float64)


# --------------------------------------------------------------------------------------------
# Reading a file: bytes -> text -> header -> cells -> keys.
# --------------------------------------------------------------------------------------------


def _read_bytes(path, source):
    try:
        with open(path, "rb", buffering=0) as f:
            size = os.fstat(f.fileno()).st_size
            if size > MAX_FILE_BYTES:
                raise PosesError(
                    source,
                    None,
                    f"the file has {size:,} bytes, more than the "
                    f"limit of {MAX_FILE_BYTES:,}; not read",
                )
            # A regular file is read in one call of exactly its size (no over-allocation),
            # then in chunks if it grew or reports no size (pipes, devices): never the whole
            # limit at once, and never more than MAX_FILE_BYTES + 1 bytes.
            chunks, total = [], 0
            if size > 0:
                chunks.append(f.read(size))
                total = len(chunks[0])
            while total <= MAX_FILE_BYTES:
                chunk = f.read(
                    1 if size > 0 and total == size else min(1 << 20, MAX_FILE_BYTES + 1 - total)
                )
                if not chunk:
                    break
                chunks.append(chunk)
                total += len(chunk)
            data = chunks[0] if len(chunks) == 1 else b"".join(chunks)
    except OSError as exc:
        raise PosesError(source, None, f"cannot read: {exc.strerror or exc}") from None
    except ValueError as exc:  # e.g. a NUL character in the path
        raise PosesError(source, None, f"cannot read: {exc}") from None
    if len(data) > MAX_FILE_BYTES:
        raise PosesError(
            source, None, f"the file has more than {MAX_FILE_BYTES:,} bytes, the limit; not read"
        )
    return data


def _lines(text):
    """(line number, text or None if longer than MAX_LINE_CHARS, length) of each line.

    Lines end at LF, CR LF or CR, as in the file; no copy of the whole text is made when it
    has no CR.
    """
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    start, end_all, lineno = 0, len(text), 0
    while start < end_all:
        end = text.find("\n", start)
        if end < 0:
            end = end_all
        lineno += 1
        length = end - start
        yield lineno, (text[start:end] if length <= MAX_LINE_CHARS else None), length
        start = end + 1


def _line_of(text, pos):
    """The 1-based line of character ``pos`` (lines end at LF, CR LF or CR)."""
    head = text[:pos]
    return head.count("\n") + head.count("\r") - head.count("\r\n") + 1


#: Bytes of latin-1 and cp1252 alike that robot exports have in headers and comments: the
#: degree sign, micro, squared, cubed, plus-minus, middle dot, and the German and French
#: letters of both encodings' common part (the same bytes in cp1250 too).
_WESTERN = frozenset(
    "\u00b0\u00b5\u00b2\u00b3\u00b1\u00b7\u00e4\u00f6\u00fc\u00c4\u00d6\u00dc"
    "\u00df\u00e9\u00e8\u00e0\u00e7".encode("latin-1")
)


def _decode(data, source):
    """(text, encoding name): UTF-8 (BOM optional), UTF-16/32 with a BOM, else detected."""
    boms = (
        (codecs.BOM_UTF8, "utf-8-sig", "UTF-8"),
        (codecs.BOM_UTF32_LE, "utf-32", "UTF-32"),
        (codecs.BOM_UTF32_BE, "utf-32", "UTF-32"),
        (codecs.BOM_UTF16_LE, "utf-16", "UTF-16"),
        (codecs.BOM_UTF16_BE, "utf-16", "UTF-16"),
    )
    text = encoding = None
    for bom, codec, label in boms:
        if data.startswith(bom):
            body = data[len(bom) :]
            try:
                text, encoding = (
                    body.decode(
                        codec.replace("-sig", "")
                        + (
                            ""
                            if label == "UTF-8"
                            else ("-le" if bom.startswith(b"\xff") else "-be")
                        )
                    ),
                    codec,
                )
            except UnicodeDecodeError as exc:
                good = body[: exc.start].decode(exc.encoding)
                raise PosesError(
                    source,
                    _line_of(good, len(good)),
                    f"starts with a {label} byte-order mark but is not valid "
                    f"{label} (byte {exc.start + len(bom)}: {exc.reason}); save "
                    "it as UTF-8",
                ) from None
            break
    if text is None and b"\x00" not in data:
        with contextlib.suppress(UnicodeDecodeError):  # not UTF-8: detect the encoding below
            text, encoding = data.decode("utf-8"), "utf-8"
    if text is None and b"\x00" not in data and set(data) - set(range(128)) <= _WESTERN:
        # a few degree signs or umlauts in a header or comment are too little text for
        # detection (A\xb0 was read as mac_latin2, "A\u012f"): these bytes are the same
        # characters in latin-1 and cp1252, the encodings of Western European Windows exports
        text, encoding = data.decode("cp1252"), "cp1252"
    if text is None:
        try:
            from charset_normalizer import from_bytes

            best = from_bytes(data).best()
            if best is not None:
                text, encoding = str(best), best.encoding
        except Exception:  # noqa: BLE001 - detection failing is "cannot tell"
            best = None
        if text is None:
            raise PosesError(
                source,
                None,
                "cannot tell the text encoding: it is not UTF-8 and "
                "no other encoding fits (is it a text file?); save "
                "it as UTF-8",
            )
    bad = _CONTROL.search(text)
    if bad:
        raise PosesError(
            source,
            _line_of(text, bad.start()),
            f"control character U+{ord(bad.group()):04X} (read as {encoding}); "
            "this is not a text file of poses",
        )
    return text, encoding


def _cells(line_text, source, lineno):
    """Split one line into cells: commas, with optional double quotes (csv rules; spaces
    around a quoted cell are allowed). A quote left open is refused: cells cannot span lines."""
    if '"' not in line_text:
        return line_text.split(",")
    if line_text.count('"') % 2:
        raise PosesError(
            source,
            lineno,
            "a double quote is not closed on this line; quoted cells must close on their line",
        )
    rows = list(csv.reader([line_text], strict=False, skipinitialspace=True))
    return rows[0] if rows else [""]


def _describe_formats():
    listed = "\n".join(f"  {name}: {text}" for name, text in POSE_FORMATS.items())
    return (
        "The formats (columns in any order; an optional time column; x,y,z position "
        "columns allowed beside all but w,x,y,z):\n" + listed
    )


def _choose_format(names, format, source, lineno, encoding):
    """(format spec, orientation columns, position columns) for a header; or PosesError."""
    have = set(names)
    shown = ",".join(names)
    if format is not None:
        spec = _FORMATS[format]
        best = None
        for cols, pos in spec.variants():
            missing = [c for c in cols if c not in have]
            if not missing:
                position = [c for c in POSITION_COLUMNS if pos and c in have]
                return spec, cols, position
            if best is None or len(missing) < len(best[1]):
                best = (cols, missing)
        cols, missing = best
        raise PosesError(
            source,
            lineno,
            f"format {format} needs the column(s) {','.join(cols)}; missing "
            f"{', '.join(missing)} (the header has {shown})",
        )
    fits = []
    for spec in _FORMATS.values():
        for cols, pos in spec.variants():
            allowed = set(cols) | {TIME_COLUMN} | (set(POSITION_COLUMNS) if pos else set())
            if set(cols) <= have <= allowed:
                fits.append((spec, cols, pos))
    if len(fits) == 1:
        spec, cols, pos = fits[0]
        return spec, cols, [c for c in POSITION_COLUMNS if pos and c in have]
    if len(fits) > 1:
        listed = " and ".join(f"{s.name} ({s.description})" for s, _, _ in fits)
        raise PosesError(
            source,
            lineno,
            f"the header {shown} fits {len(fits)} formats: {listed}; pass "
            + " or ".join(f"--format {s.name}" for s, _, _ in fits)
            + " (format= in Python)",
        )
    # None fits: the closest candidates, with what is missing or extra.
    scored = []
    for spec in _FORMATS.values():
        for cols, pos in spec.variants():
            common = [c for c in cols if c in have]
            if not common:
                continue
            allowed = set(cols) | {TIME_COLUMN} | (set(POSITION_COLUMNS) if pos else set())
            missing = [c for c in cols if c not in have]
            extra = [c for c in names if c not in allowed]
            scored.append(
                (len(missing) + len(extra), -len(common), spec.name, cols, missing, extra)
            )
    scored.sort(key=lambda s: (s[0], s[1]))
    hint = ""
    if len(names) == 1 and any(sep in names[0] for sep in ";\t "):
        hint = (
            " The header is a single cell: cells must be separated by commas, not "
            "semicolons, tabs or spaces."
        )
    hint += _near_miss_hint(names)
    if not encoding.startswith("utf") and any(not n.isascii() for n in names):
        hint += f" (The file was decoded as {encoding}.)"
    if scored:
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
        closest = " Closest: " + ", ".join(parts) + "."
    else:
        closest = ""
    raise PosesError(
        source,
        lineno,
        f"the header {shown} fits no pose format.{closest}{hint} {_describe_formats()}",
    )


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
        for spec in _FORMATS.values():
            for cols, pos in spec.variants():
                allowed = set(cols) | {TIME_COLUMN} | (set(POSITION_COLUMNS) if pos else set())
                have = {TIME_COLUMN if _time_header(n) else n for n in stripped}
                if set(cols) <= have <= allowed and spec.name not in fits:
                    fits.append(spec.name)
        if fits:
            return (
                f" {what[0].upper()}{what[1:]} it reads as {' or '.join(fits)}: rename "
                f"the columns {','.join(stripped)} (the units are the format's: see "
                "below)."
            )
    return ""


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


def read_poses(
    path,
    format: str | None = None,
    normalize: bool = False,
    max_poses: int = MAX_POSES,
    length_unit: str | None = None,
) -> Poses:
    """Read key poses from a CSV file in any of the :data:`POSE_FORMATS`.

    Parameters
    ----------
    path : str or path-like
        The file. Text in UTF-8 (with or without byte-order mark), UTF-16/32 with a byte-order
        mark, or another encoding that charset-normalizer detects.
    format : str, optional
        A key of :data:`POSE_FORMATS`. Default: the one format the header fits (see the module
        docstring; ``rx,ry,rz`` needs ``format="rotvec"`` or ``"staubli"``). With a format
        named, columns that are not its own are ignored.
    normalize : bool
        Accept quaternions (``quaternion``, ``abb``) whose norm is off 1 by more than
        :data:`quatplan.UNIT_NORM_TOL` (values rounded in print) and normalise them.
    max_poses : int
        At most this many poses are read; one more is refused (:class:`TooManyPosesError`) at
        its line, before the rest is read. Default :data:`MAX_POSES`.
    length_unit : {"mm", "m"}, optional
        The unit of the ``x, y, z`` columns; default the format's
        (:data:`DEFAULT_LENGTH_UNITS`). It labels the positions: they are not converted.

    Returns
    -------
    Poses
        ``keys`` (n, 4) unit quaternions ``(w, x, y, z)``, ``times`` (n,) or None, ``format``,
        ``lines`` (the file line of each pose), ``source`` (``path`` as given), ``encoding``,
        ``positions`` (n, 3) or None and their ``length_unit``.

    Raises
    ------
    PosesError
        A ``ValueError`` naming the file, the line and the reason, for every problem listed in
        the module docstring; nothing else escapes for any file content. More than
        ``max_poses`` poses: its subclass :class:`TooManyPosesError`.
    ValueError
        For a bad ``format``, ``normalize`` or ``length_unit`` argument.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "seam.csv"
    >>> _ = path.write_text("# KUKA, mm and degrees\\nX,Y,Z,A,B,C\\n500,0,300,90,0,0\\n"
    ...                     "550,0,300,0,0,90\\n")
    >>> poses = read_poses(path)
    >>> poses.format, poses.lines.tolist(), poses.keys.round(4).tolist()
    ('kuka', [3, 4], [[0.7071, 0.0, 0.0, 0.7071], [0.7071, 0.7071, 0.0, 0.0]])
    >>> poses.positions.tolist(), poses.length_unit
    ([[500.0, 0.0, 300.0], [550.0, 0.0, 300.0]], 'mm')
    >>> import shutil; shutil.rmtree(path.parent)
    """
    if format is not None:
        _check_format_name(format)
    if not isinstance(normalize, (bool, np.bool_)):
        raise ValueError(f"Expected normalize to be True or False, got {normalize!r}")
    if length_unit is not None and (
        not isinstance(length_unit, str) or length_unit not in LENGTH_UNITS
    ):
        raise ValueError(
            f"Expected length_unit to be one of {', '.join(LENGTH_UNITS)} or "
            f"None, got {length_unit!r}"
        )
    try:
        source = os.fspath(path)
    except TypeError:
        raise ValueError(f"Expected path to be a str or path-like, got {path!r}") from None
    if isinstance(source, bytes):
        source = os.fsdecode(source)
    if isinstance(max_poses, bool) or not isinstance(max_poses, (int, np.integer)) or max_poses < 2:
        raise ValueError(f"Expected max_poses to be a whole number >= 2, got {max_poses!r}")
    data = _read_bytes(path, source)
    text, encoding = _decode(data, source)
    return _parse(
        text,
        source,
        format,
        bool(normalize),
        encoding,
        original=path,
        max_poses=int(max_poses),
        length_unit=length_unit,
    )


def _time_header(name):
    """(unit, seconds per unit) if ``name`` (stripped, lower case) names a time column."""
    m = _TIME_HEADER.fullmatch(name)
    if m is None:
        return None
    unit = m.group(2) or m.group(3) or ("ns" if m.group(1) == "%time" else "s")
    return unit, _TIME_UNITS[unit]


def _read_header(cells, format, source, lineno, encoding):
    """(format spec, [(column, cell index)] to read, number of cells, (time header, unit,
    seconds per unit) or None, ignored columns) from the header row."""
    typed = [c.strip() for c in cells]
    names = [c.lower() for c in typed]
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
    if time is not None:
        names[time[0]] = TIME_COLUMN
    seen = {}
    for j, name in enumerate(names):
        if name in seen:
            raise PosesError(
                source,
                lineno,
                f"column {name} appears twice in the header (columns {seen[name] + 1} and {j + 1})",
            )
        seen[name] = j
    spec, cols, position = _choose_format(names, format, source, lineno, encoding)
    read = list(cols) + ([TIME_COLUMN] if TIME_COLUMN in seen else []) + list(position)
    ignored = tuple(typed[j] for j, n in enumerate(names) if n not in read)
    timing = None if time is None else (typed[time[0]], time[1], time[2])
    return spec, [(c, seen[c]) for c in read], len(names), timing, ignored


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


def _parse(
    text, source, format, normalize, encoding, original=None, max_poses=MAX_POSES, length_unit=None
):
    """Poses from decoded text; ``source`` names the file in messages."""
    spec = wanted = None
    width = header_line = 0
    values = array("d")
    lines = array("q")
    for lineno, line_text, length in _lines(text):
        if line_text is None:
            raise PosesError(
                source,
                lineno,
                f"the line has {length:,} characters, more than "
                f"the limit of {MAX_LINE_CHARS:,}; not read",
            )
        stripped = line_text.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if spec is None and _before_header(stripped, source, lineno):
            continue
        cells = _cells(line_text, source, lineno)
        if spec is None:
            spec, wanted, width, timing, ignored = _read_header(
                cells, format, source, lineno, encoding
            )
            header_line = lineno
            continue
        if len(cells) != width:
            raise PosesError(source, lineno, _cell_count_problem(cells, width, header_line))
        if len(lines) >= max_poses:
            raise TooManyPosesError(source, lineno, max_poses)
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
        lines.append(lineno)
    if spec is None:
        what = "is empty" if not text.strip() else "has only comments and blank lines"
        raise PosesError(
            source,
            None,
            f"the file {what}: no header row; expected a header row "
            "naming the columns, then key poses",
        )
    n = len(lines)
    if n == 0:
        raise PosesError(source, header_line, "only a header, no key poses; at least 2 are needed")
    if n < 2:
        raise PosesError(source, lines[0], f"at least 2 key poses are needed, got {n}")
    names = [c for c, _ in wanted]
    arr = np.frombuffer(values, dtype=np.float64).reshape(n, len(names))
    line_arr = np.frombuffer(lines, dtype=np.int64).copy()
    k = len(spec.columns)
    try:
        keys = _convert_checked(spec.name, np.ascontiguousarray(arr[:, :k]), normalize)
    except _RowError as exc:
        raise PosesError(source, int(line_arr[exc.index]), exc.reason) from None
    times = None
    if TIME_COLUMN in names[k:]:
        times = arr[:, k + names[k:].index(TIME_COLUMN)].copy()
        if timing[2] != 1.0:
            times /= timing[2]
        with np.errstate(over="ignore"):
            steps = np.diff(times)
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            j = int(bad[0]) + 1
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
    # a position is x, y and z; fewer were checked as numbers above and are named, not used
    at = [k + j for j, c in enumerate(names[k:]) if c in POSITION_COLUMNS]
    positions = partial = None
    if len(at) == len(POSITION_COLUMNS):
        order = [at[[names[j] for j in at].index(c)] for c in POSITION_COLUMNS]
        positions = arr[:, order].copy()
        positions.setflags(write=False)
    else:
        partial = tuple(names[j] for j in at)
    keys.setflags(write=False)
    line_arr.setflags(write=False)
    return Poses(
        keys=keys,
        times=times,
        format=spec.name,
        lines=line_arr,
        source=source if original is None else original,
        encoding=encoding,
        time_column=None if timing is None else timing[0],
        time_unit="s" if timing is None else timing[1],
        ignored=ignored,
        positions=positions,
        length_unit=None if positions is None else (length_unit or spec.length_unit),
        partial_position=partial or (),
    )
