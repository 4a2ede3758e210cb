"""What a pose file is refused for: the limits of what is read, and the errors that say why."""

from __future__ import annotations

#: Files larger than this (bytes) are refused before reading.
MAX_FILE_BYTES = 200_000_000
#: Lines longer than this (characters) are refused before they are split into cells.
MAX_LINE_CHARS = 4096
#: Cells longer than this (characters, after stripping whitespace) are refused, not parsed.
MAX_CELL_CHARS = 64
#: At most this many poses are read from one file (the reader keeps 8 bytes per cell read).
MAX_POSES = 1_000_000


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


class _RowError(Exception):
    """A conversion problem in row ``index`` of a values array (internal)."""

    def __init__(self, index, reason):
        super().__init__(reason)
        self.index, self.reason = index, reason
