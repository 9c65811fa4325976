"""A whole model as equations: what an exported FMU carries.

A `SymbolicSystem` is one block's model (a :class:`SymbolicPlant` with its parameter values and
initial state) or a whole diagram of symbolic blocks composed into one (``Diagram.as_system()``):

* continuous states ``x``:   dx/dt = f(t, x, h, u, p)
* outputs:                   y = g(t, x, h, u, p)
* on one clock, hits ``t_k = offset + k * sample_time``, discrete states ``xd`` and held values ``h``
  (the outputs of the discrete blocks, zero-order held between hits):

      h  := H(t_k, x, xd, u, p)        both from the values just before the hit,
      xd := F(t_k, x, xd, u, p)        as the master does at a sample hit (outputs, then updates)

``h`` starts at its ``start`` (0: the master holds a discrete block's outputs at 0 until its first
hit). ``f`` and ``g`` read the discrete part through ``h`` only; ``H`` and ``F`` read no ``h`` (at a
hit every held value is refreshed, so its fresh expression is what the others see).

Names are the FMU's variable names: a diagram's parameters are ``block.param``, its states
``block.state``, its held values ``block.port`` (``block.port[i]`` for an element). Symbols may be
any sympy Symbols; the C printer indexes them.
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace
from typing import Mapping, Sequence

import sympy as sp

from .plant import (Constraint, Input, Output, State, SymbolicParameter, SymbolicPlant, _flatten_ports,
                    chain_jacobian, dependencies, is_identifier)

__all__ = ["SymbolicSystem"]

_JACOBIANS = ("dfdx", "dfdu", "dgdx", "dgdu")


class SymbolicSystem:
    """A model for export: continuous states, one clock of discrete states and held values, inputs,
    outputs and parameters (see the module docstring).

    name : a C identifier (the FMU's model identifier).
    states, discrete_states, held : `State` objects (names, starts, units, descriptions).
    derivatives, updates, held_values : one expression per state, discrete state, held value.
    inputs, outputs : `Input` / `Output` ports; parameters : `SymbolicParameter` (defaults are the values).
    sample_time, offset : the clock (s), needed when there are discrete states or held values.
    time : the symbol of t in the expressions, if any.
    """

    def __init__(self, name: str, description: str, *, states: Sequence[State] = (),
                 derivatives: Sequence = (), inputs: Sequence[Input] = (), outputs: Sequence[Output] = (),
                 parameters: Sequence[SymbolicParameter] = (), discrete_states: Sequence[State] = (),
                 updates: Sequence = (), held: Sequence[State] = (), held_values: Sequence = (),
                 sample_time: float | None = None, offset: float = 0.0, time: sp.Symbol | None = None,
                 constraints: Sequence[Constraint] = ()) -> None:
        if not is_identifier(name):
            raise ValueError(f"model name must be a C identifier (letters, digits, _), got {name!r}")
        self.name, self.description = name, str(description)
        self.states, self.discrete_states, self.held = tuple(states), tuple(discrete_states), tuple(held)
        self.inputs, self.outputs = tuple(inputs), tuple(outputs)
        self.parameters, self.constraints, self.time = tuple(parameters), tuple(constraints), time
        self.derivative_expressions = self._exprs(derivatives, self.states, "derivative")
        self.update_expressions = self._exprs(updates, self.discrete_states, "update")
        self.held_expressions = self._exprs(held_values, self.held, "held value")
        self.input_scalars = _flatten_ports(self.inputs)
        self.output_scalars = _flatten_ports(self.outputs)
        self.state_symbols = tuple(s.symbol for s in self.states)
        self.discrete_symbols = tuple(s.symbol for s in self.discrete_states)
        self.held_symbols = tuple(s.symbol for s in self.held)
        self.input_symbols = tuple(s.symbol for s in self.input_scalars)
        self.parameter_symbols = tuple(p.symbol for p in self.parameters)
        self.output_expressions = tuple(s.expression for s in self.output_scalars)
        if self.discrete_states or self.held:
            if sample_time is None or not (math.isfinite(float(sample_time)) and sample_time > 0):
                raise ValueError(f"model '{name}': discrete states need a sample time > 0 s, got {sample_time!r}")
            if not (math.isfinite(float(offset)) and offset >= 0):
                raise ValueError(f"model '{name}': offset = {offset!r} s must be finite and >= 0")
            self.sample_time, self.offset = float(sample_time), float(offset)
        elif sample_time is not None:
            raise ValueError(f"model '{name}': a sample time needs discrete states or held values")
        else:
            self.sample_time, self.offset = None, 0.0
        self._check()
        self._cache: dict = {}

    def _exprs(self, given, states, what) -> tuple[sp.Expr, ...]:
        exprs = tuple(sp.sympify(e) for e in given)
        if len(exprs) != len(states):
            raise ValueError(f"model '{self.name}': {len(exprs)} {what} expressions for {len(states)} of them")
        return exprs

    def _check(self) -> None:
        named = [(s.name, "state") for s in self.states] + [(s.name, "discrete state") for s in self.discrete_states]
        named += [(s.name, "held value") for s in self.held] + [(p.name, "parameter") for p in self.parameters]
        named += [(s.name, "input") for s in self.input_scalars] + [(s.name, "output") for s in self.output_scalars]
        seen: dict[str, str] = {}
        for key, what in named:
            if key == "time":
                raise ValueError(f"model '{self.name}': the name 'time' is reserved for the independent variable")
            if key in seen:
                raise ValueError(f"model '{self.name}': name '{key}' is used twice ({seen[key]} and {what})")
            seen[key] = what
        t = {self.time} if self.time is not None else set()
        x, xd, h = set(self.state_symbols), set(self.discrete_symbols), set(self.held_symbols)
        u, p = set(self.input_symbols), set(self.parameter_symbols)
        flow, at_hit = t | x | h | u | p, t | x | xd | u | p
        groups = [(f"derivative of '{s.name}'", e, flow) for s, e in zip(self.states, self.derivative_expressions)]
        groups += [(f"output '{s.name}'", s.expression, flow) for s in self.output_scalars]
        groups += [(f"update of '{s.name}'", e, at_hit) for s, e in zip(self.discrete_states, self.update_expressions)]
        groups += [(f"held value '{s.name}'", e, at_hit) for s, e in zip(self.held, self.held_expressions)]
        for label, expr, allowed in groups:
            unknown = expr.free_symbols - allowed
            if unknown:
                raise ValueError(f"model '{self.name}': {label} uses symbols it cannot read: "
                                 f"{sorted(str(s) for s in unknown)}")

    # ---------------------------------------------------------------- sizes
    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_inputs(self) -> int:
        return len(self.input_scalars)

    @property
    def n_outputs(self) -> int:
        return len(self.output_scalars)

    @property
    def has_clock(self) -> bool:
        return self.sample_time is not None

    def is_discrete_output(self, i: int) -> bool:
        """Output ``i`` changes only at the hits: it reads held values and parameters only."""
        moving = set(self.state_symbols) | set(self.input_symbols) | ({self.time} if self.time is not None else set())
        return not (self.output_expressions[i].free_symbols & moving)

    # ------------------------------------------------------------ structure
    def jacobian(self, name: str) -> sp.Matrix:
        """'dfdx', 'dfdu', 'dgdx' or 'dgdu' of the continuous part (held values are constants), exact,
        computed on first use."""
        if name not in _JACOBIANS:
            raise KeyError(f"no Jacobian {name!r}; choose one of {_JACOBIANS}")
        if name not in self._cache:
            exprs = self.derivative_expressions if name[1] == "f" else self.output_expressions
            of = sp.Matrix(exprs) if exprs else sp.zeros(0, 1)
            wrt = list(self.state_symbols if name[3] == "x" else self.input_symbols)
            self._cache[name] = chain_jacobian(of, wrt)
        return self._cache[name]

    def jacobian_expressions(self) -> dict[str, sp.Matrix]:
        return {name: self.jacobian(name) for name in _JACOBIANS}

    @property
    def derivative_dependencies(self):
        """For each derivative, the states and inputs it depends on (:class:`~blocks.symbolic.Dependency`)."""
        return dependencies(self.derivative_expressions, self.jacobian("dfdx"), self.jacobian("dfdu"),
                            self.state_symbols, self.input_symbols, self.parameter_symbols)

    @property
    def output_dependencies(self):
        """For each scalar output, the states and inputs it depends on directly (through no hold)."""
        return dependencies(self.output_expressions, self.jacobian("dgdx"), self.jacobian("dgdu"),
                            self.state_symbols, self.input_symbols, self.parameter_symbols)

    def renamed(self, name: str) -> "SymbolicSystem":
        """The same equations under another model name (its derived structure shared)."""
        if not is_identifier(name):
            raise ValueError(f"model name must be a C identifier (letters, digits, _), got {name!r}")
        twin = copy.copy(self)
        twin.name = name
        return twin

    def __repr__(self) -> str:
        clock = f", clock {self.sample_time:g} s" if self.has_clock else ""
        return (f"SymbolicSystem({self.name!r}: {self.n_states} states, {len(self.discrete_states)} discrete, "
                f"{len(self.held)} held, {self.n_inputs} inputs, {self.n_outputs} outputs, "
                f"{len(self.parameters)} parameters{clock})")

    # ------------------------------------------------------------ makers
    @classmethod
    def of_plant(cls, plant: SymbolicPlant, params: Mapping[str, float] | None = None, x0=None,
                 name: str | None = None) -> "SymbolicSystem":
        """The system of one model with ``params`` as its parameters' values and ``x0`` its initial state
        (the model's defaults otherwise). A discrete model's outputs are its held values
        ``held.<output>``, refreshed at each hit before the update."""
        values = plant.parameter_values(params)
        parameters = [replace(p, default=v) for p, v in zip(plant.parameters, values)]
        states = plant.states + plant.discrete_states
        if x0 is not None:
            x0 = [float(v) for v in x0]
            if len(x0) != len(states):
                raise ValueError(f"model '{plant.name}': x0 has {len(x0)} values for {len(states)} states")
            states = tuple(replace(s, start=v) for s, v in zip(states, x0))
        common = dict(inputs=plant.inputs, parameters=parameters, time=plant.time, constraints=plant.constraints)
        if not plant.is_discrete:
            return cls(name or plant.name, plant.description, states=states, derivatives=plant.derivative_expressions,
                       outputs=plant.outputs, **common)
        held = [State(sp.Symbol(f"held.{s.name}"), 0.0, s.unit, f"{s.description}, held between hits")
                for s in plant.output_scalars]
        outputs, k = [], 0
        for port in plant.outputs:
            outputs.append(Output(port.name, [h.symbol for h in held[k:k + port.size]], port.unit, port.description))
            k += port.size
        return cls(name or plant.name, plant.description, discrete_states=states, updates=plant.update_expressions,
                   held=held, held_values=plant.output_expressions, outputs=outputs,
                   sample_time=plant.sample_time, offset=plant.offset, **common)

    @classmethod
    def of_block(cls, block, name: str | None = None) -> "SymbolicSystem":
        """The system of a block that gives its equations (``block.as_symbolic()``), with the block's
        parameter values and initial state; ValueError naming the block if it has none."""
        symbolic = block.as_symbolic()
        if symbolic is None:
            raise ValueError(f"{block.describe()} has no equations (its as_symbolic() gives None): "
                             "it runs in Python only and cannot be exported")
        model = symbolic.model
        params = dict(zip(model.parameter_names, symbolic.params_values))
        return cls.of_plant(model, params, symbolic.x0 if len(model.state_symbols) else None, name=name)
