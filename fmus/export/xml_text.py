"""What XML 1.0 can hold: the characters of its ``Char`` production (tab, newline, carriage return,
U+0020-U+D7FF, U+E000-U+FFFD, U+10000-U+10FFFF). Any other (a control character such as U+0001 or
ESC, a NUL, U+FFFE/U+FFFF, a lone surrogate) cannot be written even as a character reference, so a
name, a unit or a description holding one is refused before a file is written, with the culprit named
(FMPy's and lxml's own message named only a line and a column). Used for modelDescription.xml here and
for the SSP files (:mod:`diagrams.ssp.write`).
"""

from __future__ import annotations

import re
from functools import cache

__all__ = ["xml_problem"]


@cache
def _not_xml() -> re.Pattern:
    """The pattern of a character XML 1.0 cannot hold, compiled at first use (11 ms: not at import)."""
    return re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_problem(text: str) -> str | None:
    """None if XML 1.0 can hold ``text``, else why not, for a message: ``"holds U+0001 at character 4,
    which XML 1.0 cannot hold"``."""
    found = _not_xml().search(str(text))
    if found is None:
        return None
    return f"holds U+{ord(found.group()):04X} at character {found.start()}, which XML 1.0 cannot hold"
