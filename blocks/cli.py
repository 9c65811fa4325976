"""What the two command lines (``python -m diagrams``, ``python -m fmus``) share, so that each rule
is written once: the exit codes, argparse with one-line errors, the checks of a path argument
before any work, one-line errors, and a quiet end when the reader of standard output goes away.
It lives in ``blocks``, the one package both depend on; it names nothing of either.

Exit codes: :data:`DONE` 0; :data:`RUN_FAILED` 1 (the work was tried and failed); :data:`BAD_ARGUMENTS`
2 (refused before any work: an unknown name, a malformed or out-of-range value, a path that cannot
be read or written); :data:`INTERRUPTED` 130 (Ctrl-C); :data:`BROKEN_PIPE` 141 (the reader of
standard output went away, ``| head``: no message, as the shell's own tools end).

Every argument is hostile: an error is ONE line ``error: ...`` on standard error naming the
culprit, never a traceback (:func:`error`).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
from pathlib import Path

__all__ = ["DONE", "RUN_FAILED", "BAD_ARGUMENTS", "INTERRUPTED", "BROKEN_PIPE", "Parser", "BadArgument",
           "one_line", "error", "positive_seconds", "folder_to_write", "file_to_write", "file_to_read",
           "end_broken_pipe"]

DONE, RUN_FAILED, BAD_ARGUMENTS, INTERRUPTED, BROKEN_PIPE = 0, 1, 2, 130, 141


class BadArgument(ValueError):
    """An argument refused before any work (exit :data:`BAD_ARGUMENTS`); the message names it."""


def one_line(text) -> str:
    """``text``'s first non-blank line, its runs of white space made one space."""
    lines = [" ".join(line.split()) for line in str(text).splitlines()]
    return next((line for line in lines if line), "")


def error(message, code: int) -> int:
    """Print ``error: message`` (one line) on standard error; return ``code``."""
    try:
        print(f"error: {one_line(message)}", file=sys.stderr, flush=True)
    except (BrokenPipeError, ValueError):  # no one reads standard error any more
        pass
    return code


class Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line (exit :data:`BAD_ARGUMENTS`); its subcommands' too."""

    def error(self, message: str):
        self.exit(BAD_ARGUMENTS, f"error: {one_line(message)} (see `{self.prog} --help`)\n")


def positive_seconds(text: str) -> float:
    """argparse ``type=``: a finite number of seconds > 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number of seconds")
    return value


def _nonempty(text, option: str) -> Path:
    if not isinstance(text, str) or not text.strip():
        raise BadArgument(f"{option} {text!r} is empty: give a path")
    if "\0" in text:
        raise BadArgument(f"{option} {text!r} holds a NUL character")
    return Path(text)


def _writable(folder: Path, option: str, text: str) -> None:
    """Create and remove a file in the existing ``folder``: the one honest test of writing there."""
    try:
        fd, name = tempfile.mkstemp(dir=folder, prefix=".write-check-")
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise BadArgument(f"{option} {text!r}: cannot write in {folder} ({exc.strerror or exc})") from None


def folder_to_write(text, option: str = "--out") -> Path:
    """``text`` as a folder that can be written or created (nothing is left behind by the check), or
    :class:`BadArgument` naming the option and why."""
    path = _nonempty(text, option)
    if path.exists():
        if not path.is_dir():
            raise BadArgument(f"{option} {text!r} is a file, not a folder")
        _writable(path, option, text)
        return path
    missing, base = path.absolute(), path.absolute().parent
    while not base.exists():
        missing, base = base, base.parent
    if not base.is_dir():
        raise BadArgument(f"{option} {text!r}: {base} is a file, not a folder")
    try:
        missing.mkdir()
        missing.rmdir()
    except OSError as exc:
        raise BadArgument(f"{option} {text!r}: cannot create a folder in {base} ({exc.strerror or exc})") from None
    return path


def file_to_write(text, option: str = "--out") -> Path:
    """``text`` as a file that can be written in an existing folder, or :class:`BadArgument`."""
    path = _nonempty(text, option)
    if path.is_dir():
        raise BadArgument(f"{option} {text!r} is a folder, not a file")
    folder = path.absolute().parent
    if not folder.is_dir():
        raise BadArgument(f"{option} {text!r}: the folder {folder} does not exist")
    if path.exists() and not os.access(path, os.W_OK):
        raise BadArgument(f"{option} {text!r}: the file cannot be written")
    _writable(folder, option, text)
    return path


def file_to_read(text, what: str) -> Path:
    """``text`` as an existing file that can be read, or :class:`BadArgument` naming ``what``."""
    path = _nonempty(text, what)
    if not path.is_file():
        raise BadArgument(f"{what} {text!r}: {'a folder, not a file' if path.is_dir() else 'no such file'}")
    if not os.access(path, os.R_OK):
        raise BadArgument(f"{what} {text!r}: the file cannot be read")
    return path


def end_broken_pipe() -> int:
    """After a BrokenPipeError on standard output: point it at the null device (so that the
    interpreter's last flush is quiet too) and return :data:`BROKEN_PIPE`."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # not a real file (a test's capture): nothing to do
        pass
    return BROKEN_PIPE
