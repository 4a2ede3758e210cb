"""Writing a file so that no reader ever sees it half-written.

The report's notebooks can run in several processes at once (the build, nbval, the test
workers), and each writes the same figures. A file is therefore written beside its target under
a name unique to the process and thread, then moved onto the target in one ``os.replace``: a
reader sees the old file or the new one, never a mixture, and two writers never share a
temporary file.
"""

import contextlib
import os
import threading
from pathlib import Path

TEMP_SUFFIX = ".tmp"


def temporary_name(path: Path) -> Path:
    """The hidden, per-process, per-thread temporary file beside ``path``."""
    return path.with_name(f".{path.name}.{os.getpid()}-{threading.get_ident()}{TEMP_SUFFIX}")


def is_temporary(path) -> bool:
    """Whether ``path`` is one of :func:`temporary_name`'s files (another writer's, in flight)."""
    name = Path(path).name
    return name.startswith(".") and name.endswith(TEMP_SUFFIX)


@contextlib.contextmanager
def atomic_file(path, mode: str = "w"):
    """A file opened for writing (``"w"``: UTF-8 text with LF line ends; ``"wb"``: bytes)
    beside ``path``, moved onto ``path`` when the block ends without an error and removed
    otherwise."""
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', not {mode!r}")
    path = Path(path)
    tmp = temporary_name(path)
    text = {"encoding": "utf-8", "newline": "\n"} if mode == "w" else {}
    f = open(tmp, mode.replace("w", "x"), **text)  # noqa: SIM115 -- closed below, before the move
    try:
        with f:
            yield f
        os.replace(tmp, path)
    finally:
        if tmp.exists():        # ours: open(..., "x") above fails rather than take one over
            tmp.unlink()
