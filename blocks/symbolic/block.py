"""A :class:`~blocks.symbolic.SymbolicPlant` as a block: continuous, discrete or algebraic.

The equations are written once (sympy); this block evaluates the numeric functions
generated from them (``sympy.lambdify`` with common subexpressions), the master fuses
connected symbolic blocks into generated C (``diagrams.engine.native``), and
:func:`fmus.export_fmu` turns the same expressions into an FMU's C code, so none of
them can drift apart. Port units join the per-element units (:func:`blocks.units.port_unit`);
each output's feedthrough is read off its expressions.
"""

from __future__ import annotations

import numpy as np

from ..core import Block, BlockError, Port, as_vector
from ..units import port_unit

__all__ = ["SymbolicBlock", "PlantBlock"]


class SymbolicBlock(Block):
    """A block from symbolic equations (``model``: a :class:`~blocks.symbolic.SymbolicPlant`).

    Continuous model: ``dx/dt = f(t, x, u, p)``, ``y = g(t, x, u, p)``; discrete model:
    ``x[k+1] = F(t_k, x[k], u, p)`` and ``y = g(t_k, x[k], u, p)`` at its sample hits (the
    model's ``sample_time`` and ``offset``), held in between; algebraic: ``y = g(t, u, p)``.
    Ports, units and per-output feedthrough are the model's; a subclass may declare its ports
    as class attributes (same names and sizes) to keep their units and descriptions. ``x0`` defaults to the model's
    start values; ``params`` override its parameter defaults (validated against its ranges
    and constraints). ``params_values`` holds the values in the model's parameter order.
    """

    def __init__(self, model, x0=None, **params):
        try:
            self.num = model.numeric(params)
        except ValueError as e:
            raise BlockError(str(e)) from None
        self.model = model
        lay = model.port_layout()
        n = len(model.state_symbols)
        if model.is_discrete:
            self.n_dstates, self.sample_time, self.offset = n, model.sample_time, model.offset
        else:
            self.n_states = n
        self.x0 = as_vector(model.x0 if x0 is None else x0, n, f"{model.name}: x0") if n else np.zeros(0)
        inputs = [Port(p.name, p.size, port_unit(p.units), "; ".join(p.description)) for p in lay.inputs]
        outputs = [Port(p.name, p.size, port_unit(p.units), "; ".join(p.description),
                        depends_on=tuple(lay.feedthrough.get(p.name, ()))) for p in lay.outputs]
        self.set_ports(inputs=_declared(self, "inputs", inputs), outputs=_declared(self, "outputs", outputs))
        self._cuts = [(p.offset, p.offset + p.size) for p in lay.outputs]
        self.params_values = self.num.p
        self._f, self._g = self._on_first_call("f"), self._on_first_call("g")
        self._looped = model.replicas is not None and model.replicas.loop  # numpy arrays of many copies
        if len(lay.inputs) == 1:
            self._flat = lambda u: u[0]
        else:
            self._flat = np.concatenate if self._looped else (lambda u: [v for ui in u for v in ui])
        self._u0 = np.asarray(model.u0, dtype=float) if self._looped else list(model.u0)
        if self.n_states and lay.n_outputs == n and not self.feedthrough and self._is_state_output():
            self.outputs_are_states = len(self.outputs) == 1

    @property
    def plant(self):
        """The model (the name PlantBlock users know)."""
        return self.model

    def _on_first_call(self, which):
        """A stand-in for the lambdified ``f`` or ``g`` that puts the real one in its place at its
        first call (lambdify costs time a run on the C backend never needs). The n copies of one model
        (``model.replicas``) are evaluated on numpy arrays of the copies."""
        def first(*args):
            model = self.model
            fn = model.replicas.function(which) if self._looped else model.function(which, self.num.backend)
            setattr(self, f"_{which}", fn)
            return fn(*args)
        return first

    def _is_state_output(self) -> bool:
        return tuple(self.model.output_expressions) == tuple(self.model.state_symbols)

    def initial_state(self):
        return self.x0.copy()

    def as_symbolic(self):
        """Itself (a subclass that keeps a numeric fast path without equations sets ``model = None``)."""
        return self if self.model is not None else None

    def input_placeholder(self, port):
        """The input's start value (the model's ``u0``): its other outputs are computed with it while it
        is not known yet (a NaN could stop a ``floor``)."""
        a = sum(p.size for p in self.inputs[:self.inputs.index(port)])
        return self._u0[a:a + port.size]

    def compute_outputs(self, t, x, u):
        y = self._g(t, () if x is None else x, self._u0 if u is None else self._flat(u), self.params_values)
        return tuple(y[a:b] for a, b in self._cuts)

    def derivatives(self, t, x, u):
        return self._f(t, x, self._flat(u), self.params_values)

    def update(self, t, xd, u):
        return self._f(t, xd, self._flat(u), self.params_values)


def _declared(block, kind, derived):
    """The ports a subclass declares on its class (units, descriptions), with the model's feedthrough.

    A subclass that keeps the ports of a hand-written predecessor declares them as class attributes;
    their names and sizes must be the model's (else BlockError); ``depends_on`` is always the model's."""
    declared = getattr(type(block), kind)
    if not declared:
        return derived
    if [(p.name, p.size) for p in declared] != [(p.name, p.size) for p in derived]:
        raise BlockError(f"{block.describe()}: declared {kind} {[(p.name, p.size) for p in declared]} differ from "
                         f"the model's {[(p.name, p.size) for p in derived]}")
    return [Port(d.name, d.size, d.unit, d.description, depends_on=m.depends_on) for d, m in zip(declared, derived)]


#: The continuous-plant block of earlier releases: the same class.
PlantBlock = SymbolicBlock
