"""The names of the files an exported SSP archive holds (``resources/<entry>.fmu``, ``.ssv``): made from
the blocks' names, which may hold anything a Python string can (a backslash, ``CON``, a colon, a letter
beyond ASCII), into names every file system and unzip tool takes as they are.

Each block name along a component's path (its subsystems', then its own) becomes one folder or file name:

* every character but ASCII letters, digits, ``_``, ``-`` and ``.`` becomes ``_`` (so no path separator,
  no drive colon, none of ``<>:"|?*``, no control character); a leading ``.`` or ``-`` and a trailing
  ``.`` become ``_`` too (no hidden file, no ``..``, no option-like name, no name Windows would trim);
* a Windows device name (``CON``, ``PRN``, ``AUX``, ``NUL``, ``COM0``-``COM9``, ``LPT0``-``LPT9``, in any
  case, with or without an extension) gets a ``_`` after it;
* a name longer than 64 characters keeps 55 and a hash of the whole name;
* names that then clash among one system's elements, ignoring case (``a b`` and ``a_b``; ``CON`` and
  ``con``), are told apart by ``-2``, ``-3``... in the diagram's order, the first keeping its name.

A name that is already safe stays as it is (``resources/pend.fmu``, ``resources/ctrl/int.fmu``). The SSD
still names each component by its block's own name; only ``source=`` uses these.
"""

from __future__ import annotations

import hashlib
import re
from typing import Iterable

__all__ = ["entry_stems", "safe_part"]

_UNSAFE = re.compile(r"[^A-Za-z0-9_.-]")
_DEVICE = re.compile(r"(CON|PRN|AUX|NUL|COM[0-9]|LPT[0-9])(\.|\Z)", re.IGNORECASE)
_LONGEST = 64


def safe_part(name: str) -> str:
    """One block name as a safe folder or file name (the module docstring), before clashes are resolved."""
    part = _UNSAFE.sub("_", name) or "_"
    if part[0] in ".-":
        part = "_" + part[1:]
    if part.endswith("."):
        part = part[:-1] + "_"
    if len(part) > _LONGEST:
        part = part[:55] + "-" + hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    match = _DEVICE.match(part)
    if match:
        part = part[:match.end(1)] + "_" + part[match.end(1):]
    return part


def entry_stems(paths: Iterable[tuple[str, ...]]) -> dict[tuple[str, ...], str]:
    """{component path (block names from the top system down): its entry without the extension}, e.g.
    ``("ctrl", "a\\\\b")`` -> ``"ctrl/a_b"``; unique ignoring case, stable in the order given."""
    names: dict[tuple[str, ...], str] = {}  # a path prefix -> its safe name
    taken: dict[tuple[str, ...], set[str]] = {}  # a system's path -> the names its elements took, lower case
    paths = list(paths)
    for path in paths:
        for depth in range(1, len(path) + 1):
            prefix = path[:depth]
            if prefix in names:
                continue
            used = taken.setdefault(prefix[:-1], set())
            base = candidate = safe_part(prefix[-1])
            k = 1
            while candidate.lower() in used:
                k += 1
                candidate = f"{base}-{k}"
            used.add(candidate.lower())
            names[prefix] = candidate
    return {path: "/".join(names[path[:d]] for d in range(1, len(path) + 1)) for path in paths}
