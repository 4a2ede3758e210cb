"""Reading a pose file: :func:`read_poses` and its result, :class:`Poses` (bytes -> text ->
header -> rows -> keys)."""

from __future__ import annotations

import os
from array import array
from dataclasses import dataclass

import numpy as np

from ..validation import check_bool
from ._convert import _convert_checked
from ._formats import _check_format_name
from ._header import _before_header, _read_header
from ._refusals import MAX_LINE_CHARS, MAX_POSES, PosesError, TooManyPosesError, _RowError
from ._rows import _cell_count_problem, _positions, _row_values, _times
from ._text import _cells, _decode, _lines, _read_bytes
from ._units import LENGTH_UNITS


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


def read_poses(
    path: str | os.PathLike[str],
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
    source = _check_arguments(path, format, normalize, max_poses, length_unit)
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


def _check_arguments(path, format, normalize, max_poses, length_unit):
    """:func:`read_poses`'s arguments checked (a ``ValueError`` naming the bad one); returns
    the path as a str, for messages."""
    if format is not None:
        _check_format_name(format)
    check_bool(normalize, "normalize")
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
    return source


def _parse(
    text, source, format, normalize, encoding, original=None, max_poses=MAX_POSES, length_unit=None
):
    """Poses from decoded text; ``source`` names the file in messages."""
    spec, wanted, timing, ignored, values, lines = _table(text, source, format, encoding, max_poses)
    n = len(lines)
    names = [c for c, _ in wanted]
    arr = np.frombuffer(values, dtype=np.float64).reshape(n, len(names))
    line_arr = np.frombuffer(lines, dtype=np.int64).copy()
    k = len(spec.columns)
    try:
        keys = _convert_checked(spec.name, np.ascontiguousarray(arr[:, :k]), normalize)
    except _RowError as exc:
        raise PosesError(source, int(line_arr[exc.index]), exc.reason) from None
    times = _times(arr, names, k, timing, source, line_arr)
    # a position is x, y and z; fewer were checked as numbers above and are named, not used
    positions, partial = _positions(arr, names, k)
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


def _table(text, source, format, encoding, max_poses):
    """The header and the rows of the text: ``(spec, wanted, timing, ignored, values,
    lines)`` (:func:`_read_header`'s, the numbers read row by row and the line of each row);
    a file without a header or with fewer than 2 rows is refused."""
    spec = wanted = timing = ignored = None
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
        _row_values(cells, wanted, values, source, lineno, encoding)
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
    return spec, wanted, timing, ignored, values, lines
