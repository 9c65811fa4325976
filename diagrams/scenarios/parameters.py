"""A scenario parameter: its default, unit, range and one line, and the check of a value given for it.

The kind of value is the default's: a number (int or float: a finite int or float is accepted,
never a bool or a string), a whole number, a flag, a word (from ``choices`` where given; with a
``separator``, some of the ``choices`` joined by it, each once: ``"SOCA,DSMC"``), a list of numbers
(each finite, as many as the default has) or of words (with ``choices``: at least one, each once);
a default of ``None`` (an optional seed) accepts ``None`` or a whole number >= 0 (what
``numpy.random.default_rng`` takes). Ranges apply to numbers, to each element of a list of numbers
and to a seed. A whole number that sizes the work (a count of robots, a horizon) has a ``high``
bound: a value the machine cannot hold is refused before anything is built.
"""

from __future__ import annotations

import math
import reprlib
from dataclasses import dataclass
from typing import Any

__all__ = ["Param", "ParameterValueError"]


_SHORT = reprlib.Repr()  # a value given is named in an error, but not a page of it
_SHORT.maxstring, _SHORT.maxlong, _SHORT.maxother, _SHORT.maxlist, _SHORT.maxtuple, _SHORT.maxlevel = 60, 40, 60, 8, 8, 3


class ParameterValueError(ValueError):
    """A value given for a scenario parameter that it does not accept (a bad argument)."""


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


@dataclass(frozen=True)
class Param:
    """``Param(default, unit=None, low=None, high=None, low_open=False, choices=None, doc="", separator=None)``."""

    default: Any
    unit: str | None = None
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    choices: tuple | None = None
    doc: str = ""
    separator: str | None = None

    @property
    def kind(self) -> str:
        d = self.default
        if isinstance(d, bool):
            return "flag"
        if isinstance(d, int):
            return "whole number"
        if isinstance(d, float):
            return "number"
        if isinstance(d, str):
            return "word"
        if d is None:
            return "seed"
        if isinstance(d, (list, tuple)) and d and all(_is_number(v) for v in d):
            return "numbers"
        if isinstance(d, (list, tuple)) and all(isinstance(v, str) for v in d):
            return "words"
        return "any"

    def accepts(self) -> str:
        """What the parameter accepts, in words: ``"a number > 0 kg"``."""
        kind = self.kind
        if kind == "numbers":
            text = f"a list of {len(self.default)} finite numbers"
        elif kind == "word" and self.separator and self.choices:
            return f"some of {', '.join(map(str, self.choices))}, separated by {self.separator!r}"
        else:
            text = {"flag": "True or False", "whole number": "a whole number", "number": "a finite number",
                    "word": "a word", "seed": "None or a whole number", "words": "a list of words",
                    "any": "a Python literal"}[kind]
            if kind == "words" and self.choices:
                text = "a non-empty list of words"
        bounds = []
        if kind == "seed" and self.low is None:
            bounds.append(">= 0")
        if self.low is not None:
            bounds.append(f"{'>' if self.low_open else '>='} {self.low:g}")
        if self.high is not None:
            bounds.append(f"<= {self.high:g}")
        if bounds:
            text += (" each" if kind == "numbers" else "") + " " + " and ".join(bounds)
        if self.unit:
            text += f" {self.unit}"
        if self.choices:
            text += f" (one of {', '.join(map(str, self.choices))})"
        return text

    def check(self, scenario: str, name: str, value: Any) -> Any:
        """``value`` if the parameter accepts it, else :class:`ParameterValueError` naming it and what it accepts."""
        if not self._accepts(value):
            raise ParameterValueError(f"scenario {scenario!r}: parameter {name} = {_SHORT.repr(value)} must be "
                                      f"{self.accepts()}")
        return value

    def _accepts(self, v: Any) -> bool:
        kind = self.kind
        if kind == "flag":
            return isinstance(v, bool)
        if kind == "whole number":
            return isinstance(v, int) and not isinstance(v, bool) and self._in_range(v)
        if kind == "number":
            return _is_number(v) and math.isfinite(v) and self._in_range(v)
        if kind == "word" and self.separator and self.choices:
            parts = [p.strip() for p in v.split(self.separator)] if isinstance(v, str) else []
            return bool(parts) and len(set(parts)) == len(parts) and all(p in self.choices for p in parts)
        if kind == "word":
            return isinstance(v, str) and (not self.choices or v in self.choices)
        if kind == "seed":
            return v is None or (isinstance(v, int) and not isinstance(v, bool) and v >= 0 and self._in_range(v))
        if kind == "numbers":
            return (isinstance(v, (list, tuple)) and len(v) == len(self.default)
                    and all(_is_number(x) and math.isfinite(x) and self._in_range(x) for x in v))
        if kind == "words":
            return (isinstance(v, (list, tuple)) and all(isinstance(x, str) for x in v)
                    and (not self.choices or (v and len(set(v)) == len(v) and all(x in self.choices for x in v))))
        return True

    def _in_range(self, x: float) -> bool:
        if self.low is not None and (x <= self.low if self.low_open else x < self.low):
            return False
        return self.high is None or x <= self.high
