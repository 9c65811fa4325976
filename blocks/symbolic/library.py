"""The equations of the library's simple blocks (Constant, Gain, Sum; DeadZone, Abs, Sign, Switch,
MinMax, RateLimiter; UniformNoise), for the C backend.

``Constant(...).as_symbolic()`` and its kin return these: a :class:`SymbolicBlock` with the same
ports and values, so the master fuses them with the symbolic blocks around them. The Python
blocks stay the fast path in Python; ``tests/blocks/symbolic/test_library_forms.py`` ties each
to its equations.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from ..units import element_units
from .block import SymbolicBlock
from .plant import Input, Output, State, SymbolicParameter, SymbolicPlant
from .random import pcg64_uniform

__all__ = ["constant", "gain", "signed_sum", "elementwise", "switch", "minmax", "rate_limiter", "uniform_noise"]


@cache
def _constant_model(n: int, unit) -> SymbolicPlant:
    c, units = sp.symbols(f"c0:{n}"), element_units(unit, n)
    return SymbolicPlant("Constant", "y = value",
                         parameters=[SymbolicParameter(ci, 0.0, ui, description=f"value[{i + 1}]")
                                     for i, (ci, ui) in enumerate(zip(c, units))],
                         outputs=[Output("y", list(c), unit=units, description="constant value")])


def constant(n: int, unit, value) -> SymbolicBlock:
    return SymbolicBlock(_constant_model(n, unit), **{f"c{i}": v for i, v in enumerate(value)})


@cache
def _gain_model(n: int) -> SymbolicPlant:
    k, u = sp.Symbol("k"), sp.symbols(f"u0:{n}")
    return SymbolicPlant("Gain", "y = k u", parameters=[SymbolicParameter(k, 1.0)],
                         inputs=[Input("u", list(u))], outputs=[Output("y", [k * ui for ui in u])])


def gain(n: int, k: float) -> SymbolicBlock:
    return SymbolicBlock(_gain_model(n), k=k)


@cache
def _sum_model(signs: tuple, n: int) -> SymbolicPlant:
    us = [sp.symbols(f"u{j + 1}_0:{n}") for j in range(len(signs))]
    y = [sum((int(s) * u[i] for s, u in zip(signs, us)), sp.S.Zero) for i in range(n)]
    return SymbolicPlant("Sum", "y = sum of signed inputs",
                         inputs=[Input(f"u{j + 1}", list(u)) for j, u in enumerate(us)], outputs=[Output("y", y)])


def signed_sum(signs, n: int) -> SymbolicBlock:
    return SymbolicBlock(_sum_model(tuple(signs), n))


#: The element-wise blocks of ``blocks.library.discontinuities``: their parameters and sympy law.
_ELEMENTWISE = {
    "DeadZone": (("lower", "upper"), lambda u, lower, upper: sp.Piecewise(
        (u - upper, u > upper), (u - lower, u < lower), (sp.S.Zero, True))),
    "Abs": ((), sp.Abs),
    "Sign": ((), sp.sign),
}


@cache
def _elementwise_model(kind: str, n: int) -> SymbolicPlant:
    names, law = _ELEMENTWISE[kind]
    u, p = sp.symbols(f"u0:{n}"), [sp.Symbol(name) for name in names]
    return SymbolicPlant(kind, f"element-wise {kind}", inputs=[Input("u", list(u))],
                         parameters=[SymbolicParameter(s, 0.0) for s in p],
                         outputs=[Output("y", [law(ui, *p) for ui in u])])


def elementwise(kind: str, n: int, **values) -> SymbolicBlock | None:
    """DeadZone (``lower``, ``upper``), Abs or Sign on ``n`` elements, as equations (None for another kind)."""
    return SymbolicBlock(_elementwise_model(kind, n), **values) if kind in _ELEMENTWISE else None


@cache
def _switch_model(criterion: str, n: int) -> SymbolicPlant:
    u1, u2, u3 = (sp.symbols(f"u{j}_0:{n}") for j in (1, 2, 3))
    th = sp.Symbol("threshold")
    passes = {">=": lambda c: c >= th, ">": lambda c: c > th, "!=0": lambda c: sp.Ne(c, 0)}[criterion]
    return SymbolicPlant("Switch", f"y = u1 where u2 {criterion} threshold, else u3",
                         inputs=[Input(f"u{j}", list(s)) for j, s in ((1, u1), (2, u2), (3, u3))],
                         parameters=[SymbolicParameter(th, 0.0)],
                         outputs=[Output("y", [sp.Piecewise((a, passes(c)), (b, True)) for a, c, b in zip(u1, u2, u3)])])


def switch(criterion: str, n: int, threshold: float) -> SymbolicBlock:
    return SymbolicBlock(_switch_model(criterion, n), threshold=threshold)


@cache
def _minmax_model(function: str, n_inputs: int, n: int) -> SymbolicPlant:
    f = sp.Min if function == "min" else sp.Max
    us = [sp.symbols(f"u{j + 1}_0:{n}") for j in range(n_inputs)]
    y = [f(*us[0])] if n_inputs == 1 else [f(*(u[i] for u in us)) for i in range(n)]
    return SymbolicPlant("MinMax", f"element-wise {function}", outputs=[Output("y", y)],
                         inputs=[Input(f"u{j + 1}", list(u)) for j, u in enumerate(us)])


def minmax(function: str, n_inputs: int, n: int) -> SymbolicBlock:
    return SymbolicBlock(_minmax_model(function, n_inputs, n))


@cache
def _rate_limiter_model(n: int, discrete: bool, ts: float | None) -> SymbolicPlant:
    u, y = sp.symbols(f"u0:{n}"), sp.symbols(f"y0:{n}")
    rising, falling, tau = sp.symbols("rising falling tau")
    params = [SymbolicParameter(rising, 1.0), SymbolicParameter(falling, -1.0), SymbolicParameter(tau, 1e-3)]
    if discrete:
        step = [yi + sp.Min(sp.Max(ui - yi, falling * ts), rising * ts) for ui, yi in zip(u, y)]
        return SymbolicPlant("RateLimiter", "y_k = y_{k-1} + clip(u_k - y_{k-1}, falling Ts, rising Ts)",
                             inputs=[Input("u", list(u))], outputs=[Output("y", step)], parameters=params,
                             discrete_states=[State(yi) for yi in y], updates=step, sample_time=ts)
    return SymbolicPlant("RateLimiter", "dy/dt = clip((u - y) / tau, falling, rising)",
                         inputs=[Input("u", list(u))], outputs=[Output("y", list(y))], parameters=params,
                         states=[State(yi) for yi in y],
                         derivatives=[sp.Min(sp.Max((ui - yi) / tau, falling), rising) for ui, yi in zip(u, y)])


def rate_limiter(n: int, sample_time, y0, rising: float, falling: float, tau: float) -> SymbolicBlock:
    return SymbolicBlock(_rate_limiter_model(n, sample_time is not None, sample_time), x0=y0,
                         rising=rising, falling=falling, tau=tau)


@cache
def _uniform_noise_model(n: int, sample_time: float, offset: float, unit) -> SymbolicPlant:
    """y_i = low_i + (high_i - low_i) r_i at hit k = round((t - offset) / Ts) (0 before), r_i the
    (k n + i)-th draw of numpy's PCG64 stream seeded with ``seed``: a sampled model without states."""
    t, seed = sp.Symbol("t"), sp.Symbol("seed")
    low, high, units = sp.symbols(f"low0:{n}"), sp.symbols(f"high0:{n}"), element_units(unit, n)
    k = sp.Max(0, sp.floor((t - offset) / sample_time + sp.Rational(1, 2)))
    params = [SymbolicParameter(seed, 0.0, None, 0.0, 2.0 ** 53, "seed of numpy's PCG64 stream (an integer)")]
    for name, symbols, default in (("low", low, -1.0), ("high", high, 1.0)):
        params += [SymbolicParameter(s, default, u, description=f"{name}[{i + 1}]")
                   for i, (s, u) in enumerate(zip(symbols, units))]
    y = [low[i] + (high[i] - low[i]) * pcg64_uniform(seed, k * n + i) for i in range(n)]
    return SymbolicPlant("UniformNoise", "y = low + (high - low) r, r the PCG64 draws of hit k",
                         outputs=[Output("y", y, unit=units, description="bounded uniform noise")],
                         parameters=params, time=t, sample_time=sample_time, offset=offset)


def uniform_noise(n: int, sample_time: float, offset: float, unit, low, high, seed: int) -> SymbolicBlock:
    values = {f"low{i}": v for i, v in enumerate(low)} | {f"high{i}": v for i, v in enumerate(high)}
    return SymbolicBlock(_uniform_noise_model(n, float(sample_time), float(offset), unit), seed=float(seed), **values)
