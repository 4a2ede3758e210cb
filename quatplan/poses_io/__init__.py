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

# The reader by job: _formats (the table above, as data), _units (length and time units),
# _refusals (the limits and the errors), _text (bytes -> text -> lines -> cells), _header (the
# header: the lines before it, its names, its time column), _sniff (the format the header
# fits), _rows (cells -> numbers, the times, the positions), _read (read_poses, the steps in
# order), _convert (rows -> keys) and _write (keys -> rows, the samples written back).
from ._convert import from_scipy, keys_from_format
from ._formats import _EULER as _EULER  # the reader's internals, for tests and the check page
from ._formats import _FORMATS as _FORMATS
from ._formats import POSE_FORMATS, POSITION_COLUMNS, TIME_COLUMN, format_columns
from ._read import Poses, read_poses
from ._refusals import (
    MAX_CELL_CHARS,
    MAX_FILE_BYTES,
    MAX_LINE_CHARS,
    MAX_POSES,
    PosesError,
    TooManyPosesError,
)
from ._units import DEFAULT_LENGTH_UNITS, LENGTH_UNITS
from ._write import format_from_keys, to_scipy

__all__ = [
    "format_columns",
    "DEFAULT_LENGTH_UNITS",
    "LENGTH_UNITS",
    "MAX_CELL_CHARS",
    "MAX_FILE_BYTES",
    "MAX_LINE_CHARS",
    "MAX_POSES",
    "POSE_FORMATS",
    "POSITION_COLUMNS",
    "TIME_COLUMN",
    "Poses",
    "PosesError",
    "TooManyPosesError",
    "format_from_keys",
    "from_scipy",
    "keys_from_format",
    "read_poses",
    "to_scipy",
]
