"""A diagram of blocks with equations composed into one :class:`~blocks.symbolic.SymbolicSystem`.

``Diagram.as_system(name)`` calls :func:`compose`: every block gives its equations
(``as_symbolic()``), its symbols are renamed ``block.name`` (a subsystem's blocks ``sub.block.name``),
and each input is replaced by the expression of the output that drives it, in feedthrough order, so
the system's derivatives and outputs are functions of its states, held values, exposed inputs and
parameters only. The diagram's exposed inputs and outputs are the system's; its blocks' parameters
(with the values the blocks hold) its parameters; their states its states.

Discrete blocks keep the master's semantics: their outputs are held values, refreshed at each hit
from the signals at the hit (where an upstream discrete block's output is the one refreshed at the
same hit) and then the discrete states are updated. All discrete blocks must share one clock.

Refused, naming the block or port: a block whose name is not an identifier (its variables' names are
FMI structured names, ``block.name``), a block without equations (a Python-only block, an FMU), a
co-simulation block, discrete blocks on different clocks, an input neither connected nor exposed,
an algebraic loop.
"""

from __future__ import annotations

import sympy as sp

from blocks.symbolic import Constraint, Input, Output, State, SymbolicParameter, SymbolicSystem
from blocks.symbolic.plant import as_identifier, is_identifier

from .errors import DiagramError

__all__ = ["compose"]


class _Composer:
    def __init__(self, diagram, flat):
        self.flat = flat
        self.time = sp.Dummy("t")
        self.models, self.renames, self.clock = {}, {}, None
        for b, blk in flat.blocks.items():
            self._take(b, blk)
        self.exposed: dict[tuple[str, str], list] = {}  # (block, port) -> the system input symbols
        self.inputs = [self._input(diagram, name, targets) for name, targets in diagram.exposed_inputs.items()]
        self.memo: dict = {}
        self.busy: list = []

    # -- the blocks' models, renamed --------------------------------------------------------------
    def _take(self, b, blk):
        if not all(is_identifier(part) for part in b.split("/")):
            raise DiagramError(f"block {b!r}: its name is not an identifier (ASCII letters, digits, _; not first a "
                               "digit), which the FMI structured names of its variables (block.name) need; "
                               "rename the block")
        what = f"block '{b}' ({type(blk).__name__})"
        if blk.cosim:
            raise DiagramError(f"{what} is a co-simulation block: its equations are not known here, so it "
                               "cannot be composed into one model")
        sym = blk.as_symbolic()
        if sym is None:
            raise DiagramError(f"{what} has no equations (as_symbolic() gives None): it cannot be composed "
                               "into one model's C (a Python-only block; an FMU goes beside the composed "
                               "model in an SSP, diagrams.ssp.export_ssp)")
        model = sym.model
        if model.is_discrete:
            clock = (model.sample_time, model.offset)
            if self.clock is not None and clock != self.clock[0]:
                raise DiagramError(f"{what} samples every {clock[0]:g} s from {clock[1]:g} s but block "
                                   f"'{self.clock[1]}' every {self.clock[0][0]:g} s from {self.clock[0][1]:g} s: "
                                   "an exported model has one clock")
            self.clock = self.clock or (clock, b)
        path = b.replace("/", ".")
        rename = {s: sp.Symbol(f"{path}.{s.name}") for s in model.state_symbols + model.parameter_symbols}
        if model.time is not None:
            rename[model.time] = self.time
        self.models[b] = (sym, model, path)
        self.renames[b] = rename

    def _input(self, diagram, name, targets):
        if not is_identifier(name):
            raise DiagramError(f"exposed input {name!r} is not an identifier: it cannot name an FMU variable")
        dsts = []
        for b, p in targets:
            dsts += self.flat.inner_inputs.get((b, p), [(b, p)])
        b0, p0 = dsts[0]
        spec = self.models[b0][1].port_layout().input(p0)
        symbols = [sp.Symbol(name if spec.size == 1 else f"{name}[{k + 1}]") for k in range(spec.size)]
        for dst in dsts:
            self.exposed[dst] = symbols
        port = next(p for p in diagram.inputs if p.name == name)
        return Input(name, symbols, start=spec.start, unit=spec.units,
                     description=port.description or [f"drives {', '.join(f'{b}.{p}' for b, p in dsts)}"] * spec.size)

    # -- signals ---------------------------------------------------------------------------------
    def inputs_of(self, b, fresh, needed):
        """{input symbol of block b: its expression} for the symbols in ``needed``."""
        model = self.models[b][1]
        out = {}
        for spec in model.port_layout().inputs:
            symbols = model.input_symbols[spec.slice]
            if not set(symbols) & needed:
                continue
            exprs = self.exposed.get((b, spec.name))
            if exprs is None:
                src = self.flat.connections.get((b, spec.name))
                if src is None:
                    raise DiagramError(f"input '{b}.{spec.name}' is neither connected nor exposed: wire it, or "
                                       f"expose it with diagram.expose_input(NAME, '{b}.{spec.name}')")
                exprs = self.port(*src, fresh)
            out.update(zip(symbols, exprs))
        return out

    def close(self, b, exprs, fresh):
        """``exprs`` of block b with its symbols renamed and its inputs replaced by their signals."""
        needed = set().union(*(e.free_symbols for e in exprs)) if exprs else set()
        subs = {**self.renames[b], **self.inputs_of(b, fresh, needed)}
        return [e.xreplace(subs) for e in exprs]

    def port(self, b, pname, fresh):
        """The expressions of output ``pname`` of block ``b``: between hits (``fresh`` False, a discrete
        block's held values) or at a hit (``fresh``: every discrete output refreshed)."""
        key = (b, pname, fresh)
        if key in self.memo:
            return self.memo[key]
        sym, model, path = self.models[b]
        spec = model.port_layout().output(pname)
        if model.is_discrete and not fresh:
            self.memo[key] = [sp.Symbol(f"{path}.{n}") for n in spec.names]
            return self.memo[key]
        if key in self.busy:
            loop = [k[0] for k in self.busy[self.busy.index(key):]]
            raise DiagramError(f"algebraic loop through blocks {', '.join(dict.fromkeys(loop))}: an exported model "
                               "needs an explicit order (break the loop with a state or a delay)")
        self.busy.append(key)
        self.memo[key] = self.close(b, list(model.output_expressions[spec.slice]), fresh)
        self.busy.pop()
        return self.memo[key]

    # -- the system ------------------------------------------------------------------------------
    def system(self, diagram, name):
        states, derivs, dstates, updates, held, held_values, params, constraints = [], [], [], [], [], [], [], []
        for b, (sym, model, path) in self.models.items():
            rename = self.renames[b]
            values = dict(zip(model.parameter_names, sym.params_values))
            params += [SymbolicParameter(rename[p.symbol], values[p.name], p.unit, p.min, p.max,
                                         f"{b}: {p.description or p.name}") for p in model.parameters]
            constraints += [Constraint(c.condition.xreplace(rename), f"block '{b}': {c.message}")
                            for c in model.constraints]
            own = [State(rename[s.symbol], float(v), s.unit, f"{b}: {s.description or s.name}")
                   for s, v in zip(model.states + model.discrete_states, sym.x0)]
            if not model.is_discrete:
                states += own
                derivs += self.close(b, list(model.derivative_expressions), False)
                continue
            dstates += own
            updates += self.close(b, list(model.update_expressions), True)
            for spec in model.port_layout().outputs:
                fresh = self.port(b, spec.name, True)
                for k, n in enumerate(spec.names):
                    held.append(State(sp.Symbol(f"{path}.{n}"), 0.0, spec.units[k],
                                      f"{b}: output {n}, held between hits"))
                    held_values.append(fresh[k])
        outputs = []
        for oname, (b, p) in diagram.exposed_outputs.items():
            if not is_identifier(oname):
                raise DiagramError(f"exposed output {oname!r} is not an identifier: it cannot name an FMU variable")
            b, p = self.flat.inner_outputs.get((b, p), (b, p))
            spec = self.models[b][1].port_layout().output(p)
            port = next(q for q in diagram.outputs if q.name == oname)
            outputs.append(Output(oname, self.port(b, p, False), spec.units, port.description or spec.description))
        if not outputs:
            raise DiagramError("the diagram exposes no output: expose what the model gives with "
                               "diagram.expose_output(NAME, 'block.port')")
        clock = self.clock[0] if self.clock else (None, 0.0)
        uses_time = any(model.time is not None for _, model, _ in self.models.values())
        try:
            parts = "; ".join(f"{b}: {model.description}" for b, (_, model, _) in self.models.items())
            return SymbolicSystem(name, f"{diagram.name or name}, {len(self.models)} blocks composed ({parts})",
                                  states=states, derivatives=derivs, inputs=self.inputs, outputs=outputs,
                                  parameters=params, discrete_states=dstates, updates=updates, held=held,
                                  held_values=held_values, sample_time=clock[0], offset=clock[1],
                                  time=self.time if uses_time else None, constraints=constraints)
        except ValueError as error:
            raise DiagramError(str(error)) from None


def compose(diagram, flat, name: str | None = None) -> SymbolicSystem:
    """The equations of ``diagram`` (flattened as ``flat``) as one system named ``name`` (the diagram's
    name made an identifier if None); DiagramError for what cannot be composed (module docstring)."""
    if name is None:
        name = as_identifier(diagram.name or "diagram")
    elif not is_identifier(name):
        raise DiagramError(f"model name {name!r} is not a C identifier (letters, digits, _; not first a digit)")
    composer = _Composer(diagram, flat)
    return composer.system(diagram, name)
