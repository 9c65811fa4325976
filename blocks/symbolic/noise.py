"""The equations of the library's seeded noises (UniformNoise, WhiteNoise), for the C backend: sampled
models without states whose output at hit ``k`` is a function of numpy's PCG64 draws by index
(:func:`blocks.symbolic.random.pcg64_uniform`), so Python, the fused C and an FMU draw the same bits.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy.codegen.cfunctions import log1p

from ..units import element_units
from .block import SymbolicBlock
from .elements import element_parameters, element_values
from .exact import grouped, quotient, sqrt_call
from .plant import Output, SymbolicParameter, SymbolicPlant
from .random import pcg64_uniform

__all__ = ["uniform_noise", "white_noise"]


def _hit(t, sample_time: float, offset: float):
    """The hit index k = round((t - offset) / Ts), 0 before the first hit (as the Python blocks round it)."""
    return sp.Max(0, sp.floor((t - offset) / sample_time + sp.Rational(1, 2)))


def _seed_parameter(seed) -> SymbolicParameter:
    return SymbolicParameter(seed, 0.0, None, 0.0, 2.0 ** 53, "seed of numpy's PCG64 stream (an integer)")


@cache
def _uniform_noise_model(n: int, sample_time: float, offset: float, unit) -> SymbolicPlant:
    """y_i = low_i + (high_i - low_i) r_i at hit k = round((t - offset) / Ts) (0 before), r_i the
    (k n + i)-th draw of numpy's PCG64 stream seeded with ``seed``: a sampled model without states."""
    t, seed, units = sp.Symbol("t"), sp.Symbol("seed"), element_units(unit, n)
    k = _hit(t, sample_time, offset)
    (low, low_params), (high, high_params) = element_parameters("low", n, -1.0, units), \
        element_parameters("high", n, 1.0, units)
    params = [_seed_parameter(seed)] + low_params + high_params
    y = [low[i] + (high[i] - low[i]) * pcg64_uniform(seed, k * n + i) for i in range(n)]
    return SymbolicPlant("UniformNoise", "y = low + (high - low) r, r the PCG64 draws of hit k",
                         outputs=[Output("y", y, unit=units, description="bounded uniform noise")],
                         parameters=params, time=t, sample_time=sample_time, offset=offset)


def uniform_noise(n: int, sample_time: float, offset: float, unit, low, high, seed: int) -> SymbolicBlock:
    return SymbolicBlock(_uniform_noise_model(n, float(sample_time), float(offset), unit), seed=float(seed),
                         **element_values(low=low, high=high))


@cache
def _white_noise_model(n: int, sample_time: float, offset: float, unit) -> SymbolicPlant:
    """y_i = sqrt(power / Ts) sqrt(-2 log1p(-r_i)) cos(2 pi s_i) (Box-Muller, in the Python block's order) at
    hit k = round((t - offset) / Ts) (0 before), r_i and s_i the (2 k n + i)-th and (2 k n + n + i)-th draws of
    numpy's PCG64 stream seeded with ``seed``: a sampled model without states. ``Ts`` is a parameter held at
    the sample time (power / Ts is then the division the Python block does, not a product by 1 / Ts)."""
    t, seed, power, ts = sp.symbols("t seed power Ts")
    k = _hit(t, sample_time, offset)
    params = [_seed_parameter(seed),
              SymbolicParameter(power, 0.1, None, 0.0, description="noise power: the power spectral density's height"),
              SymbolicParameter(ts, sample_time, "s", sample_time, sample_time, "sample time (the model's; fixed)")]
    scale = sqrt_call(quotient(power, ts))
    y = [grouped(scale * sqrt_call(-2.0 * log1p(-pcg64_uniform(seed, 2 * k * n + i))))
         * sp.cos(grouped(2 * sp.pi) * pcg64_uniform(seed, 2 * k * n + n + i)) for i in range(n)]
    return SymbolicPlant("WhiteNoise", "y = sqrt(power / Ts) sqrt(-2 ln(1 - r)) cos(2 pi s), r, s the PCG64 draws of hit k",
                         outputs=[Output("y", y, unit=element_units(unit, n), description="band-limited white noise")],
                         parameters=params, time=t, sample_time=sample_time, offset=offset)


def white_noise(n: int, sample_time: float, offset: float, unit, power: float, seed: int) -> SymbolicBlock:
    return SymbolicBlock(_white_noise_model(n, float(sample_time), float(offset), unit), seed=float(seed), power=power,
                         Ts=float(sample_time))
