"""How something read from outside appears in a message: on one line, and short.

An entry's name, an attribute's value or a parser's complaint may hold newlines, control characters or a
megabyte of text; a message quotes it through :func:`shown` (``repr``, cut) or :func:`one_line` (its
whitespace collapsed, cut), so that every refusal stays one readable line.
"""

from __future__ import annotations

__all__ = ["shown", "one_line"]

#: characters of a quoted value or of a parser's message kept in a refusal
LONGEST = 120


def shown(value, limit: int = LONGEST) -> str:
    """``repr(value)`` (escapes included: no newline, no control character), cut to ``limit`` characters."""
    text = repr(value)
    if len(text) <= limit:
        return text
    return text[: limit - 4] + "..." + text[-1] if text[-1] in "'\"" else text[: limit - 3] + "..."


def one_line(text, limit: int = 4 * LONGEST) -> str:
    """``str(text)`` with every run of whitespace (newlines included) one space, cut to ``limit`` characters."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."
