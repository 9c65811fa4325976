"""The feedthrough order of a flattened diagram: which block outputs are evaluated when.

A *node* is a block's name (all its outputs, evaluated together) or a :class:`Part` (a group of its
outputs that depend on the same inputs). Edges run from the node that gives a signal to every node
of the block it feeds whose outputs depend on that input (FMI's per-output ``dependencies``).

A block is one node unless that makes a false loop: in a strongly connected component of the
block-level graph, every block whose outputs depend on different inputs is split into parts and the
components are found again (the parts are what FMI's dependencies promise; one split suffices,
splitting only removes edges). What is still a component of more than one node, or a node feeding
itself, is an algebraic loop.

A node is evaluated once the inputs its outputs depend on are known; an input that none of them
depends on may not be computed yet then: the block is given its :meth:`~blocks.core.Block.
input_placeholder` there (NaN by default), and the outputs it gives are right whatever that value
is. :mod:`diagrams.engine.compile` and :mod:`diagrams.analysis.model` both order with
:func:`feedthrough_order`.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..graph import sccs

__all__ = ["Part", "Order", "block_of", "ports_of", "reads_of", "feedthrough_order"]


@dataclass(frozen=True)
class Part:
    """Outputs ``outputs`` of block ``block``, evaluated together: they depend on the inputs ``reads``."""

    block: str
    outputs: tuple[str, ...]
    reads: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.block}[{', '.join(self.outputs)}]"


def block_of(node) -> str:
    """The name of the block a node belongs to."""
    return node.block if isinstance(node, Part) else node


def ports_of(blocks: dict, node) -> tuple[str, ...]:
    """The output ports a node evaluates."""
    return node.outputs if isinstance(node, Part) else tuple(p.name for p in blocks[node].outputs)


def reads_of(blocks: dict, node) -> set:
    """The inputs the outputs of a node depend on."""
    if isinstance(node, Part):
        return set(node.reads)
    blk = blocks[node]
    return {i for p in blk.outputs for i in blk.output_dependencies(p.name)}


def _parts(blk, b: str) -> list[Part]:
    """Block ``b``'s outputs grouped by the inputs they depend on (fewest first; ties in port order)."""
    groups: dict[frozenset, list[str]] = {}
    for p in blk.outputs:
        groups.setdefault(frozenset(blk.output_dependencies(p.name)), []).append(p.name)
    order = [p.name for p in blk.inputs]
    parts = [Part(b, tuple(outs), tuple(sorted(deps, key=order.index))) for deps, outs in groups.items()]
    return sorted(parts, key=lambda part: len(part.reads))


@dataclass
class Order:
    """``nodes``; ``edges`` (node -> the nodes that read it); ``components``: ``[(nodes, loop)]`` in
    feedthrough order (``loop``: an algebraic loop); ``parts``: {block: its parts} of the split blocks."""

    nodes: list
    edges: dict
    components: list
    parts: dict


def _graph(blocks: dict, connections: dict, parts: dict):
    nodes = [n for b in blocks for n in parts.get(b, (b,))]
    giver = {(b, port): n for n in nodes for b in (block_of(n),) for port in ports_of(blocks, n)}
    edges = {n: [] for n in nodes}
    for (db, dp), src in connections.items():
        for n in parts.get(db, (db,)):
            if dp in reads_of(blocks, n) and n not in edges[giver[src]]:
                edges[giver[src]].append(n)
    return nodes, edges


def feedthrough_order(blocks: dict, connections: dict) -> Order:
    """The nodes of ``blocks`` (wired ``connections``: (block, input) -> (block, output)) in feedthrough
    order, blocks split into parts only where a false loop needs it (module docstring)."""
    parts: dict = {}
    nodes, edges = _graph(blocks, connections, parts)
    comps = sccs(nodes, edges)
    looped = {b for comp in comps if len(comp) > 1 or comp[0] in edges[comp[0]] for b in comp}
    for b in looped:
        split = _parts(blocks[b], b)
        if len(split) > 1:
            parts[b] = split
    if parts:
        nodes, edges = _graph(blocks, connections, parts)
        comps = sccs(nodes, edges)
    position = {n: i for i, n in enumerate(nodes)}
    components = []
    for comp in comps[::-1]:
        comp = sorted(comp, key=position.__getitem__)
        components.append((comp, len(comp) > 1 or comp[0] in edges[comp[0]]))
    return Order(nodes, edges, components, parts)
