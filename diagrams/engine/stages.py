"""What a solver stage evaluates (between communication points): the blocks with continuous states
and the non-sampled blocks upstream of them. A sampled block is held between its hits, so what
feeds it only is read at its hits (the major pass), not in a stage. One rule for the generated
Python (:mod:`.codegen`) and the fused C (:mod:`.native.source`)."""

from __future__ import annotations

__all__ = ["upstream", "stage_blocks"]


def upstream(compiled, targets) -> set:
    """The non-sampled blocks whose outputs the ``targets``' inputs need, through non-sampled blocks."""
    c, needed = compiled, set()
    todo = [c.connections[(b, p.name)][0] for b in targets for p in c.blocks[b].inputs]
    while todo:
        b = todo.pop()
        if b in needed or b in c.timing:
            continue
        needed.add(b)
        todo.extend(c.connections[(b, p.name)][0] for p in c.blocks[b].inputs)
    return needed


def stage_blocks(compiled) -> set:
    """The blocks a stage evaluates: the continuous ones and :func:`upstream` of them."""
    continuous = [b for b, blk in compiled.blocks.items() if blk.n_states]
    return set(continuous) | upstream(compiled, continuous)
