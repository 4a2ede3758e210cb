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
        if tmp.exists():  # ours: open(..., "x") above fails rather than take one over
            tmp.unlink()


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def file_output_problem(path) -> str | None:
    """Why a file cannot be written at ``path`` through :func:`atomic_file` (a reason, to
    follow the path in a message), or None if it can.

    Tried, not guessed: the temporary file :func:`atomic_file` would use is created beside
    ``path`` and removed at once, so a folder that refuses new files (``/sys``, ``/proc``, a
    read-only mount; also for root) is found before any work, and nothing is left behind.
    """
    path = Path(path)
    try:
        if path.is_dir():
            return "it is an existing directory; pass a file name"
        parent = path.parent
        if not parent.exists():
            return f"its folder {parent} does not exist"
        if not parent.is_dir():
            return f"{parent} is a file, not a folder"
        probe = temporary_name(path)
        open(probe, "x").close()  # noqa: SIM115 -- a probe, removed at once
        probe.unlink()
    except OSError as exc:
        return f"cannot create a file in {path.parent}: {_reason(exc)}"
    return None


def folder_output_problem(path) -> str | None:
    """Why a folder cannot be written at ``path`` (created with its parents, replaced as a
    whole through a temporary folder beside it), or None if it can; as
    :func:`file_output_problem`, by creating and removing a temporary folder in the nearest
    folder that exists."""
    path = Path(path)
    base = path.parent
    try:
        if path.exists() and not path.is_dir():
            return "it is an existing file, not a folder"
        while not base.exists() and base != base.parent:
            base = base.parent
        if not base.is_dir():
            return f"{base} is a file, not a folder"
        probe = temporary_name(base / path.name)
        probe.mkdir()
        probe.rmdir()
    except OSError as exc:
        return f"cannot create a folder in {base}: {_reason(exc)}"
    return None
