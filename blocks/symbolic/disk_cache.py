"""Where the project keeps what it derives once per machine: ``$DIAGRAMS_CACHE`` if set, else
``~/.cache/formation-cosim/native`` (the fused diagrams' shared libraries, and below it the C
statements and the derivations of the models' expressions); how a file is put there (written whole or
not at all) and read back (only if no one else can have written it).

The trust model: whoever can write the cache runs code as the user (a library is ``dlopen``-ed, C
statements go into generated C, derivations into the models), so the cache is the user's alone:

* the cache folder and each folder inside it must be owned by the user and not writable by group or
  others (:mod:`blocks.untrusted.ownership`); where one is not, that folder is not used at all (nothing
  read from it, nothing written to it: libraries are built in a private temporary folder, derivations
  derived again), said once per process in one line naming the folder and what is wrong. Nothing here
  repairs it: ``chmod go-w`` and ``chown`` are the user's to run, or ``DIAGRAMS_CACHE`` a folder of
  their own. Folders the cache makes are made with mode 0o700, files with 0o600;
* every file read back must be a regular file (no symbolic link, no FIFO) of the user's, not writable by
  group or others, and within a size bound; one that is not is refused (said once) and derived again;
* what is read is parsed, never evaluated: the derivations by :mod:`blocks.untrusted.srepr`, the C
  statements by :mod:`blocks.untrusted.c_lines`; each library carries the size and SHA-256 of its bytes
  in a manifest (``<key>.json`` beside ``<key>.so``, written after the library, both atomically),
  checked before it is loaded, and its ELF headers are checked (:mod:`blocks.untrusted.elf`); an entry
  that fails is damaged, made again and stored anew.

What is trusted: the user's own processes and root (they can write the cache anyway), and the code this
project generates from the user's equations.
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
import os
import stat
import tempfile
from pathlib import Path

from ..untrusted.elf import host, library_problem
from ..untrusted.ownership import open_private, problem

__all__ = ["cache_dir", "write_atomically", "digest", "source_version", "read_entry", "say_once", "store_library",
           "library_damage", "manifest_of"]

_LOG = logging.getLogger(__name__)
_SAID: set[str] = set()

#: The largest file the cache reads back, by kind: a derivation's or C statements' text, a library, a manifest.
LIMITS = {"entry": 256 << 20, "library": 1 << 30, "manifest": 4096}


def say_once(message: str) -> None:
    """``message`` logged as a warning, once per process (the same message again is not said)."""
    if message not in _SAID:
        _SAID.add(message)
        _LOG.warning(message)


def _root() -> Path:
    return Path(os.environ.get("DIAGRAMS_CACHE") or os.path.join(os.path.expanduser("~"), ".cache",
                                                                 "formation-cosim", "native"))


def cache_dir(sub: str | None = None) -> Path | None:
    """The cache folder (``sub`` a folder inside it), made (mode 0o700) if missing; None where it, or the
    cache folder above it, is not the user's alone or cannot be made (said once; see the module docstring)."""
    root = _root()
    for folder in (root, root / sub) if sub else (root,):
        try:
            st = os.stat(folder)
        except FileNotFoundError:
            try:
                folder.mkdir(mode=0o700, parents=folder is root, exist_ok=True)
                st = os.stat(folder)
            except OSError as exc:
                say_once(f"the cache folder {folder} cannot be made ({exc.strerror or exc}): the cache is not used")
                return None
        except OSError as exc:
            say_once(f"the cache folder {folder} cannot be read ({exc.strerror or exc}): the cache is not used")
            return None
        why = "it is not a folder" if not stat.S_ISDIR(st.st_mode) else problem(st)
        if why:
            say_once(f"the cache folder {folder} is not safe: {why}; nothing is read from it or written to it "
                     "until it is yours alone (chown, chmod go-w) or DIAGRAMS_CACHE names a folder that is")
            return None
    return root / sub if sub else root


def refused(path: Path, why: str) -> None:
    """Say (once) that the cache entry ``path`` is not used, and why."""
    say_once(f"the cache entry {path} is refused ({why}): derived again")


def read_entry(path: Path, limit: int | None = None) -> bytes | None:
    """The bytes of the cache file ``path``, or None: missing, or refused (another's, writable by others,
    not a regular file, larger than ``limit``, by default ``LIMITS["entry"]``: said once)."""
    try:
        return open_private(path, LIMITS["entry"] if limit is None else limit)
    except FileNotFoundError:
        return None
    except ValueError as exc:
        refused(path, str(exc))
        return None


def write_atomically(target: Path, data: bytes) -> None:
    """``target`` holds ``data`` or what it held before, never a part: written beside it (mode 0o600),
    then renamed (processes and threads running at once may write the same file)."""
    fd, partial = tempfile.mkstemp(dir=target.parent, prefix=f"{target.name}.", suffix=".tmp")  # its own, per call
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(partial, target)
    except BaseException:
        os.unlink(partial)
        raise


def manifest_of(library: Path) -> Path:
    """Where the manifest of the cached ``library`` is: ``<key>.json`` beside ``<key>.so``."""
    return library.with_suffix(".json")


def store_library(target: Path, data: bytes) -> None:
    """The library ``data`` stored as ``target``, then its manifest (its size and SHA-256)."""
    write_atomically(target, data)
    manifest = {"size": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    write_atomically(manifest_of(target), json.dumps(manifest).encode())


def library_damage(target: Path) -> str | None:
    """What is wrong with the cached library ``target`` (no manifest, another size or other bytes than
    its manifest names, a file someone else can have written, ELF headers this interpreter cannot load:
    :mod:`blocks.untrusted.elf`), in a few words; None if it may be loaded. Reads and hashes the whole
    library once (one open, the headers checked on the bytes read)."""
    try:
        manifest = json.loads(open_private(manifest_of(target), LIMITS["manifest"]))
    except FileNotFoundError:
        return "it has no manifest: made by an older version, or not by this program"
    except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError too
        return f"its manifest {manifest_of(target).name} is refused: {exc}"
    if not (isinstance(manifest, dict) and isinstance(manifest.get("size"), int)
            and isinstance(manifest.get("sha256"), str)):
        return f"its manifest {manifest_of(target).name} is not a size and a sha256"
    try:
        data = open_private(target, LIMITS["library"])
    except FileNotFoundError:
        return "it is missing"
    except ValueError as exc:
        return str(exc)
    if len(data) != manifest["size"]:
        return f"it is {len(data)} bytes, its manifest says {manifest['size']}"
    if hashlib.sha256(data).hexdigest() != manifest["sha256"]:
        return "its sha256 is not the one its manifest names"
    return None if host() is None else library_problem(io.BytesIO(data), len(data))


def digest(text: str) -> str:
    """A short hex digest of ``text``: the cache's file names."""
    return hashlib.blake2b(text.encode(), digest_size=16).hexdigest()


def source_version(root: Path, pattern: str, *extra: str) -> str:
    """The digest of ``extra`` (a library's version, say) and the text of the files ``root.glob(pattern)``
    gives (each with its path below ``root``): a changed source is a new key."""
    files = sorted(root.glob(pattern))
    texts = list(extra) + [f"{p.relative_to(root)}\0{p.read_text(encoding='utf-8')}" for p in files]
    return digest("\0".join(texts))
