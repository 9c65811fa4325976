"""The defects the random diagrams found in code this branch does not change (``diagrams/engine``,
``diagrams/analysis``, ``fmus/importer``): each shown by a plain test in ``tests/diagrams/engine/test_drawn_defects.py``
(a strict xfail), and assumed away here by the properties it would fail, so that they keep finding
the others.

Each entry says which properties it concerns and when a drawn diagram can show it (a predicate on the
built diagram, as narrow as its diagnosis allows). When a fix lands, its xfail passes and fails the
suite (strict): delete the entry here and the mark there.

``python -m tests.diagrams.random.census --no-dodge`` counts what the entries hide.
"""

from __future__ import annotations

import os

from hypothesis.errors import UnsatisfiedAssumption

from diagrams.graph import flatten, sccs

__all__ = ["DEFECTS", "KnownDefect", "dodge"]


class KnownDefect(UnsatisfiedAssumption):
    """A draw that would show a known defect (its name): rejected, and counted as such by the census."""

    def __init__(self, name: str):
        super().__init__(name)
        self.name = name


def _loop_feeds_an_input_no_output_reads(flat) -> bool:
    """An algebraic loop whose signals reach, through any wires, an input that none of its block's outputs
    depends on (a TransportDelay's, a state's only): the stages may solve the loop on one backend only."""
    blocks, conns = flat.blocks, flat.connections
    edges = {b: set() for b in blocks}
    for (db, dp), (sb, _) in conns.items():
        if any(dp in blocks[db].output_dependencies(o.name) for o in blocks[db].outputs):
            edges[sb].add(db)
    loops = {b for comp in sccs(list(blocks), edges) for b in comp if len(comp) > 1 or comp[0] in edges[comp[0]]}
    reach, todo = set(), list(loops)
    while todo:
        b = todo.pop()
        for (db, dp), (sb, _) in conns.items():
            if sb != b:
                continue
            if not any(dp in blocks[db].output_dependencies(o.name) for o in blocks[db].outputs):
                return True
            if db not in reach:
                reach.add(db)
                todo.append(db)
    return False


def _plant_without_inputs_or_states(flat) -> bool:
    """A block with equations (a SymbolicBlock) and no inputs, or no continuous states."""
    return any(hasattr(blk, "num") and not (blk.inputs and blk.n_states) for blk in flat.blocks.values())


def _sampled_with_inputs_at_t0(flat) -> bool:
    """A sampled block with inputs whose first hit is at t0 = 0 (its offset 0): as a model-exchange FMU it
    takes that hit before its inputs are set."""
    return any(blk.sample_time is not None and blk.inputs and blk.offset == 0.0 for blk in flat.blocks.values())


def _no_exposed_inputs(diagram, flat) -> bool:
    return not diagram.exposed_inputs


#: name -> (the plain test that shows it, the properties it concerns, predicate(diagram, flat))
DEFECTS = {
    "a loop solved in the C stages only": (
        "test_a_loop_behind_a_delay_has_the_bits_of_python_on_the_c_backend", {"backends"},
        lambda d, flat: _loop_feeds_an_input_no_output_reads(flat)),
    "linearize: a plant without inputs or states": (
        "test_linearize_takes_a_block_with_equations_and_no_inputs_or_no_states", {"linearize"},
        lambda d, flat: _plant_without_inputs_or_states(flat)),
    "a model-exchange FMU's first hit before its inputs": (
        "test_a_sampled_block_as_a_model_exchange_fmu_takes_its_inputs_at_its_first_hit", {"ssp"},
        lambda d, flat: _sampled_with_inputs_at_t0(flat)),
    "linearize: no exposed inputs": (
        "test_linearize_takes_a_diagram_without_exposed_inputs", {"linearize"}, _no_exposed_inputs),
}

#: Off (``RANDOM_DIAGRAMS_NO_DODGE=1``, the census's ``--no-dodge``): every draw is checked.
ACTIVE = os.environ.get("RANDOM_DIAGRAMS_NO_DODGE", "") in ("", "0")


def dodge(prop: str, diagram) -> None:
    """Reject the draw (:class:`KnownDefect`) if ``diagram`` may show a known defect of property ``prop``."""
    if not ACTIVE:
        return
    flat = flatten(diagram)
    for name, (_, props, present) in DEFECTS.items():
        if prop in props and present(diagram, flat):
            raise KnownDefect(name)
