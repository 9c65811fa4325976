"""The blocks random diagrams draw besides the library's (``strategies.py``): a block of drawn sizes and
per-output dependencies written in Python (:class:`DrawnBlock`) and the same law written as equations
(:func:`drawn_equations`, a :class:`~blocks.symbolic.SymbolicBlock` the C backend fuses), and two hybrid
Python blocks: a state event (:class:`Sawtooth`) and time events (:class:`Toggle`).

The law of both generated kinds, for inputs ``u_0 .. u_{m-1}`` (sizes ``m_i``), outputs ``y_0 ..``
(sizes ``p_j``, each depending on the inputs ``deps_j``) and ``n`` states ``x`` (continuous, or discrete
with a sample time, or none)::

    y_j[e] = a_j phi_j(x[(j + e) % n]) + sum_{i in deps_j} b_ji phi_j(u_i[e % m_i]) + c_j
    dx_s/dt = -lam_s x_s + sum_i d_si u_i[s % m_i] + k_s phi_s(x_{(s + 1) % n})       (continuous)
    x_s <- r_s x_s + sum_i d_si u_i[s % m_i] + k_s phi_s(x_{(s + 1) % n})            (discrete)

``phi`` is one of :data:`FORMS` per output and per state. Every input drives the states, whatever the
outputs depend on: an input that no output depends on is read by the derivatives only. The weights come
from ``seed`` (``weights(seed, n)``), so a drawn block is written in one short line.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import sympy as sp

from blocks.core import Block, Port
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant

__all__ = ["FORMS", "SMOOTH_FORMS", "DrawnBlock", "drawn_equations", "Sawtooth", "Toggle", "weights"]

#: phi by letter: linear, tanh, sin, rational (bounded), abs, max(v, 0).
FORMS = {
    "l": (lambda v: v, lambda v: v),
    "t": (math.tanh, sp.tanh),
    "s": (math.sin, sp.sin),
    "r": (lambda v: v / (1.0 + v * v), lambda v: v / (1 + v * v)),
    "a": (abs, sp.Abs),
    "m": (lambda v: max(v, 0.0), lambda v: sp.Max(v, 0)),
}
SMOOTH_FORMS = "ltsr"


def weights(seed: int, n: int) -> list[float]:
    """``n`` weights in [-1, 1] from ``seed``, rounded to 1/64 (exact binary fractions: short to print)."""
    return [round(64.0 * w) / 64.0 for w in np.random.default_rng(seed).uniform(-1.0, 1.0, n)]


class _Law:
    """The drawn law's structure and weights, shared by the Python block and the equations."""

    def __init__(self, inputs, outputs, n_states, forms, seed):
        self.inputs, self.outputs, self.n = tuple(inputs), tuple(outputs), n_states
        self.forms = forms or "l" * (len(self.outputs) + n_states)
        if len(self.forms) != len(self.outputs) + n_states:
            raise ValueError(f"forms {self.forms!r}: one letter per output and per state")
        m, n = len(self.inputs), n_states
        w = iter(weights(seed, 2 * len(self.outputs) + m * len(self.outputs) + n * (m + 3)))
        self.a = [next(w) for _ in self.outputs]
        self.b = [[next(w) for _ in range(m)] for _ in self.outputs]
        self.c = [next(w) for _ in self.outputs]
        self.lam = [0.25 + abs(next(w)) for _ in range(n)]  # decay rates (continuous) in [0.25, 1.25]
        self.rho = [0.5 * next(w) for _ in range(n)]  # discrete: |r| <= 0.5
        self.d = [[next(w) for _ in range(m)] for _ in range(n)]
        self.k = [0.5 * next(w) for _ in range(n)]

    def output_terms(self, j, e):
        """``(state index or None, [(input i, element)])`` of output j's element e."""
        state = (j + e) % self.n if self.n else None
        return state, [(i, e % self.inputs[i]) for i in self.outputs[j][1]]

    def state_terms(self, s):
        return [(i, s % size) for i, size in enumerate(self.inputs)], (s + 1) % self.n


def _input_ports(law):
    return [Port(f"u{i}", size) for i, size in enumerate(law.inputs)]


def _output_ports(law):
    return [Port(f"y{j}", size, depends_on=tuple(f"u{i}" for i in deps)) for j, (size, deps) in enumerate(law.outputs)]


class DrawnBlock(Block):
    """The drawn law (module docstring) in Python. ``inputs``: the input sizes; ``outputs``: ``(size,
    deps)`` per output, ``deps`` the indices of the inputs it depends on; ``n_states`` continuous states, or
    discrete ones with ``sample_time`` (and ``offset``); ``forms`` one letter of :data:`FORMS` per output
    then per state. An output reads only the inputs it depends on (the master may give the others as
    placeholders)."""

    def __init__(self, inputs=(1,), outputs=((1, (0,)),), n_states=0, seed=0, forms=None, sample_time=None,
                 offset=0.0, x0=None):
        self.law = law = _Law(inputs, outputs, n_states, forms, seed)
        if sample_time is None:
            self.n_states = n_states
        else:
            self.n_dstates, self.sample_time, self.offset = n_states, sample_time, offset
        self.x0 = list(x0) if x0 is not None else [0.5 * w for w in weights(seed + 1, n_states)]
        self.set_ports(inputs=_input_ports(law), outputs=_output_ports(law))
        self._phi = [FORMS[f][0] for f in law.forms]

    def initial_state(self):
        return list(self.x0)

    def compute_outputs(self, t, x, u):
        law, out = self.law, []
        for j, (size, deps) in enumerate(law.outputs):
            if u is None and deps:
                out.append([math.nan] * size)
                continue
            phi, y = self._phi[j], []
            for e in range(size):
                state, terms = law.output_terms(j, e)
                v = law.c[j]
                if state is not None:
                    v += law.a[j] * phi(x[state])
                for i, el in terms:
                    v += law.b[j][i] * phi(u[i][el])
                y.append(v)
            out.append(y)
        return tuple(out)

    def _next(self, x, u, continuous):
        law, dx = self.law, []
        for s in range(law.n):
            terms, other = law.state_terms(s)
            v = -law.lam[s] * x[s] if continuous else law.rho[s] * x[s]
            for i, el in terms:
                v += law.d[s][i] * u[i][el]
            dx.append(v + law.k[s] * self._phi[len(law.outputs) + s](x[other]))
        return dx

    def derivatives(self, t, x, u):
        return self._next(x, u, True)

    def update(self, t, xd, u):
        return self._next(xd, u, False)


@cache
def _drawn_model(inputs, outputs, n_states, forms, sample_time, offset) -> SymbolicPlant:
    """The drawn law's equations; every weight a parameter, so one model (and one C library) serves every
    seed of a structure."""
    law = _Law(inputs, outputs, n_states, forms, 0)
    m, n = len(inputs), n_states
    u = [sp.symbols(f"u{i}_0:{size}") for i, size in enumerate(inputs)]
    x = sp.symbols(f"x0:{n}") if n else ()
    a, c = sp.symbols(f"a0:{len(outputs)}"), sp.symbols(f"c0:{len(outputs)}")
    b = [sp.symbols(f"b{j}_0:{m}") for j in range(len(outputs))]
    lam = sp.symbols(f"{'lam' if sample_time is None else 'r'}0:{n}")  # the decay rates, or r of a discrete block
    d, k = [sp.symbols(f"d{s}_0:{m}") for s in range(n)], sp.symbols(f"k0:{n}")
    phi = [FORMS[f][1] for f in law.forms]
    exprs = []
    for j, (size, _) in enumerate(outputs):
        ys = []
        for e in range(size):
            state, terms = law.output_terms(j, e)
            v = c[j]
            if state is not None:
                v += a[j] * phi[j](x[state])
            for i, el in terms:
                v += b[j][i] * phi[j](u[i][el])
            ys.append(v)
        exprs.append(Output(f"y{j}", ys))
    evolution = []
    for s in range(n):
        terms, other = law.state_terms(s)
        v = (-lam[s] if sample_time is None else lam[s]) * x[s]
        v += sum((d[s][i] * u[i][el] for i, el in terms), sp.S.Zero)
        evolution.append(v + k[s] * phi[len(outputs) + s](x[(s + 1) % n]))
    names = [*a, *[bi for row in b for bi in row], *c, *lam, *[di for row in d for di in row], *k]
    params = [SymbolicParameter(p, 0.0) for p in names]
    states = [State(xs) for xs in x]
    ins = [Input(f"u{i}", list(ui)) for i, ui in enumerate(u)]
    timing = {} if sample_time is None else dict(discrete_states=states, updates=evolution, sample_time=sample_time,
                                                 offset=offset)
    cont = dict(states=states, derivatives=evolution) if sample_time is None else {}
    return SymbolicPlant("drawn", "a drawn law (tests/diagrams/random/drawn_blocks.py)", inputs=ins, outputs=exprs,
                         parameters=params, **cont, **timing)


def drawn_equations(inputs=(1,), outputs=((1, (0,)),), n_states=0, seed=0, forms=None, sample_time=None,
                    offset=0.0, x0=None) -> SymbolicBlock:
    """The drawn law of :class:`DrawnBlock` (same arguments, same weights) as a SymbolicBlock. An
    output's dependencies are read off its equations: the same as the Python block's."""
    inputs, outputs = tuple(inputs), tuple((size, tuple(deps)) for size, deps in outputs)
    law = _Law(inputs, outputs, n_states, forms, seed)
    model = _drawn_model(inputs, outputs, n_states, law.forms, sample_time, float(offset))
    values = {}
    for j in range(len(outputs)):
        values[f"a{j}"], values[f"c{j}"] = law.a[j], law.c[j]
        values.update({f"b{j}_{i}": law.b[j][i] for i in range(len(inputs))})
    for s in range(n_states):
        if sample_time is None:
            values[f"lam{s}"] = law.lam[s]
        else:
            values[f"r{s}"] = law.rho[s]
        values[f"k{s}"] = law.k[s]
        values.update({f"d{s}_{i}": law.d[s][i] for i in range(len(inputs))})
    if x0 is None and n_states:
        x0 = [0.5 * w for w in weights(seed + 1, n_states)]
    return SymbolicBlock(model, x0=x0, **values)


class Sawtooth(Block):
    """``dx/dt = rate + gain u``, ``y = x`` (no direct feedthrough); one event indicator ``level - x``: where x
    reaches ``level`` from below it drops by ``level``. ``events`` lists the run's event times."""

    hybrid, n_states, n_events = True, 1, 1
    inputs = (Port("u"),)
    outputs = (Port("y", depends_on=()),)

    def __init__(self, rate=1.0, gain=0.5, level=0.4, x0=0.0):
        self.rate, self.gain, self.level, self.x0 = rate, gain, level, x0
        self.events = []

    def start(self, t0):
        self.events = []

    def initial_state(self):
        return [self.x0]

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [self.rate + self.gain * u[0][0]]

    def event_indicators(self, t, x, u):
        return [self.level - x[0]]

    def handle_event(self, t, x, u):
        if x[0] >= self.level:
            self.events.append(t)
            return [x[0] - self.level]
        return list(x)


class Toggle(Block):
    """``y = s u`` (direct feedthrough), the sign ``s`` (+1 at the start) flipped by time events every
    ``period`` seconds from ``t0 + phase`` on. ``events`` lists the run's event times."""

    hybrid = True
    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def __init__(self, period=0.037, phase=0.011):
        self.period, self.phase = period, phase
        self.start(0.0)

    def start(self, t0):
        self.t0, self.k, self.sign, self.events = t0, 0, 1.0, []

    def next_event_time(self):
        return self.t0 + self.phase + self.k * self.period

    def compute_outputs(self, t, x, u):
        return ([self.sign * u[0][0]],)

    def handle_event(self, t, x, u):
        if t >= self.next_event_time() - 1e-12 * max(1.0, abs(t)):
            self.sign, self.k = -self.sign, self.k + 1
            self.events.append(t)
        return x
