"""What the commands share: printing that survives a closed pipe, bad input as a message and
exit status 2, the pose file read with the command's options, and the checks of an output
before any work."""

from __future__ import annotations

import os
import sys
from pathlib import Path


class Refused(Exception):
    """Bad input, found before any work or in what was read: the message the command prints
    on stderr (:func:`error`), with exit status 2."""


def refuse_if(problem: str | None) -> None:
    """Raise :class:`Refused` with ``problem``, if there is one."""
    if problem:
        raise Refused(problem)


def say(*parts, **kwargs) -> None:
    """``print`` to stdout that survives a closed pipe (``quatplan check ... | head``): from
    then on the output goes nowhere, and the command still writes its files and exits as it
    would have."""
    try:
        print(*parts, **kwargs)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)


def error(command: str, message: str) -> int:
    """Bad input: the message on stderr, exit status 2."""
    print(f"quatplan {command}: error: {message}", file=sys.stderr)
    return 2


def read_pose_file(path, args):
    """The key poses of the file at ``path``, read with the options ``args.format``,
    ``args.normalize``, ``args.max_poses`` and ``args.length_unit``, their key times checked.

    Raises
    ------
    Refused
        The reader refused the file (:func:`poses_message`), or its key times cannot be used.
    """
    from ...poses_io import PosesError, read_poses

    try:
        poses = read_poses(
            path,
            format=args.format,
            normalize=args.normalize,
            max_poses=args.max_poses,
            length_unit=args.length_unit,
        )
    except PosesError as exc:
        raise Refused(poses_message(exc)) from None
    refuse_if(_times_problem(poses))
    return poses


def poses_message(exc) -> str:
    """A reader's refusal as the command says it: the bound on poses names ``--max-poses``."""
    from ...poses_io import TooManyPosesError
    from ..check_page import MAX_CHECK_POSES

    if not isinstance(exc, TooManyPosesError):
        return str(exc)
    where = exc.path if exc.line is None else f"{exc.path} line {exc.line}"
    return (
        f"{where}: more than {exc.bound:,} poses, the bound of --max-poses (default "
        f"{MAX_CHECK_POSES:,}, about 25 MB of memory per 1,000 poses); not read; pass "
        "--max-poses N to read more"
    )


def _times_problem(poses) -> str | None:
    """Why the key times of ``poses`` (read from a file) cannot be used, named by the file's
    lines; None if they can (or there are none). Checked before any work."""
    from ...validation import check_times

    if poses.times is None:
        return None
    try:
        check_times(poses.times, len(poses.keys), lines=poses.lines)
    except ValueError as exc:
        return f"{poses.source} {exc}" if str(exc).startswith("line") else f"{poses.source}: {exc}"
    return None


def _same_file(a: Path, b: Path) -> bool:
    """Whether ``a`` and ``b`` name one file (also via ./x, symbolic or hard links)."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.abspath(a) == os.path.abspath(b)


def output_problem(
    path: Path, option: str, inputs=(), folder: bool = False, typed: str | None = None
) -> str | None:
    """Why ``path`` cannot be written as the output of ``option`` (named as in the message:
    the option as typed, or its default), or None if it can: one of ``inputs`` ((path, name)
    pairs), or a place where no file (``folder``: folder) can be created, found by creating and
    removing one there (:func:`~quatplan.app._files.file_output_problem`), before any work and
    with nothing left. The path is shown as ``typed`` if given (``./x.html`` as the user wrote
    it)."""
    from .._files import file_output_problem, folder_output_problem

    shown = path if typed is None else typed
    for other, name in inputs:
        if _same_file(path, Path(other)):
            return f"{option} {shown}: it is {name}; pass another file name"
    why = folder_output_problem(path) if folder else file_output_problem(path)
    return None if why is None else f"{option} {shown}: {why}"
