"""A :class:`~blocks.symbolic.SymbolicPlant` as a continuous block.

The plant's equations are written once (sympy); this block evaluates the
numeric functions generated from them, and :func:`fmus.export_fmu` turns the
same expressions into an FMU's C code, so the two cannot drift apart.
Port units join the per-element units (:func:`blocks.units.port_unit`).
"""

from __future__ import annotations

import numpy as np

from ..core import Block, BlockError, Port, as_vector
from ..units import port_unit

__all__ = ["PlantBlock"]


class PlantBlock(Block):
    """Continuous block from a symbolic plant: ``dx/dt = f(x, u, p)``, ``y = g(x, u, p)``.

    ``x0`` defaults to the plant's start values; ``params`` override its
    parameter defaults (validated against the plant's ranges).
    """

    splits_outputs = True  # u = None gives the input-free outputs (diagrams.engine.compile evaluates them ahead)

    def __init__(self, plant, x0=None, **params):
        try:
            self.num = plant.numeric(params)
        except ValueError as e:
            raise BlockError(str(e)) from None
        self.plant = plant
        lay = plant.port_layout()
        self.n_states = lay.n_states
        self.x0 = as_vector(plant.x0 if x0 is None else x0, lay.n_states, f"{plant.name}: x0")
        self.set_ports(
            inputs=[Port(p.name, p.size, port_unit(p.units), "; ".join(p.description)) for p in lay.inputs],
            outputs=[Port(p.name, p.size, port_unit(p.units), "; ".join(p.description),
                          depends_on=tuple(lay.feedthrough.get(p.name, ()))) for p in lay.outputs])
        self._cuts = [(p.offset, p.offset + p.size) for p in lay.outputs]
        self._f, self._g, self._p = self.num._f, self.num._g, self.num.p
        n_in = len(lay.inputs)
        if n_in == 1:
            self._flat = lambda u: u[0]
        else:
            self._flat = lambda u: [v for ui in u for v in ui]
        self._u0 = list(plant.u0)
        if lay.n_outputs == lay.n_states and not self.feedthrough and self._is_state_output():
            self.outputs_are_states = len(self.outputs) == 1

    def _is_state_output(self) -> bool:
        x = np.arange(1.0, self.n_states + 1.0)
        return list(self._g(list(x), self._u0, self._p)) == list(x)

    def initial_state(self):
        return self.x0.copy()

    def compute_outputs(self, t, x, u):
        y = self._g(x, self._u0 if u is None else self._flat(u), self._p)
        return tuple(y[a:b] for a, b in self._cuts)

    def derivatives(self, t, x, u):
        return self._f(x, self._flat(u), self._p)
