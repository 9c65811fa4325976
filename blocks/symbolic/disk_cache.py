"""Where the project keeps what it derives once per machine: ``$DIAGRAMS_CACHE`` if set, else
``~/.cache/formation-cosim/native`` (the fused diagrams' shared libraries, and below it the C
statements of the models' expressions), and how a file is put there: written whole or not at all."""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

__all__ = ["cache_dir", "write_atomically", "digest", "source_version"]


def cache_dir(sub: str | None = None) -> Path:
    """The cache folder (``sub`` a folder inside it), created if missing."""
    root = os.environ.get("DIAGRAMS_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "formation-cosim",
                                                            "native")
    path = Path(root) / sub if sub else Path(root)
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_atomically(target: Path, data: bytes) -> None:
    """``target`` holds ``data`` or what it held before, never a part: written beside it, then
    renamed (processes and threads running at once may write the same file)."""
    fd, partial = tempfile.mkstemp(dir=target.parent, prefix=f"{target.name}.", suffix=".tmp")  # its own, per call
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(partial, target)
    except BaseException:
        os.unlink(partial)
        raise


def digest(text: str) -> str:
    """A short hex digest of ``text``: the cache's file names."""
    return hashlib.blake2b(text.encode(), digest_size=16).hexdigest()


def source_version(root: Path, pattern: str, *extra: str) -> str:
    """The digest of ``extra`` (a library's version, say) and the text of the files ``root.glob(pattern)``
    gives (each with its path below ``root``): a changed source is a new key."""
    files = sorted(root.glob(pattern))
    texts = list(extra) + [f"{p.relative_to(root)}\0{p.read_text(encoding='utf-8')}" for p in files]
    return digest("\0".join(texts))
