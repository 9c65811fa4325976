"""Any block's equations written once in sympy.

`SymbolicPlant` (the name is historical: it holds plants, controllers, references and
disturbances alike) is one of

* continuous:  dx/dt = f(t, x, u, p),   y = g(t, x, u, p)
* discrete:    x[k+1] = F(t_k, x[k], u, p),  y = g(t_k, x[k], u, p), at the hits
  ``t_k = offset + k * sample_time`` (outputs held in between)
* algebraic:   y = g(t, u, p) (no states)

with named states, input ports, output ports and validated parameters, all with SI unit
strings; ``t`` enters only through the model's declared ``time`` symbol. ``Piecewise``,
``Min``/``Max``, ``sign``, ``Abs``, ``tanh``, ``atan2`` and real powers such as
``sign(e)*Abs(e)**(7/9)`` are all allowed. Everything else is derived from these
expressions:

* fast numeric functions for Python (`SymbolicPlant.numeric`): f, g and the exact
  Jacobians df/dx, df/du, dg/dx, dg/du, generated with `sympy.lambdify` and common
  sub-expression elimination;
* the dependency structure (which outputs and derivatives depend on which states
  and inputs, and how), so callers know about direct feedthrough;
* the port layout a diagram block needs (`SymbolicPlant.port_layout`);
* C code (:mod:`blocks.symbolic.ccode`): the master fuses the symbolic blocks of a
  diagram into generated C, and the FMU exporter (`fmus.export`) builds FMUs from the
  same expressions.

This module does not depend on the rest of `blocks`.

Conventions: a port of one scalar is named like the port (``v``); the elements of
a port of n > 1 scalars are named ``port[1]`` ... ``port[n]`` (1-based, as in
FMI structured names).  The flat input vector ``u`` is the concatenation of the
input ports in definition order; the flat output vector likewise.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter
from .ccode import square

__all__ = [
    "State",
    "Input",
    "Output",
    "SymbolicParameter",
    "Constraint",
    "Scalar",
    "Dependency",
    "PortSpec",
    "PortLayout",
    "SymbolicPlant",
    "NumericPlant",
    "dependencies",
    "exact_jacobian",
    "is_identifier",
    "as_identifier",
    "chain_jacobian",
]

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def is_identifier(name) -> bool:
    """``name`` is a C identifier (letters, digits, _, not first a digit): what a model, port or FMU
    model identifier must be."""
    return isinstance(name, str) and _IDENTIFIER.match(name) is not None


def as_identifier(text: str) -> str:
    """``text`` made a C identifier: each run of other characters (letters beyond ASCII too) one ``_``,
    none at the ends, ``d_`` before a leading digit (``"ch2 comparison"`` -> ``ch2_comparison``,
    ``thesis.ch2.closed_loop`` -> ``thesis_ch2_closed_loop``, ``"Réseau"`` -> ``R_seau``)."""
    name = re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_") or "model"
    return name if is_identifier(name) else f"d_{name}"
_BACKENDS = ("math", "numpy")


class _ExactFloats:
    """Floats printed with the 17 digits a double may need (sympy's Python printers give 15, so
    ``Float(1/3)`` became 0.333333333333333, two digits short of the C printer's)."""

    def _print_Float(self, expr):
        return repr(float(expr))


class _MathPrinter(_ExactFloats, PythonCodePrinter):
    """Python floats; a square as the C printer writes it (:func:`.ccode.square`)."""

    def _print_Pow(self, expr, rational=False):
        return square(self, expr) or super()._print_Pow(expr, rational)


class _NumPyFloatPrinter(_ExactFloats, NumPyPrinter):
    pass


def _printer(backend: str):
    """The printer lambdify would take for ``backend``, with :class:`_ExactFloats`."""
    cls = _MathPrinter if backend == "math" else _NumPyFloatPrinter
    return cls({"fully_qualified_modules": False, "inline": True, "allow_unknown_functions": True,
                "user_functions": {}})
_JACOBIANS = ("dfdx", "dfdu", "dgdx", "dgdu")


def _per_element(value: Any, n: int, what: str, port: str) -> tuple:
    """Broadcast a scalar attribute to the n elements of a port."""
    if value is None or isinstance(value, (str, int, float)):
        return (value,) * n
    values = tuple(value)
    if len(values) != n:
        raise ValueError(f"port '{port}': {what} has {len(values)} entries for {n} elements")
    return values


def _finite(value: Any, what: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a real number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{what} must be finite, got {number!r}")
    return number


@dataclass(frozen=True)
class State:
    """A continuous state: symbol, start value, SI unit, description."""

    symbol: sp.Symbol
    start: float = 0.0
    unit: str | None = None
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.symbol, sp.Symbol):
            raise TypeError(f"state symbol must be a sympy Symbol, got {self.symbol!r}")
        object.__setattr__(self, "start", _finite(self.start, f"start of state '{self.symbol}'"))

    @property
    def name(self) -> str:
        return self.symbol.name


@dataclass(frozen=True)
class Input:
    """An input port: one or several scalar symbols with start values and units.

    ``start``, ``unit`` and ``description`` may be given once for the whole port
    or per element.
    """

    name: str
    symbols: Sequence[sp.Symbol]
    start: float | Sequence[float] = 0.0
    unit: str | None | Sequence[str | None] = None
    description: str | Sequence[str] = ""

    def __post_init__(self) -> None:
        symbols = (self.symbols,) if isinstance(self.symbols, sp.Symbol) else tuple(self.symbols)
        if not symbols or not all(isinstance(s, sp.Symbol) for s in symbols):
            raise TypeError(f"input port '{self.name}': symbols must be one or more sympy Symbols")
        n = len(symbols)
        object.__setattr__(self, "symbols", symbols)
        starts = _per_element(self.start, n, "start", self.name)
        object.__setattr__(self, "start", tuple(_finite(s, f"start of input '{self.name}'") for s in starts))
        object.__setattr__(self, "unit", _per_element(self.unit, n, "unit", self.name))
        object.__setattr__(self, "description", _per_element(self.description, n, "description", self.name))

    @property
    def size(self) -> int:
        return len(self.symbols)


@dataclass(frozen=True)
class Output:
    """An output port: one or several expressions of states, inputs and parameters."""

    name: str
    expressions: Sequence[Any]
    unit: str | None | Sequence[str | None] = None
    description: str | Sequence[str] = ""

    def __post_init__(self) -> None:
        raw = self.expressions
        items = tuple(raw) if isinstance(raw, (list, tuple, sp.MatrixBase)) else (raw,)
        if not items:
            raise ValueError(f"output port '{self.name}' has no expressions")
        n = len(items)
        object.__setattr__(self, "expressions", tuple(sp.sympify(e) for e in items))
        object.__setattr__(self, "unit", _per_element(self.unit, n, "unit", self.name))
        object.__setattr__(self, "description", _per_element(self.description, n, "description", self.name))

    @property
    def size(self) -> int:
        return len(self.expressions)


@dataclass(frozen=True)
class SymbolicParameter:
    """A tunable parameter of a symbolic model: default, SI unit, inclusive range [min, max], description."""

    symbol: sp.Symbol
    default: float
    unit: str | None = None
    min: float = -math.inf
    max: float = math.inf
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.symbol, sp.Symbol):
            raise TypeError(f"parameter symbol must be a sympy Symbol, got {self.symbol!r}")
        object.__setattr__(self, "default", _finite(self.default, f"default of parameter '{self.symbol}'"))
        object.__setattr__(self, "min", float(self.min))
        object.__setattr__(self, "max", float(self.max))
        if math.isnan(self.min) or math.isnan(self.max) or self.min > self.max:
            raise ValueError(f"parameter '{self.symbol}': invalid range [{self.min}, {self.max}]")

    @property
    def name(self) -> str:
        return self.symbol.name

    def range_text(self) -> str:
        unit = "" if self.unit is None else f" {self.unit}"
        return f"[{self.min:g}, {self.max:g}]{unit}"


@dataclass(frozen=True)
class Constraint:
    """A relation between parameters that must hold, e.g. ``I - m*d**2 > 0``."""

    condition: sp.Basic
    message: str

    def __post_init__(self) -> None:
        if not isinstance(self.condition, sp.core.relational.Relational):
            raise TypeError(f"constraint must be a sympy relation such as I - m*d**2 > 0, got {self.condition!r}")

    @property
    def text(self) -> str:
        return sp.sstr(self.condition)


@dataclass(frozen=True)
class Scalar:
    """One scalar variable of the flattened interface (what an FMU exposes)."""

    name: str  # e.g. "x", "tau[1]"
    port: str  # port name (the state name for states)
    element: int  # 0-based position in the port
    symbol: sp.Symbol | None  # states and inputs
    expression: sp.Expr | None  # outputs
    start: float | None
    unit: str
    description: str


@dataclass(frozen=True)
class Dependency:
    """A structural dependency of a derivative or output on a state or an input.

    ``kind`` uses FMI's dependenciesKind vocabulary: "constant" (enters as c*v),
    "tunable" (enters as p*v with p built from parameters only) or "dependent"
    (no particular structure).
    """

    known: str  # "state" or "input"
    index: int  # index into the states or into the flat input vector
    kind: str


@dataclass(frozen=True)
class PortSpec:
    """Size, units and position in the flat vector of one port."""

    name: str
    size: int
    offset: int
    names: tuple[str, ...]
    units: tuple[str, ...]
    start: tuple[float, ...] | None
    description: tuple[str, ...]

    @property
    def slice(self) -> slice:
        return slice(self.offset, self.offset + self.size)


@dataclass(frozen=True)
class PortLayout:
    """What a diagram block needs to know about a plant's ports.

    ``feedthrough[out]`` lists the input ports that output port ``out`` depends on
    directly (algebraically, without going through a state).
    """

    inputs: tuple[PortSpec, ...]
    outputs: tuple[PortSpec, ...]
    n_states: int
    state_names: tuple[str, ...]
    state_units: tuple[str, ...]
    feedthrough: Mapping[str, tuple[str, ...]]

    @property
    def n_inputs(self) -> int:
        return sum(p.size for p in self.inputs)

    @property
    def n_outputs(self) -> int:
        return sum(p.size for p in self.outputs)

    def input(self, name: str) -> PortSpec:
        return _find_port(self.inputs, name, "input")

    def output(self, name: str) -> PortSpec:
        return _find_port(self.outputs, name, "output")


def _find_port(ports: Iterable[PortSpec], name: str, kind: str) -> PortSpec:
    for port in ports:
        if port.name == name:
            return port
    known = ", ".join(p.name for p in ports) or "none"
    raise KeyError(f"no {kind} port '{name}' (ports: {known})")


def _flatten_ports(ports: Sequence[Input] | Sequence[Output]) -> tuple[Scalar, ...]:
    scalars = []
    for port in ports:
        for k in range(port.size):
            name = port.name if port.size == 1 else f"{port.name}[{k + 1}]"
            if isinstance(port, Input):
                symbol, expression, start = port.symbols[k], None, port.start[k]
                default_text = f"{port.name} element {k + 1} ({symbol.name})" if port.size > 1 else port.name
            else:
                symbol, expression, start = None, port.expressions[k], None
                default_text = f"{port.name} element {k + 1}" if port.size > 1 else port.name
            description = port.description[k] or default_text
            scalars.append(Scalar(name, port.name, k, symbol, expression, start, port.unit[k], description))
    return tuple(scalars)


def exact_jacobian(f: sp.Matrix, wrt: list) -> sp.Matrix:
    """The Jacobian of ``f`` with respect to ``wrt``, every symbol taken as real, and the
    derivatives of the non-smooth functions taken almost everywhere: d|e|/de = sign(e),
    d sign(e)/de = 0 (DiracDelta dropped), Heaviside(a) = 1 for a > 0 and 0 otherwise."""
    if not wrt or not f.rows:
        return sp.zeros(f.rows, len(wrt))
    symbols = set().union(*(e.free_symbols for e in f)) | set(wrt)
    real = {s: sp.Dummy(s.name, real=True) for s in symbols if not s.is_real}
    back = {v: k for k, v in real.items()}
    column = {s: j for j, s in enumerate(wrt)}
    jac = sp.zeros(f.rows, len(wrt))
    for i, row in enumerate(f):  # sparse: only the symbols the entry contains (the others give 0)
        for s in sorted(row.free_symbols & column.keys(), key=column.get):
            jac[i, column[s]] = _partial(row, s, real, back)
    return jac


def _partial(expr, s, real: dict, back: dict):
    """d expr / d s with every symbol real (``real``: symbol -> real Dummy, ``back`` its inverse) and the
    non-smooth derivatives taken almost everywhere; sympy leaves d sign(a)/ds unevaluated where it cannot
    prove a real (a Piecewise inside): 0 a.e. as DiracDelta."""
    d = expr.xreplace(real).diff(real.get(s, s))
    d = d.replace(lambda e: isinstance(e, sp.DiracDelta), lambda e: sp.S.Zero)
    d = d.replace(lambda e: isinstance(e, sp.Derivative) and isinstance(e.expr, sp.sign), lambda e: sp.S.Zero)
    d = d.replace(lambda e: isinstance(e, sp.Heaviside),
                  lambda e: sp.Piecewise((sp.S.One, e.args[0] > 0), (sp.S.Zero, True)))
    if d.has(sp.Derivative, sp.Subs):
        found = next(iter(d.atoms(sp.Derivative, sp.Subs)))
        raise ValueError(f"cannot differentiate with respect to {s} exactly: the derivative keeps {str(found)[:200]}")
    return d.xreplace(back)


def chain_jacobian(f: sp.Matrix, wrt: list) -> sp.Matrix:
    """:func:`exact_jacobian` for large expressions (a composed diagram's): forward differentiation
    through the common subexpressions of ``f`` (``sympy.cse``), so each partial derivative is taken of
    one small expression and the chain rule shares the rest."""
    if not wrt or not f.rows:
        return sp.zeros(f.rows, len(wrt))
    symbols = set().union(*(e.free_symbols for e in f)) | set(wrt)
    real = {s: sp.Dummy(s.name, real=True) for s in symbols if not s.is_real}
    back = {v: k for k, v in real.items()}
    column = {s: j for j, s in enumerate(wrt)}
    replacements, reduced = sp.cse(list(f), symbols=sp.numbered_symbols("w", cls=sp.Dummy, real=True))
    full: dict = {}
    grads: dict = {}

    def gradient(expr) -> dict:
        out: dict = {}
        for s in expr.free_symbols:
            if s not in column and not grads.get(s):
                continue
            d = _partial(expr, s, real, back).xreplace(full)
            if d == 0:
                continue
            pairs = ((column[s], d),) if s in column else ((j, d * g) for j, g in grads[s].items())
            for j, term in pairs:
                out[j] = out.get(j, sp.S.Zero) + term
        return out

    for w, expr in replacements:
        # a condition (a Piecewise's, several expressions share) has no derivative; what reads it differentiates
        # its branches
        grads[w] = gradient(expr) if isinstance(expr, sp.Expr) else {}
        full[w] = expr.xreplace(full)
    jac = sp.zeros(f.rows, len(wrt))
    for i, expr in enumerate(reduced):
        for j, d in gradient(expr).items():
            jac[i, j] = d
    return jac


def dependencies(exprs, dx: sp.Matrix, du: sp.Matrix, states, inputs, parameters) -> tuple[tuple[Dependency, ...], ...]:
    """Each expression's dependencies on ``states`` and ``inputs``: structural (the symbol appears in it;
    a discontinuous sign(e) depends on e although its derivative is 0 almost everywhere), of the kind its
    Jacobian entry (``dx``, ``du``) shows (a zero entry: "dependent")."""
    params = set(parameters)
    rows = []
    for i, expr in enumerate(exprs):
        free_here = expr.free_symbols
        deps = []
        for known, matrix, symbols in (("state", dx, states), ("input", du, inputs)):
            for j, symbol in enumerate(symbols):
                if symbol not in free_here:
                    continue
                entry = matrix[i, j]
                free = entry.free_symbols
                kind = ("dependent" if entry == 0 else "constant" if not free else
                        "tunable" if free <= params else "dependent")
                deps.append(Dependency(known, j, kind))
        rows.append(tuple(deps))
    return tuple(rows)


class SymbolicPlant:
    """A model  dx/dt = f(t, x, u, p)  (or  x[k+1] = F(t_k, x[k], u, p)),  y = g(t, x, u, p)  in sympy.

    Parameters
    ----------
    name : a C identifier (it becomes the FMU's model identifier).
    description : one line, with the thesis equation numbers.
    states : continuous `State` objects, in state-vector order.
    inputs, outputs : `Input` / `Output` ports, in flat-vector order.
    parameters : `SymbolicParameter` objects.
    derivatives : f, one expression per state (sequence in state order, or a
        mapping state symbol -> expression).
    constraints : `Constraint` relations between parameters checked together
        with the ranges (a violated one raises ValueError).
    time : the symbol standing for the time t in the expressions, if any.
    discrete_states, updates, sample_time, offset : a discrete model instead: its
        states (`State`), their next values F (as ``derivatives``), the sample time
        and the offset of the first hit, in seconds. A sample time without discrete
        states makes a sampled model without memory (its outputs computed at each hit
        and held: a sampled source).
    """

    replicas = None
    """Set by :func:`~blocks.symbolic.replicate.replicate` on a model written out from n copies of
    one model (a :class:`~blocks.symbolic.replicate.Replicas`): the master may then evaluate the
    copies as one loop."""

    def __init__(
        self,
        name: str,
        description: str,
        states: Sequence[State] = (),
        inputs: Sequence[Input] = (),
        outputs: Sequence[Output] = (),
        parameters: Sequence[SymbolicParameter] = (),
        derivatives: Sequence[Any] | Mapping[sp.Symbol, Any] = (),
        constraints: Sequence[Constraint] = (),
        time: sp.Symbol | None = None,
        discrete_states: Sequence[State] = (),
        updates: Sequence[Any] | Mapping[sp.Symbol, Any] = (),
        sample_time: float | None = None,
        offset: float = 0.0,
    ) -> None:
        if not is_identifier(name):
            raise ValueError(f"plant name must be a C identifier, got {name!r}")
        self.name = name
        self.description = str(description)
        self.states = tuple(states)
        self.inputs = tuple(inputs)
        self.outputs = tuple(outputs)
        self.parameters = tuple(parameters)
        self.constraints = tuple(constraints)
        self.discrete_states = tuple(discrete_states)
        if time is not None and not isinstance(time, sp.Symbol):
            raise TypeError(f"plant '{name}': time must be a sympy Symbol, got {time!r}")
        self.time = time
        for group, cls in ((self.states, State), (self.inputs, Input), (self.outputs, Output),
                           (self.parameters, SymbolicParameter), (self.constraints, Constraint),
                           (self.discrete_states, State)):
            for item in group:
                if not isinstance(item, cls):
                    raise TypeError(f"plant '{name}': expected {cls.__name__}, got {item!r}")
        if self.states and self.discrete_states:
            raise ValueError(f"plant '{name}': a model has continuous states or discrete states, not both "
                             "(split it into a continuous and a discrete model)")
        if not (self.states or self.discrete_states or self.outputs):
            raise ValueError(f"plant '{name}': a model needs states, discrete states or outputs")
        self.sample_time, self.offset = self._timing(sample_time, offset)

        self.derivative_expressions: tuple[sp.Expr, ...] = self._per_state(self.states, derivatives, "derivative")
        self.update_expressions: tuple[sp.Expr, ...] = self._per_state(self.discrete_states, updates, "update")

        self.input_scalars = _flatten_ports(self.inputs)
        self.output_scalars = _flatten_ports(self.outputs)
        state_symbols = [s.symbol for s in self.states + self.discrete_states]
        self.state_symbols = tuple(state_symbols)
        self.input_symbols = tuple(s.symbol for s in self.input_scalars)
        self.parameter_symbols = tuple(p.symbol for p in self.parameters)
        self.output_expressions = tuple(s.expression for s in self.output_scalars)
        self._check_names()
        self._check_symbols()
        self.defaults: dict[str, float] = {p.name: p.default for p in self.parameters}
        self.parameter_values(self.defaults)  # the defaults must be valid
        self._cache: dict[Any, Any] = {}

    def _timing(self, sample_time, offset) -> tuple[float | None, float]:
        """(sample time, offset) of a discrete model, validated; (None, 0.0) for a continuous one."""
        if sample_time is None and not self.discrete_states:
            return None, 0.0
        if self.states:
            raise ValueError(f"plant '{self.name}': a model with continuous states has no sample time "
                             "(split it into a continuous and a sampled model)")
        ts = _finite(sample_time, f"plant '{self.name}': sample time") if sample_time is not None else None
        if ts is None or ts <= 0:
            raise ValueError(f"plant '{self.name}': discrete states need a sample time > 0 s, got {sample_time!r}")
        off = _finite(offset, f"plant '{self.name}': offset")
        if off < 0:
            raise ValueError(f"plant '{self.name}': offset = {off!r} s must be >= 0")
        return ts, off

    def _per_state(self, states, given, what) -> tuple[sp.Expr, ...]:
        """One expression per state, from a sequence in state order or a mapping symbol -> expression."""
        symbols = [s.symbol for s in states]
        if isinstance(given, Mapping):
            missing = [s.name for s in symbols if s not in given]
            extra = [str(k) for k in given if k not in symbols]
            if missing or extra:
                raise ValueError(f"plant '{self.name}': {what}s missing for {missing}, given for unknown states {extra}")
            exprs = [given[s] for s in symbols]
        else:
            exprs = list(given)
            if len(exprs) != len(symbols):
                raise ValueError(f"plant '{self.name}': {len(exprs)} {what} expressions for {len(symbols)} states")
        return tuple(sp.sympify(e) for e in exprs)

    # ------------------------------------------------------------------ checks
    def _check_names(self) -> None:
        seen: dict[str, str] = {}
        named = [(s.name, "state") for s in self.states + self.discrete_states]
        named += [(p.name, "parameter") for p in self.parameters]
        named += [(s.name, "input") for s in self.input_scalars] + [(s.name, "output") for s in self.output_scalars]
        for key, what in named:
            if key in seen:
                raise ValueError(f"plant '{self.name}': name '{key}' is used twice ({seen[key]} and {what})")
            seen[key] = what
        ports = [p.name for p in self.inputs + self.outputs]
        for port in ports:
            if ports.count(port) > 1:
                raise ValueError(f"plant '{self.name}': port name '{port}' is used twice")
            if not is_identifier(port):
                raise ValueError(f"plant '{self.name}': port name '{port}' is not an identifier")
        if "time" in seen:
            raise ValueError(f"plant '{self.name}': the name 'time' is reserved for the independent variable")

    def _check_symbols(self) -> None:
        for group in (self.state_symbols, self.input_symbols, self.parameter_symbols,
                      (self.time,) if self.time is not None else ()):
            for s in group:
                if not is_identifier(s.name):
                    raise ValueError(f"plant '{self.name}': symbol name '{s.name}' is not an identifier")
        all_symbols = self.state_symbols + self.input_symbols + self.parameter_symbols
        all_symbols += (self.time,) if self.time is not None else ()
        names = [s.name for s in all_symbols]
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"plant '{self.name}': symbol names used more than once: {dup}")
        allowed = set(all_symbols)
        labelled = [(f"derivative of state '{s.name}'", e) for s, e in zip(self.states, self.derivative_expressions)]
        labelled += [(f"update of discrete state '{s.name}'", e)
                     for s, e in zip(self.discrete_states, self.update_expressions)]
        labelled += [(f"output '{s.name}'", s.expression) for s in self.output_scalars]
        for label, expr in labelled:
            unknown = expr.free_symbols - allowed
            if unknown:
                raise ValueError(f"plant '{self.name}': {label} uses unknown symbols "
                                 f"{sorted(str(u) for u in unknown)}")
            if expr.has(sp.zoo, sp.oo, sp.nan, sp.I):
                raise ValueError(f"plant '{self.name}': {label} is not a finite real expression: {expr}")
        for c in self.constraints:
            unknown = c.condition.free_symbols - set(self.parameter_symbols)
            if unknown:
                raise ValueError(f"plant '{self.name}': constraint {c.text} uses non-parameters "
                                 f"{sorted(str(u) for u in unknown)}")

    # -------------------------------------------------------------- sizes etc.
    @property
    def n_states(self) -> int:
        """The number of continuous states."""
        return len(self.states)

    @property
    def n_dstates(self) -> int:
        """The number of discrete states."""
        return len(self.discrete_states)

    @property
    def is_discrete(self) -> bool:
        """Sampled: outputs computed at the hits and held (with or without discrete states)."""
        return self.sample_time is not None

    @property
    def evolution_expressions(self) -> tuple[sp.Expr, ...]:
        """``f`` of the model: the derivatives dx/dt (continuous) or the updates x[k+1] (discrete)."""
        return self.update_expressions if self.is_discrete else self.derivative_expressions

    @property
    def n_inputs(self) -> int:
        return len(self.input_scalars)

    @property
    def n_outputs(self) -> int:
        return len(self.output_scalars)

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states + self.discrete_states)

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.input_scalars)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.output_scalars)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    @property
    def x0(self) -> tuple[float, ...]:
        """Start values of the states (continuous or discrete)."""
        return tuple(s.start for s in self.states + self.discrete_states)

    @property
    def u0(self) -> tuple[float, ...]:
        """Start values of the flat input vector."""
        return tuple(s.start for s in self.input_scalars)

    def parameter(self, name: str) -> SymbolicParameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(f"plant '{self.name}' has no parameter '{name}' (parameters: {', '.join(self.parameter_names)})")

    def __repr__(self) -> str:
        return (f"SymbolicPlant({self.name!r}: {self.n_states} states, {self.n_inputs} inputs, "
                f"{self.n_outputs} outputs, {len(self.parameters)} parameters)")

    # -------------------------------------------------------------- parameters
    def parameter_values(self, params: Mapping[str, float] | None = None) -> tuple[float, ...]:
        """Defaults overridden by ``params``, validated; returned in parameter order.

        Raises ValueError naming the plant, the parameter, the value and the range
        for an unknown name, a non-finite value, a value outside [min, max] or a
        violated constraint.
        """
        values = dict(self.defaults)
        for key, value in (params or {}).items():
            if key not in values:
                raise ValueError(f"plant '{self.name}': unknown parameter '{key}' "
                                 f"(parameters: {', '.join(self.parameter_names)})")
            values[key] = value
        out = []
        for p in self.parameters:
            value = values[p.name]
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"plant '{self.name}': parameter '{p.name}' must be a number, got {value!r}") from None
            if not (p.min <= number <= p.max):  # also rejects NaN
                unit = "" if p.unit is None else f" {p.unit}"
                raise ValueError(f"plant '{self.name}': parameter '{p.name}' = {number!r}{unit} is outside "
                                 f"its range {p.range_text()}")
            out.append(number)
        substitution = dict(zip(self.parameter_symbols, out))
        for c in self.constraints:
            read = c.condition.free_symbols
            used = [s for s in self.parameter_symbols if s in read]  # a constraint reads a few of them
            holds = c.condition.xreplace({s: sp.Float(substitution[s], 17) for s in used})
            if holds is not sp.true:
                used = ", ".join(f"{s.name}={substitution[s]!r}" for s in used)
                raise ValueError(f"plant '{self.name}': parameters violate {c.text} ({used}): {c.message}")
        return tuple(out)

    # -------------------------------------------------------------- structure
    def jacobian(self, name: str) -> sp.Matrix:
        """One exact Jacobian, 'dfdx', 'dfdu', 'dgdx' or 'dgdu' (f: derivatives or updates), computed on first
        use (a model of many states differentiates for seconds; a block only needs dgdu for its feedthrough)."""
        key = ("jac", name)
        if key not in self._cache:
            if name not in _JACOBIANS:
                raise KeyError(f"no Jacobian {name!r}; choose one of {_JACOBIANS}")
            if name[1] == "f":
                of = sp.Matrix(self.evolution_expressions) if self.state_symbols else sp.zeros(0, 1)
            else:
                of = sp.Matrix(self.output_expressions) if self.output_expressions else sp.zeros(0, 1)
            wrt = list(self.state_symbols) if name[3] == "x" else list(self.input_symbols)
            self._cache[key] = exact_jacobian(of, wrt)
        return self._cache[key]

    def jacobian_expressions(self) -> dict[str, sp.Matrix]:
        """Exact Jacobians {'dfdx', 'dfdu', 'dgdx', 'dgdu'} as sympy matrices (f: derivatives or updates)."""
        return {name: self.jacobian(name) for name in _JACOBIANS}

    @property
    def derivative_dependencies(self) -> tuple[tuple[Dependency, ...], ...]:
        """For each state derivative (or update), the states and inputs it depends on."""
        return dependencies(self.evolution_expressions, self.jacobian("dfdx"), self.jacobian("dfdu"),
                            self.state_symbols, self.input_symbols, self.parameter_symbols)

    @property
    def output_dependencies(self) -> tuple[tuple[Dependency, ...], ...]:
        """For each scalar output, the states and inputs it depends on."""
        return dependencies(self.output_expressions, self.jacobian("dgdx"), self.jacobian("dgdu"),
                            self.state_symbols, self.input_symbols, self.parameter_symbols)

    @property
    def feedthrough(self) -> dict[str, tuple[str, ...]]:
        """Output port -> input ports it depends on directly (direct feedthrough): an input port
        whose symbols appear in the port's expressions (no Jacobian needed)."""
        result = {}
        for port in self.outputs:
            free = set().union(*(e.free_symbols for e in port.expressions))
            result[port.name] = tuple(p.name for p in self.inputs if free & set(p.symbols))
        return result

    @property
    def has_direct_feedthrough(self) -> bool:
        return any(self.feedthrough.values())

    def port_layout(self) -> PortLayout:
        """Ports with sizes, units and offsets into the flat u and y vectors (computed once per model:
        every block of the model reads it)."""
        if "port_layout" not in self._cache:
            self._cache["port_layout"] = self._port_layout()
        return self._cache["port_layout"]

    def _port_layout(self) -> PortLayout:
        def specs(ports, scalars, with_start):
            out, offset = [], 0
            for port in ports:
                mine = scalars[offset:offset + port.size]
                out.append(PortSpec(
                    name=port.name, size=port.size, offset=offset,
                    names=tuple(s.name for s in mine), units=tuple(s.unit for s in mine),
                    start=tuple(s.start for s in mine) if with_start else None,
                    description=tuple(s.description for s in mine)))
                offset += port.size
            return tuple(out)

        return PortLayout(
            inputs=specs(self.inputs, self.input_scalars, True),
            outputs=specs(self.outputs, self.output_scalars, False),
            n_states=self.n_states,
            state_names=self.state_names,
            state_units=tuple(s.unit for s in self.states),
            feedthrough=self.feedthrough,
        )

    # ----------------------------------------------------------------- numeric
    def _args(self) -> tuple:
        time = self.time if self.time is not None else sp.Dummy("t")
        return (time, list(self.state_symbols), list(self.input_symbols), list(self.parameter_symbols))

    def _lambdify(self, exprs: Sequence[sp.Expr], backend: str) -> Callable:
        exprs = list(exprs)
        if not exprs:
            return lambda t, x, u, p: []
        return sp.lambdify(self._args(), exprs, modules=backend, cse=True, docstring_limit=0,
                           printer=_printer(backend))

    def function(self, which: str, backend: str = "math") -> Callable:
        """``f`` (derivatives or updates) or ``g`` (outputs) as a numeric function ``(t, x, u, p)``,
        lambdified on first use (a diagram run by the C backend never needs it)."""
        key = ("numeric", backend, which)
        if key not in self._cache:
            exprs = {"f": self.evolution_expressions, "g": self.output_expressions}[which]
            self._cache[key] = self._lambdify(exprs, backend)
        return self._cache[key]

    def _compiled_jacobian(self, backend: str, name: str) -> tuple[Callable, int, int]:
        """(function, rows, cols) of one Jacobian, compiled on first use."""
        key = ("numeric", backend, name)
        if key not in self._cache:
            m = self.jacobian(name)
            self._cache[key] = (self._lambdify(list(m), backend), m.rows, m.cols)
        return self._cache[key]

    def numeric(self, params: Mapping[str, float] | None = None, backend: str = "math") -> "NumericPlant":
        """Numeric functions of this plant with ``params`` (defaults otherwise).

        backend "math" evaluates with Python floats and the ``math`` module and
        returns lists (fastest for the few states of the thesis plants);
        "numpy" returns numpy arrays and broadcasts over array-valued states and
        inputs (evaluate many points at once).
        """
        if backend not in _BACKENDS:
            raise ValueError(f"plant '{self.name}': unknown backend {backend!r}; use one of {_BACKENDS}")
        return NumericPlant(self, self.parameter_values(params), backend)


class NumericPlant:
    """Numeric f, g and Jacobians of a `SymbolicPlant` with bound parameters.

    ``x`` is a sequence of the model's state values (continuous or discrete), ``u`` the flat
    input sequence of ``n_inputs`` values (port after port), ``t`` the time (used by models that
    declare a time symbol).  With the "math" backend the results are lists (Jacobians: lists of
    rows); with "numpy" they are arrays. The compiled functions themselves are ``_f(t, x, u, p)``
    (derivatives or updates) and ``_g(t, x, u, p)`` (outputs).
    """

    def __init__(self, plant: SymbolicPlant, params: tuple[float, ...], backend: str) -> None:
        self.plant = plant
        self.backend = backend
        self.p = tuple(params)
        self.params = dict(zip(plant.parameter_names, self.p))
        self.n_states, self.n_inputs, self.n_outputs = plant.n_states, plant.n_inputs, plant.n_outputs

    @property
    def _f(self) -> Callable:
        return self.plant.function("f", self.backend)

    @property
    def _g(self) -> Callable:
        return self.plant.function("g", self.backend)

    def __repr__(self) -> str:
        return f"NumericPlant({self.plant.name!r}, {self.params}, backend={self.backend!r})"

    @property
    def x0(self) -> list[float]:
        return list(self.plant.x0)

    @property
    def u0(self) -> list[float]:
        return list(self.plant.u0)

    def _vector(self, values: list) -> Any:
        if self.backend == "math":
            return values
        if not values:
            return np.zeros(0)
        return np.stack(np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in values]))

    def derivatives(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        """dx/dt = f(t, x, u, p) of a continuous model."""
        return self._vector(self._f(t, x, u, self.p))

    def update(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        """x[k+1] = F(t_k, x[k], u, p) of a discrete model."""
        return self._vector(self._f(t, x, u, self.p))

    def outputs(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        """y = g(t, x, u, p), flat (port after port)."""
        return self._vector(self._g(t, x, u, self.p))

    def _matrix(self, name: str, x: Sequence[float], u: Sequence[float], t: float = 0.0) -> Any:
        fn, rows, cols = self.plant._compiled_jacobian(self.backend, name)
        flat = fn(t, x, u, self.p)
        if self.backend == "math":
            return [list(flat[i * cols:(i + 1) * cols]) for i in range(rows)]
        if not flat:
            return np.zeros((rows, cols))
        stacked = self._vector(flat)
        return stacked.reshape((rows, cols) + stacked.shape[1:])

    def dfdx(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        return self._matrix("dfdx", x, u, t)

    def dfdu(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        return self._matrix("dfdu", x, u, t)

    def dgdx(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        return self._matrix("dgdx", x, u, t)

    def dgdu(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> Any:
        return self._matrix("dgdu", x, u, t)

    def linearize(self, x: Sequence[float], u: Sequence[float] = (), t: float = 0.0) -> tuple[np.ndarray, ...]:
        """(A, B, C, D) = (df/dx, df/du, dg/dx, dg/du) at (x, u) as 2-D arrays."""
        nx = len(self.plant.state_symbols)
        shapes = {"dfdx": (nx, nx), "dfdu": (nx, self.n_inputs),
                  "dgdx": (self.n_outputs, nx), "dgdu": (self.n_outputs, self.n_inputs)}
        out = []
        for name, shape in shapes.items():
            m = self._matrix(name, x, u, t)
            out.append(np.asarray(m, dtype=float).reshape(shape))
        return tuple(out)
