"""``simulate_block``: one block alone, driven by given inputs, without wiring a diagram by hand.

``simulate_block(TransferFunction(control.tf([1], [1, 1])), {"u": 1.0}, t_end=5, dt=1e-3)["y"]``
is a step response. The result's signals are named by the block's ports: its outputs by
port name (``res["y"]``), the inputs it was driven with as ``"input.<port>"`` (``res["input.u"]``).
"""

from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np

from blocks import Block, Constant, FromArray, Port
from blocks.core import as_vector

from .engine import simulate
from .errors import DiagramError
from .graph import Diagram
from .results import Result

__all__ = ["simulate_block"]

BLOCK = "block"


class _FunctionOfTime(Block):
    """``y = f(t)``: an input given as a function of time."""

    def __init__(self, f: Callable[[float], Any], port: Port, owner: str):
        self.f, self.size, self.what = f, port.size, f"simulate_block: input {port.name!r} of {owner}"
        self.set_ports(outputs=[Port("y", port.size, depends_on=())])

    def compute_outputs(self, t, x, u):
        return (as_vector(self.f(t), self.size, self.what),)


def _source(value, port: Port, owner: str, t0: float, dt: float) -> Block:
    """The source block of one input: a function of t, a constant, a table or a (time, values) pair."""
    if callable(value):
        src = _FunctionOfTime(value, port, owner)
        src.compute_outputs(t0, None, None)  # a wrong size fails here, naming the input
        return src
    if isinstance(value, tuple) and len(value) == 2 and np.ndim(value[0]) == 1 and np.size(value[0]) > 1:
        src = FromArray(*value)
    else:
        a = np.asarray(value, dtype=float)
        is_table = a.ndim == (1 if port.size == 1 else 2) and (port.size > 1 or a.size > 1)
        if not is_table:
            return Constant(as_vector(a, port.size, f"simulate_block: input {port.name!r} of {owner}"))
        src = FromArray(t0 + dt * np.arange(a.shape[0]), a)  # one row per step from t0, as FromArray
    if src.outputs[0].size != port.size:
        raise DiagramError(f"simulate_block: input {port.name!r} of {owner} has size {port.size}, "
                           f"the table given has {src.outputs[0].size} columns")
    return src


def simulate_block(block: Block, inputs: Mapping[str, Any] | None, t_end: float, dt: float,
                   **simulate_kwargs) -> Result:
    """Run ``block`` alone from ``t0`` (default 0) to ``t_end`` with step ``dt`` (:func:`diagrams.simulate`).

    ``inputs`` gives each input port a function of t, a constant (a number or the port's values),
    a table with one row per step from t0 (shape (k,) or (k, size)), or a ``(time, values)`` pair,
    both interpolated as :class:`blocks.FromArray`. Outputs are named by port (``res["y"]``), the
    inputs as ``"input.<port>"``; ``simulate_kwargs`` (solver, t0, log_interval...) go to simulate.
    """
    owner = block.describe()
    inputs = dict(inputs or {})
    names = [p.name for p in block.inputs]
    unknown = sorted(set(inputs) - set(names))
    if unknown:
        raise DiagramError(f"simulate_block: {owner} has no input {unknown[0]!r}; inputs: {names}")
    missing = [n for n in names if n not in inputs]
    if missing:
        raise DiagramError(f"simulate_block: input(s) {missing} of {owner} not given; give each input port "
                           "a function of t, a constant or a table")
    t0 = float(simulate_kwargs.get("t0", 0.0))
    d = Diagram(f"simulate_block({owner})")
    d.add(BLOCK, block)
    for i, p in enumerate(block.inputs):
        src = d.add(f"input{i}", _source(inputs[p.name], p, owner, t0, dt))
        d.connect((src, "y"), (BLOCK, p.name), check_units=False)
    res = simulate(d, t_end, dt, **simulate_kwargs)
    signals = {p.name: res[f"{BLOCK}.{p.name}"] for p in block.outputs}
    signals.update({f"input.{p.name}": res[f"input{i}.y"] for i, p in enumerate(block.inputs)})
    units = {p.name: p.unit for p in block.outputs}
    units.update({f"input.{p.name}": p.unit for p in block.inputs})
    out = Result(res.time, signals, units)
    out.terminated = getattr(res, "terminated", None)
    return out
