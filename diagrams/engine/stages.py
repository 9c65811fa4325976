"""What a solver stage evaluates (between communication points): the blocks with continuous states
and the non-sampled blocks upstream of them. A sampled block is held between its hits, so what
feeds it only is read at its hits (the major pass), not in a stage. One rule for the generated
Python (:mod:`.codegen`) and the fused C (:mod:`.native.source`)."""

from __future__ import annotations

__all__ = ["upstream", "stage_blocks"]


def upstream(compiled, targets, every_input: bool = True) -> set:
    """The non-sampled blocks whose outputs the ``targets``' inputs need (all of them; with
    ``every_input`` False, those the targets' outputs depend on), through non-sampled blocks: of a block
    on the way, the inputs its outputs depend on, and all of them where it has states (its derivatives
    read them). An input no output of its block depends on is not needed to give those outputs (a delay's)."""
    c, needed = compiled, set()
    todo = [c.connections[(b, p)][0] for b in targets for p in _reads(c, b, every_input)]
    while todo:
        b = todo.pop()
        if b in needed or b in c.timing:
            continue
        needed.add(b)
        todo.extend(c.connections[(b, p)][0] for p in _reads(c, b, False))
    return needed


def _reads(c, b, every_input: bool) -> list[str]:
    blk = c.blocks[b]
    if every_input or blk.n_states:
        return [p.name for p in blk.inputs]
    deps = {i for o in blk.outputs for i in blk.output_dependencies(o.name)}
    return [p.name for p in blk.inputs if p.name in deps]


def stage_blocks(compiled) -> set:
    """The blocks a stage evaluates: the continuous ones and :func:`upstream` of them."""
    continuous = [b for b, blk in compiled.blocks.items() if blk.n_states]
    return set(continuous) | upstream(compiled, continuous)
