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

from diagrams.graph import flatten

__all__ = ["DEFECTS", "KnownDefect", "dodge"]


class KnownDefect(UnsatisfiedAssumption):
    """A draw that would show a known defect (its name): rejected, and counted as such by the census."""

    def __init__(self, name: str):
        super().__init__(name)
        self.name = name


def _loops_in_a_stage(diagram, dt: float) -> set:
    """The loop solvers the generated ``stage`` calls on each backend (read off its source)."""
    import re
    import warnings

    from diagrams import AlgebraicLoopWarning, compile_diagram

    found = []
    for backend in ("python", "c"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AlgebraicLoopWarning)
            source = compile_diagram(diagram, dt, backend=backend).source
        stage = source.split("def stage(", 1)[1].split("\ndef ", 1)[0]
        found.append(set(re.findall(r"\bloop\d+\(", stage)))
    return found[0] ^ found[1]


def _unset_signals(diagram, dt: float) -> dict:
    """{generated function: the signals it reads before it sets them} of the C backend's compiled diagram
    (read off its source: a signal ``s<i>`` is a local, set by an assignment)."""
    import ast
    import warnings

    from diagrams import AlgebraicLoopWarning, compile_diagram

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AlgebraicLoopWarning)
        compiled = compile_diagram(diagram, dt, backend="c")
    if compiled.native is not None and compiled.native.whole:
        return {}  # its loop is C: the Python functions are never written
    found = {}
    for fn in ast.parse(compiled.source).body:
        if not isinstance(fn, ast.FunctionDef):
            continue
        assigned, unset = set(), set()
        for stmt in fn.body:
            for node in ast.walk(stmt):
                if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id[:1] == "s" and \
                        node.id[1:].isdigit() and node.id not in assigned:
                    unset.add(node.id)
            for node in ast.walk(stmt):
                if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                    assigned.add(node.id)
        if unset:
            found[fn.name] = sorted(unset)
    return found


def _plant_without_inputs_or_states(flat) -> bool:
    """A block with equations (a SymbolicBlock) and no inputs, or no continuous states."""
    return any(hasattr(blk, "num") and not (blk.inputs and blk.n_states) for blk in flat.blocks.values())


def _sampled_with_inputs_at_t0(flat) -> bool:
    """A sampled block with inputs whose first hit is at t0 = 0 (its offset 0): as a model-exchange FMU it
    takes that hit before its inputs are set."""
    return any(blk.sample_time is not None and blk.inputs and blk.offset == 0.0 for blk in flat.blocks.values())


def _no_exposed_inputs(diagram, flat, dt) -> bool:
    return not diagram.exposed_inputs


#: name -> (the plain test that shows it, the properties it concerns, predicate(diagram, flat, dt))
DEFECTS = {
    "a loop solved in the C stages only": (
        "test_a_loop_behind_a_delay_has_the_bits_of_python_on_the_c_backend", {"backends"},
        lambda d, flat, dt: bool(_loops_in_a_stage(d, dt))),
    "a generated function reads a signal it does not set": (
        "test_a_relay_before_a_fused_integrator_and_a_hold_runs_on_the_c_backend", {"backends"},
        lambda d, flat, dt: bool(_unset_signals(d, dt))),
    "linearize: a plant without inputs or states": (
        "test_linearize_takes_a_block_with_equations_and_no_inputs_or_no_states", {"linearize"},
        lambda d, flat, dt: _plant_without_inputs_or_states(flat)),
    "a model-exchange FMU's first hit before its inputs": (
        "test_a_sampled_block_as_a_model_exchange_fmu_takes_its_inputs_at_its_first_hit", {"ssp"},
        lambda d, flat, dt: _sampled_with_inputs_at_t0(flat)),
    "linearize: no exposed inputs": (
        "test_linearize_takes_a_diagram_without_exposed_inputs", {"linearize"}, _no_exposed_inputs),
}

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
