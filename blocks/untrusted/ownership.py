"""Whether a folder or a file can only have been written by this user: owned by the user running the
process and not writable by group or others (ssh's rule for ``~/.ssh``, pip's for its cache).

A folder that passes can only gain or lose entries by this user's own processes (or root's); a file
that passes can only have been written by them. The folders above are not checked: whoever can swap
one of them can only put there a folder or file of their own, which this check refuses.

On a system without POSIX owners (Windows) every path passes: the user's profile folder is private by
its access lists.
"""

from __future__ import annotations

import os
import stat

__all__ = ["problem", "open_private"]


def problem(st: os.stat_result) -> str | None:
    """What makes the folder or file of ``st`` (an ``os.stat``) writable by someone else, in a few
    words (``"owned by uid 65534, not by you (uid 1000)"``, ``"writable by group and others (mode
    777)"``), or None."""
    if not hasattr(os, "geteuid"):
        return None
    me = os.geteuid()
    if st.st_uid != me:
        return f"owned by uid {st.st_uid}, not by you (uid {me})"
    mode = stat.S_IMODE(st.st_mode)
    if mode & 0o022:
        who = " and ".join(w for w, bit in (("group", 0o020), ("others", 0o002)) if mode & bit)
        return f"writable by {who} (mode {mode:o})"
    return None


def open_private(path, limit: int) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them, if only this user can have
    written it; else ``ValueError`` saying why (another's, writable by others, not a regular file, a
    symbolic link, larger than ``limit``). ``FileNotFoundError`` if there is none. Never blocks on a FIFO."""
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        if isinstance(exc, FileNotFoundError):
            raise
        if os.path.islink(path):
            raise ValueError("it is a symbolic link") from None
        raise ValueError(f"it cannot be opened ({exc.strerror})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ValueError("it is not a regular file")
        why = problem(st)
        if why:
            raise ValueError(f"it is {why}")
        if st.st_size > limit:
            raise ValueError(f"it is {st.st_size} bytes, more than the {limit} an entry may have")
        chunks, size = [], 0
        while True:  # to the end, as it is now (it may have grown since fstat), never past the limit
            chunk = os.read(fd, min(max(st.st_size - size, 0) + 1, limit + 1 - size))
            if not chunk:
                return b"".join(chunks)
            chunks.append(chunk)
            size += len(chunk)
            if size > limit:
                raise ValueError(f"it is more than the {limit} bytes an entry may have")
    finally:
        os.close(fd)
