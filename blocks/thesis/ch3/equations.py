"""What chapter 3's N-robot blocks share when written as equations (sympy).

* :data:`SYMBOLIC_MAX_ROBOTS`: above this N the chapter-3 controller keeps its hand-written numpy
  path and builds no model (its graph coupling makes the model O(N^2) sympy work: see the numbers
  in docs/thesis/chapter-3.md and CHANGELOG.md), and the robot blocks, whose copies are independent,
  are evaluated as one loop over the robots (:mod:`.robots`); :func:`wants_equations` decides.
* :func:`declared_ports`: a symbolic block's ports re-declared with the block's own
  descriptions and port units, keeping the feedthrough its model derived.
"""

from __future__ import annotations

from ...core import Port

__all__ = ["SYMBOLIC_MAX_ROBOTS", "wants_equations", "declared_ports"]

SYMBOLIC_MAX_ROBOTS = 20
"""Largest N for which the chapter-3 controller is built from its equations (else numpy) and the
robots' copies are written out (else a loop over the robots)."""


def wants_equations(n: int) -> bool:
    """True when the controller of ``n`` robots is built from its equations and their robots' copies
    are written out (n <= SYMBOLIC_MAX_ROBOTS)."""
    return n <= SYMBOLIC_MAX_ROBOTS


def declared_ports(block, inputs: list[Port], outputs: list[Port], keep_feedthrough: bool = True) -> None:
    """Set ``block``'s ports to ``inputs``/``outputs`` (names and sizes must match the model's),
    each output keeping the ``depends_on`` the model's expressions gave it (``keep_feedthrough``),
    else the one declared in ``outputs``."""
    deps = {p.name: p.depends_on for p in (block.outputs if keep_feedthrough else outputs)}
    if [p.name for p in block.inputs] != [p.name for p in inputs] or sorted(deps) != sorted(p.name for p in outputs):
        raise AssertionError(f"{type(block).__name__}: declared ports do not match the model's")  # pragma: no cover
    block.set_ports(inputs=inputs,
                    outputs=[Port(p.name, p.size, p.unit, p.description, depends_on=deps[p.name]) for p in outputs])
