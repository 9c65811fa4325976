"""The defects the random diagrams found in code this branch does not change (``diagrams/engine``,
``diagrams/analysis``, ``fmus/importer``): each shown by a plain test in
``tests/diagrams/engine/test_drawn_defects.py`` (a strict xfail), and assumed away here by the properties it would fail, so that they keep finding
the others.

Each entry says which properties it concerns and when a drawn diagram can show it (a predicate on the
built diagram, as narrow as its diagnosis allows). When a fix lands, its xfail passes and fails the
suite (strict): delete the entry here and the mark there.

``python -m tests.diagrams.random.census --no-dodge`` counts what the entries hide.
"""

from __future__ import annotations

import os

from hypothesis.errors import UnsatisfiedAssumption

from diagrams.graph import flatten

__all__ = ["DEFECTS", "KnownDefect", "dodge"]


class KnownDefect(UnsatisfiedAssumption):
    """A draw that would show a known defect (its name): rejected, and counted as such by the census."""

    def __init__(self, name: str):
        super().__init__(name)
        self.name = name


#: name -> (the plain test that shows it, the properties it concerns, predicate(diagram, flat, dt)); none
#: open now (the last, a model-exchange FMU's first hit before its inputs, fixed in fmus/importer/block.py)
DEFECTS: dict = {}

#: Off (``RANDOM_DIAGRAMS_NO_DODGE=1``, the census's ``--no-dodge``): every draw is checked.
ACTIVE = os.environ.get("RANDOM_DIAGRAMS_NO_DODGE", "") in ("", "0")


def dodge(prop: str, diagram, dt: float = 0.01) -> None:
    """Reject the draw (:class:`KnownDefect`) if ``diagram`` (run at master step ``dt``) may show a known
    defect of property ``prop``."""
    if not ACTIVE:
        return
    flat = flatten(diagram)
    for name, (_, props, present) in DEFECTS.items():
        if prop in props and present(diagram, flat, dt):
            raise KnownDefect(name)
