"""N copies of one model as one model: each copy's symbols indexed, the parameters shared.

:func:`replicate` writes the copies out as one :class:`~blocks.symbolic.SymbolicPlant` (its
expressions are the one model's with ``x`` renamed ``x_1 .. x_n``: the FMU export, the Jacobians and
composition see an ordinary model) and keeps what they were made from, :class:`Replicas`. With it
(``loop=True``) the copies are evaluated as one loop over the one model's equations: the fused C of
a compiled diagram runs a ``for`` loop over the one model's statements (its C text does not grow
with n, nor does the C compiler's time), and the block's Python path evaluates the one model with
numpy arrays of the n copies (:meth:`Replicas.function`), as fast as a hand-written numpy copy.

Layout: each port of the whole model (and the state vector) holds the copies' elements of the one
model's port in *groups*: ``groups[port] = (w_1, w_2, ..)`` splits the one port's elements into
consecutive groups of those widths; a group is laid out copy after copy (``for i: for element in
group``), group after group. The default, one group of the whole port, is copy-major
(``[x_1, y_1, x_2, y_2, ..]``); ``(1, 1)`` is element-major (``[x_1, .., x_n, y_1, .., y_n]``). So
element ``k`` of copy ``i`` is at ``offset + stride * i``, and that is all the loop needs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np
import sympy as sp

from .plant import Input, Output, State, SymbolicPlant

__all__ = ["Replicas", "replicate", "STATES"]

STATES = "states"
"""The key of ``groups`` for the state vector (continuous or discrete)."""


def _places(size: int, widths: Sequence[int], n: int, what: str) -> tuple[tuple[int, int], ...]:
    """(offset, stride) in the whole port of each of the one port's ``size`` elements."""
    widths = tuple(int(w) for w in widths)
    if any(w <= 0 for w in widths) or sum(widths) != size:
        raise ValueError(f"replicate: groups of {what} must be positive widths adding up to its {size} "
                         f"elements, got {widths}")
    places, start = [], 0
    for w in widths:
        places += [(n * start + k, w) for k in range(w)]
        start += w
    return tuple(places)


@dataclass(frozen=True, eq=False)
class Replicas:
    """The ``n`` copies of ``one`` a model was written out from, and where each copy's elements are.

    ``states``: (offset, stride) in the state vector of each of ``one``'s states; ``inputs`` and
    ``outputs``: (port name, offset in the port, stride) of each of ``one``'s input and output scalars
    (port after port). ``loop``: evaluate the copies as a loop (C) or as arrays (Python)."""

    one: SymbolicPlant
    n: int
    states: tuple[tuple[int, int], ...]
    inputs: tuple[tuple[str, int, int], ...]
    outputs: tuple[tuple[str, int, int], ...]
    loop: bool = True

    def _flat(self, places, ports) -> list[tuple[int, int]]:
        """(offset, stride) in the flat vector of ``ports`` (port after port, each n times the one's)."""
        start, at = {}, 0
        for p in ports:
            start[p.name] = at
            at += self.n * p.size
        return [(start[name] + o, s) for name, o, s in places]

    def function(self, which: str) -> Callable:
        """``f`` (derivatives or updates) or ``g`` (outputs) of the whole model, ``(t, x, u, p)`` as
        :meth:`SymbolicPlant.function`'s, evaluated as the one model's numpy function on arrays of the
        n copies (a strided view per element in, a strided assignment per element out)."""
        fn = self.one.function(which, "numpy")
        n, last = self.n, self.n - 1
        cut = lambda places: [slice(o, o + s * last + 1, s) for o, s in places]
        xs = cut(self.states)
        us = cut(self._flat(self.inputs, self.one.inputs))
        ys = xs if which == "f" else cut(self._flat(self.outputs, self.one.outputs))
        size = n * len(ys)
        array, ndarray = np.asarray, np.ndarray

        def vectorised(t, x, u, p):
            if type(x) is not ndarray:
                x = array(x, dtype=float)
            if type(u) is not ndarray:
                u = array(u, dtype=float)
            values = fn(t, [x[c] for c in xs], [u[c] for c in us], p)
            out = np.empty(size)
            for c, v in zip(ys, values):
                out[c] = v
            return out

        return vectorised


def replicate(one: SymbolicPlant, n: int, name: str | None = None, description: str | None = None,
              groups: Mapping[str, Sequence[int]] | None = None, loop: bool = True,
              label: str = "copy", index_name: Callable[[str, int], str] | None = None) -> SymbolicPlant:
    """``n`` copies of ``one`` written out as one model with ``replicas`` (a :class:`Replicas`).

    Each state and input symbol ``s`` of ``one`` becomes ``index_name(s.name, i)`` in copy ``i``
    (default ``f"{s.name}_{i + 1}"``, keeping its assumptions); the parameters and the time symbol are
    shared; the ports keep their names, n times as long, laid out by ``groups`` (module docstring);
    descriptions get ``", {label} {i + 1}"``. ``loop`` is stored in the replicas (see the module)."""
    if not isinstance(one, SymbolicPlant):
        raise TypeError(f"replicate: one must be a SymbolicPlant, got {type(one).__name__}")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"replicate: n must be an integer >= 1, got {n!r}")
    n = int(n)
    groups = dict(groups or {})
    known = {STATES} | {p.name for p in one.inputs + one.outputs}
    unknown = sorted(set(groups) - known)
    if unknown:
        raise ValueError(f"replicate: groups name no port or state vector of '{one.name}': {unknown} "
                         f"(known: {sorted(known)})")
    rename = index_name or (lambda base, i: f"{base}_{i + 1}")
    own = list(one.state_symbols) + list(one.input_symbols)
    given = {s: getattr(s, "_assumptions_orig", s.assumptions0) for s in own}  # as the symbol was made
    copies = [{s: sp.Symbol(rename(s.name, i), **given[s]) for s in own} for i in range(n)]

    def spread(items, places):
        """The whole vector: copy i's ``items(i)`` (in the one's order) at their ``places``."""
        out = [None] * (n * len(places))
        for i in range(n):
            for (o, s), item in zip(places, items(i)):
                out[o + s * i] = item
        return out

    def text(i):
        return lambda d: f"{d}, {label} {i + 1}" if d else f"{label} {i + 1}"

    one_states = one.states + one.discrete_states
    state_places = _places(len(one_states), groups.get(STATES, (len(one_states),)), n, "the states") \
        if one_states else ()
    states = spread(lambda i: [State(copies[i][st.symbol], st.start, st.unit, text(i)(st.description))
                               for st in one_states], state_places)
    evolution = one.derivative_expressions + one.update_expressions
    exprs = spread(lambda i: [e.xreplace(copies[i]) for e in evolution], state_places)

    inputs, input_places = [], []
    for port in one.inputs:
        places = _places(port.size, groups.get(port.name, (port.size,)), n, f"input '{port.name}'")
        inputs.append(Input(port.name, spread(lambda i: [copies[i][s] for s in port.symbols], places),
                            spread(lambda i: port.start, places), spread(lambda i: port.unit, places),
                            spread(lambda i: list(map(text(i), port.description)), places)))
        input_places += [(port.name, o, s) for o, s in places]
    outputs, output_places = [], []
    for port in one.outputs:
        places = _places(port.size, groups.get(port.name, (port.size,)), n, f"output '{port.name}'")
        outputs.append(Output(port.name, spread(lambda i: [e.xreplace(copies[i]) for e in port.expressions], places),
                              spread(lambda i: port.unit, places),
                              spread(lambda i: list(map(text(i), port.description)), places)))
        output_places += [(port.name, o, s) for o, s in places]

    discrete = bool(one.discrete_states) or one.sample_time is not None
    whole = SymbolicPlant(
        name=name or f"{one.name}_x{n}",
        description=description or f"{n} copies of {one.name}: {one.description}",
        states=() if discrete else states, inputs=inputs, outputs=outputs, parameters=one.parameters,
        derivatives=() if discrete else exprs, constraints=one.constraints, time=one.time,
        discrete_states=states if discrete else (), updates=exprs if discrete else (),
        sample_time=one.sample_time, offset=one.offset)
    whole.replicas = Replicas(one, n, tuple(state_places), tuple(input_places), tuple(output_places), loop)
    return whole
