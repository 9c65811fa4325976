"""MkDocs hook: the docstrings' Sphinx roles read as code in the API reference.

The docstrings use Sphinx's cross-reference roles (``:func:`simulate```, ``:class:`~blocks.core.Block```),
which mkdocstrings passes through as text (``:func:`` then the code). This hook drops the role and,
as Sphinx does for a name that starts with ``~``, keeps only its last part.
"""

from __future__ import annotations

import re

ROLE = re.compile(r":(?:func|meth|class|mod|data|attr|exc|obj|const):<code>(~?)([^<]*)</code>")


def _code(match: re.Match) -> str:
    tilde, name = match.groups()
    return f"<code>{name.rsplit('.', 1)[-1] if tilde else name}</code>"


def on_page_content(html: str, page, config, files) -> str:
    return ROLE.sub(_code, html)
