"""Temporary folders that archives are unpacked into, removed on every way out Python sees, and, where a
process died without seeing one (``kill -9``, a power cut), at the next start of another.

A :class:`Scratch` is a private folder (mode 700) named ``<tmp>/cosim-scratch-<pid>-<label>-<random>``.
It is removed

* by :meth:`Scratch.remove`, or when the object is garbage collected (an exception unwinding the
  frames that held it, a block that is no longer used);
* at interpreter exit (``weakref.finalize`` runs at ``atexit``);
* on SIGTERM: where the first Scratch is made in the main thread and SIGTERM still has its default
  action, a handler is installed that removes this process's folders and turns the signal into a clean
  exit (``SystemExit(143)``: ``finally`` blocks, ``atexit`` and finalizers run). A program that installed
  its own handler keeps it (it then decides how to end); a handler installed later replaces this one.
  In a process forked from one with the handler, the handler acts as the default action (the child
  removes nothing of its parent's) until the child makes a Scratch of its own.

The first Scratch of a process removes the stale folders of dead processes: those whose name has the
prefix, whose pid is no live process, and that are folders (not links) owned by this user. A pid that a
new process has taken since keeps its folder (a folder is never taken from a live process); a process in
another pid namespace sharing the temporary folder would see its folders taken, so give such processes
their own ``TMPDIR``.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import stat
import tempfile
import threading
import weakref
from pathlib import Path

__all__ = ["PREFIX", "Scratch", "live_folders", "remove_stale"]

PREFIX = "cosim-scratch-"
_NAME = re.compile(re.escape(PREFIX) + r"(\d+)-")
_LABEL = re.compile(r"[^A-Za-z0-9_.-]+")

_live: dict[str, int] = {}  # folder -> the pid that made it (a fork inherits the parent's entries)
_swept: set[int] = set()  # the pids that swept the stale folders already
_handler_pid: list[int] = []  # the pid whose folders the SIGTERM handler removes
_lock = threading.Lock()


def _remove(path: str, pid: int) -> None:
    if os.getpid() != pid:  # a forked child: the folder is its parent's
        return
    _live.pop(path, None)
    shutil.rmtree(path, ignore_errors=True)


def live_folders() -> list[Path]:
    """The folders of this process not removed yet."""
    me = os.getpid()
    return [Path(p) for p, pid in list(_live.items()) if pid == me]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True  # someone else's process, or a pid this system cannot ask about: keep its folders
    return True


def remove_stale(root=None) -> list[Path]:
    """Remove the folders of dead processes in ``root`` (default: the temporary folder) as the module
    docstring says; returns those removed."""
    root = Path(root or tempfile.gettempdir())
    me, uid = os.getpid(), getattr(os, "geteuid", lambda: None)()
    removed = []
    try:
        entries = list(os.scandir(root))
    except OSError:
        return removed
    for entry in entries:
        match = _NAME.match(entry.name)
        if not match:
            continue
        pid = int(match.group(1))
        if pid == me or _alive(pid):
            continue
        try:
            st = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        if not stat.S_ISDIR(st.st_mode) or (uid is not None and st.st_uid != uid):
            continue
        shutil.rmtree(entry.path, ignore_errors=True)
        removed.append(Path(entry.path))
    return removed


def _on_sigterm(signum, frame):
    me = os.getpid()
    if not _handler_pid or _handler_pid[0] != me:  # a fork of the process that installed it: the default
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        os.kill(me, signal.SIGTERM)
        return
    for path in live_folders():  # first, so that they go even if the exit below is caught and ignored
        shutil.rmtree(path, ignore_errors=True)
    raise SystemExit(128 + signum)


def _install_handler() -> None:
    """The SIGTERM handler of the module docstring, where this is the main thread and the action is still
    the default (or ours, inherited by a fork)."""
    if threading.current_thread() is not threading.main_thread():
        return
    try:
        current = signal.getsignal(signal.SIGTERM)
        if current is signal.SIG_DFL:
            signal.signal(signal.SIGTERM, _on_sigterm)
        elif current is not _on_sigterm:
            return  # the program's own handler (or one set outside Python): left as it is
    except (ValueError, OSError, AttributeError):  # no signals here (an embedded interpreter, WASI)
        return
    _handler_pid[:] = [os.getpid()]


class Scratch:
    """A private temporary folder, removed as the module docstring says. ``label`` (anything: an archive's
    name) appears in the folder's name, made safe and short."""

    def __init__(self, label: str = "archive"):
        pid = os.getpid()
        with _lock:
            if pid not in _swept:
                _swept.add(pid)
                remove_stale()
            _install_handler()
        safe = _LABEL.sub("_", str(label))[:40] or "archive"
        self.path = Path(tempfile.mkdtemp(prefix=f"{PREFIX}{pid}-{safe}-"))
        _live[str(self.path)] = pid
        self._finalizer = weakref.finalize(self, _remove, str(self.path), pid)

    def remove(self) -> None:
        """Remove the folder now (nothing happens the second time)."""
        self._finalizer()

    @property
    def removed(self) -> bool:
        return not self._finalizer.alive or not self.path.is_dir()

    def __fspath__(self) -> str:
        return str(self.path)

    def __repr__(self) -> str:
        return f"Scratch({str(self.path)!r}{', removed' if self.removed else ''})"
