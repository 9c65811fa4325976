"""Text from outside in generated C: the one way a name, a unit, a description or a message enters a
C source, as a string literal (:func:`c_string`) or inside a comment (:func:`c_comment`).

Whatever the text holds, the C means the same: a ``"`` or a ``\\`` does not end or bend the literal,
``??/`` (a trigraph for ``\\`` where the compiler reads trigraphs: ``-std=c99``) and the other
trigraphs are not formed, a newline or another control character does not break the line, a letter
beyond ASCII is its UTF-8 bytes (so the source is ASCII whatever the compiler's charset), and a ``*/``
does not end a comment. A literal made here is never a printf format: pass it as the argument of a
``"%s"`` (a ``%`` in it is then printed as it is), never as the format itself.
"""

from __future__ import annotations

import re

__all__ = ["c_string", "c_comment"]

#: the bytes written as themselves in a literal: printable ASCII but the quote, the backslash and the
#: question mark (which starts every trigraph)
_PLAIN = frozenset(range(0x20, 0x7F)) - {ord('"'), ord("\\"), ord("?")}
_NAMED = {ord('"'): '\\"', ord("\\"): "\\\\", ord("?"): "\\?", ord("\n"): "\\n", ord("\t"): "\\t"}

#: what may stay in a comment: letters, digits and plain punctuation (no ``*``, no ``?``, no ``\\``)
_UNSAFE_IN_COMMENT = re.compile(r"[^A-Za-z0-9_ .,:;()\[\]{}<>=+/-]")


def c_string(text: str) -> str:
    """``text`` as a C string literal (with its quotes) that holds exactly its UTF-8 bytes: ``"``, ``\\``
    and ``?`` escaped, newline and tab as ``\\n`` and ``\\t``, every other byte outside printable ASCII
    as a three-digit octal escape (``é`` is ``\\303\\251``; three digits, so a digit after it is not read
    into it). A lone surrogate, which UTF-8 cannot hold, is written as ``?``."""
    data = str(text).encode("utf-8", errors="replace")
    return '"' + "".join(chr(b) if b in _PLAIN else _NAMED.get(b, f"\\{b:03o}") for b in data) + '"'


def c_comment(text: str) -> str:
    """``text`` fit for the inside of a C comment: every character but letters, digits and plain
    punctuation (``*``, ``?``, ``\\``, a newline, a letter beyond ASCII...) becomes ``_``, so no ``*/``
    ends the comment and no trigraph or line splice forms one."""
    return _UNSAFE_IN_COMMENT.sub("_", str(text))
