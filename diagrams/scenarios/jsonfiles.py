"""The scenarios' files on disk (a sweep's ``sweep.json`` and ``runs/*.json``, ``readings.json``, a
run's ``metrics.json``): written atomically as strict JSON, read back bounded and checked.

**Atomic.** :func:`atomic_path` and :func:`write_atomic` write to a temporary file in the target's
own folder, flush and ``fsync`` it, rename it over the target (``os.replace``, atomic on POSIX and
Windows) and ``fsync`` the folder where the platform allows: a reader, or a sweep resumed after a
crash or a power cut, sees the old file or the new one, never a part of one.

**Strict JSON.** JSON has no NaN or infinity; Python's :mod:`json` writes the non-standard
``NaN``/``Infinity`` that jq, JavaScript and every strict parser refuse. :func:`dumps` writes each
non-finite number as ``null`` and says which it was in a top-level ``"non_finite"`` object, keyed by
the value's JSON Pointer (RFC 6901: ``/`` between keys, ``~0`` for ``~``, ``~1`` for ``/``)::

    {"metrics": {"lag.IAE[1]": 0.52, "lag.final": null}, "non_finite": {"/metrics/lag.final": "nan"}}

:func:`loads` puts them back (``float("nan")``, ``inf``, ``-inf``); a reader that does not know the
rule sees ``null``, a missing number. A document's top level must be an object, without a key
``"non_finite"`` of its own.

**Bounded and checked.** :func:`read_json` reads at most ``limit`` bytes and refuses anything but
strict JSON written by :func:`dumps` with a :class:`JsonFileError` that names the file and what is
wrong with it (one line).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "write_atomic", "dumps", "loads", "read_json", "JsonFileError", "NON_FINITE"]

#: The top-level key that lists a document's non-finite numbers.
NON_FINITE = "non_finite"
_TEXT = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


class JsonFileError(ValueError):
    """A file that is missing, too large, not strict JSON, or not what it should hold; the message
    names the file (``path``)."""

    def __init__(self, path, message: str):
        super().__init__(f"{path}: {message}")
        self.path = Path(path)


def _fsync_folder(folder: Path) -> None:
    """Make a rename in ``folder`` durable (POSIX; Windows cannot open a folder, and needs not)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path):
    """``with atomic_path(p) as tmp: write tmp`` - then ``tmp`` is fsynced and renamed to ``p``
    (see the module docstring); on an exception ``tmp`` is removed and ``p`` left as it was."""
    path = Path(path)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY)  # whoever wrote tmp has closed it: its bytes reach the disk here
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    _fsync_folder(path.parent)


def write_atomic(path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def _pointer(parts) -> str:
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def _strict(obj, parts: list, found: dict):
    if isinstance(obj, float) and not math.isfinite(obj):
        found[_pointer(parts)] = "nan" if math.isnan(obj) else "inf" if obj > 0 else "-inf"
        return None
    if isinstance(obj, dict):
        return {k: _strict(v, parts + [k], found) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_strict(v, parts + [i], found) for i, v in enumerate(obj)]
    return obj


def dumps(doc: dict, indent: int | None = 1) -> str:
    """``doc`` (a dict of JSON values; numpy values turned to plain ones first) as strict JSON with a
    final newline, non-finite numbers written as the module docstring says."""
    if not isinstance(doc, dict) or NON_FINITE in doc:
        raise ValueError(f"a document is a dict without a key {NON_FINITE!r}, got {type(doc).__name__}")
    found: dict = {}
    out = _strict(doc, [], found)
    if found:
        out[NON_FINITE] = found
    return json.dumps(out, indent=indent, allow_nan=False) + "\n"


def _refuse_constant(name: str):
    raise ValueError(f"{name} is not JSON")


def _unescape(part: str) -> str:
    return part.replace("~1", "/").replace("~0", "~")


def loads(text: str) -> dict:
    """The document :func:`dumps` wrote: strict JSON (``NaN``, ``Infinity`` refused), a top-level
    object, its ``"non_finite"`` entries put back. ValueError on anything else."""
    doc = json.loads(text, parse_constant=_refuse_constant)
    if not isinstance(doc, dict):
        raise ValueError(f"the top level is a {type(doc).__name__}, not an object")
    marks = doc.pop(NON_FINITE, {})
    if not isinstance(marks, dict):
        raise ValueError(f"{NON_FINITE!r} is not an object")
    for pointer, kind in marks.items():
        if kind not in _TEXT or not isinstance(pointer, str) or not pointer.startswith("/"):
            raise ValueError(f"{NON_FINITE!r} entry {pointer!r}: {kind!r} is not one of nan, inf, -inf")
        *parents, last = [_unescape(p) for p in pointer[1:].split("/")]
        node = doc
        try:
            for p in parents:
                node = node[int(p)] if isinstance(node, list) else node[p]
            key = int(last) if isinstance(node, list) else last
            if node[key] is not None:
                raise ValueError
        except (KeyError, IndexError, ValueError, TypeError):
            raise ValueError(f"{NON_FINITE!r} entry {pointer!r} does not point to a null") from None
        node[key] = _TEXT[kind]
    return doc


def read_json(path, limit: int) -> dict:
    """The document in ``path`` (at most ``limit`` bytes), or :class:`JsonFileError` naming it."""
    path = Path(path)
    try:
        with path.open("rb") as f:
            data = f.read(limit + 1)
    except FileNotFoundError:
        raise JsonFileError(path, "no such file") from None
    except OSError as exc:
        raise JsonFileError(path, f"cannot be read ({exc.strerror or exc})") from None
    if len(data) > limit:
        raise JsonFileError(path, f"larger than {limit} bytes")
    if not data:
        raise JsonFileError(path, "empty")
    try:
        return loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise JsonFileError(path, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except ValueError as exc:  # json.JSONDecodeError is one
        raise JsonFileError(path, f"not a complete JSON document ({' '.join(str(exc).split())})") from None
