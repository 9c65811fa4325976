"""The nodes of a compiled diagram's feedthrough order: a block's name, or ``(PRE, name)`` for the
node that evaluates its input-free outputs ahead of its inputs (:mod:`diagrams.engine.compile`)."""

from __future__ import annotations

__all__ = ["PRE", "block_of"]

#: Tag of the node that evaluates a block's input-free outputs ahead of the rest: ``(PRE, name)``.
PRE = "pre"


def block_of(node) -> str:
    """The name of the block a node belongs to."""
    return node[1] if isinstance(node, tuple) else node
