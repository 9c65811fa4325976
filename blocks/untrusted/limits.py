"""How much work an archive or a document from outside may cause: the limits, their defaults, and how to
change them.

A 2 MB file can expand to gigabytes, declare a million variables or hold one entry a thousand times more
compressed than any real file; each of these is refused before the work starts, in one line that names
the limit and how to raise it.

=============  ===========  ==========================  ===================================================
limit          default      environment variable        what it bounds
=============  ===========  ==========================  ===================================================
``unpacked``   1 GiB        ``DIAGRAMS_MAX_UNPACKED``   bytes written when archives are unpacked: one
                                                        archive, or an SSP with all its FMUs (one budget)
``entries``    10 000       ``DIAGRAMS_MAX_ENTRIES``    entries of the archives of that budget
``ratio``      200          ``DIAGRAMS_MAX_RATIO``      an entry's unpacked size over its compressed size
                                                        (entries above :data:`RATIO_FLOOR` bytes)
``xml``        64 MiB       ``DIAGRAMS_MAX_XML``        bytes of one XML document (a modelDescription.xml,
                                                        an .ssd, .ssv or .ssm file)
``variables``  100 000      ``DIAGRAMS_MAX_VARIABLES``  variables of one model description, and the values
                                                        its arrays hold
=============  ===========  ==========================  ===================================================

Real FMUs and SSPs stay far below these (a large Modelica model has some 10^4 variables and a few hundred
MB of binaries and resources; text compresses some 10 to 30 times, zeros 1000 times). The defaults are
:data:`DEFAULTS`; an environment variable (read at each call, a whole number of bytes or entries) changes
one for the process; ``limits={"unpacked": 4 << 30}`` (``FmuBlock``, ``load_ssp``) for one call.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass

__all__ = ["Limits", "DEFAULTS", "ENVIRONMENT", "RATIO_FLOOR", "LimitError", "limits", "Budget", "size"]

#: entries at most this large are not held to the compression ratio (a small file of zeros is harmless)
RATIO_FLOOR = 1 << 20


class LimitError(ValueError):
    """A limit set to what is not a limit (not a positive number, an unknown name); the message names it."""


@dataclass(frozen=True)
class Limits:
    """The limits of the module docstring's table."""

    unpacked: int = 1 << 30
    entries: int = 10_000
    ratio: float = 200.0
    xml: int = 64 << 20
    variables: int = 100_000


DEFAULTS = Limits()
#: the environment variable of each limit
ENVIRONMENT = {"unpacked": "DIAGRAMS_MAX_UNPACKED", "entries": "DIAGRAMS_MAX_ENTRIES", "ratio": "DIAGRAMS_MAX_RATIO",
               "xml": "DIAGRAMS_MAX_XML", "variables": "DIAGRAMS_MAX_VARIABLES"}


def _positive(name: str, value, where: str):
    number = value
    if isinstance(value, str):
        try:
            number = float(value.strip()) if name == "ratio" else int(value.strip())
        except ValueError:
            number = None
    if isinstance(number, bool) or not isinstance(number, (int, float)) or not math.isfinite(number) or number <= 0:
        raise LimitError(f"{where} = {value!r} is not a limit: give a positive "
                         f"{'number' if name == 'ratio' else 'whole number'}")
    return float(number) if name == "ratio" else int(number)


def limits(given=None) -> Limits:
    """The limits of one call: ``given`` (a :class:`Limits`, kept as it is), else the defaults with the
    environment's values, with ``given``'s (a dict ``{name: value}``) over them."""
    if isinstance(given, Limits):
        return given
    if isinstance(given, Budget):
        return given.limits
    if given is not None and not isinstance(given, dict):
        raise LimitError(f"limits = {given!r} must be a dict such as {{'unpacked': 4 << 30}} or a Limits")
    values = {}
    for name, variable in ENVIRONMENT.items():
        raw = os.environ.get(variable)
        if raw not in (None, ""):
            values[name] = _positive(name, raw, variable)
    for name, value in (given or {}).items():
        if name not in ENVIRONMENT:
            raise LimitError(f"limits has no {name!r}; the limits are {', '.join(ENVIRONMENT)}")
        values[name] = _positive(name, value, f"limits[{name!r}]")
    return dataclasses.replace(DEFAULTS, **values)


def size(n: float) -> str:
    """A number of bytes for a message: ``1 GiB``, ``64 MiB``, ``512 B``."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB"):
        if n < 1024 or unit == "TiB":
            return f"{n:.4g} {unit}"
        n /= 1024
    return f"{n:.4g} TiB"  # pragma: no cover - the loop returns


class Budget:
    """What one load may still unpack: the bytes and entries of :class:`Limits` left, shared by every
    archive of the load (an SSP and the FMUs it holds), so that an SSP of a thousand components naming one
    FMU cannot unpack it a thousand times over the limit."""

    def __init__(self, given=None):
        self.limits = limits(given)
        self.bytes = 0  # written so far
        self.entries = 0

    @classmethod
    def of(cls, given) -> "Budget":
        """``given`` itself if it is a Budget, else a new one of ``limits(given)``."""
        return given if isinstance(given, Budget) else cls(given)

    def bytes_left(self) -> int:
        return self.limits.unpacked - self.bytes

    def entries_left(self) -> int:
        return self.limits.entries - self.entries

    @staticmethod
    def how_to_raise(name: str) -> str:
        return f"limits={{{name!r}: ...}} or {ENVIRONMENT[name]} raises it"
