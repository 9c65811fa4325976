"""The equations of the library's time sources (Clock, Sine, Step, Ramp, Pulse, Chirp), for the C backend.

Each is an output of the model's time ``t`` and its parameters, written in the operation order of
the Python block (:mod:`blocks.symbolic.exact`), so the fused C and an FMU give its bits.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from ..units import element_units
from .block import SymbolicBlock
from .elements import element_parameters, element_values
from .exact import grouped, quotient
from .plant import Constraint, Output, SymbolicParameter, SymbolicPlant

__all__ = ["clock", "sine", "step", "ramp", "pulse", "chirp"]

T = sp.Symbol("t")


def _parameters(spec, unit) -> tuple[list, list]:
    """(symbols, SymbolicParameters) of ``spec``: (name, default, unit or "y" for the output's, min, text)."""
    symbols = [sp.Symbol(name) for name, *_ in spec]
    params = [SymbolicParameter(s, default, unit if u == "y" else u, low, description=text)
              for s, (_, default, u, low, text) in zip(symbols, spec)]
    return symbols, params


@cache
def _clock_model() -> SymbolicPlant:
    return SymbolicPlant("Clock", "y = t", outputs=[Output("y", [T], unit="s", description="simulation time")], time=T)


def clock() -> SymbolicBlock:
    return SymbolicBlock(_clock_model())


@cache
def _sine_model(unit) -> SymbolicPlant:
    (a, w, p, b), params = _parameters((("amplitude", 1.0, "y", -sp.oo, "amplitude"),
                                        ("omega", 1.0, "rad/s", -sp.oo, "angular frequency"),
                                        ("phase", 0.0, "rad", -sp.oo, "phase at t = 0"),
                                        ("bias", 0.0, "y", -sp.oo, "mean value")), unit)
    return SymbolicPlant("Sine", "y = bias + amplitude sin(omega t + phase)", parameters=params, time=T,
                         outputs=[Output("y", [b + a * sp.sin(w * T + p)], unit=unit, description="sinusoid")])


def sine(unit, amplitude, omega, phase, bias) -> SymbolicBlock:
    return SymbolicBlock(_sine_model(unit), amplitude=amplitude, omega=omega, phase=phase, bias=bias)


@cache
def _step_model(n: int, unit) -> SymbolicPlant:
    t_step, units = sp.Symbol("t_step"), element_units(unit, n)
    (before, before_params), (after, after_params) = element_parameters("before", n, 0.0, units), \
        element_parameters("after", n, 1.0, units)
    params = [SymbolicParameter(t_step, 0.0, "s", description="step time")] + before_params + after_params
    y = [sp.Piecewise((a, T >= t_step), (b, True)) for a, b in zip(after, before)]
    return SymbolicPlant("Step", "y = before for t < t_step, after from t_step on", parameters=params, time=T,
                         outputs=[Output("y", y, unit=units, description="step")])


def step(n: int, unit, t_step, before, after) -> SymbolicBlock:
    return SymbolicBlock(_step_model(n, unit), t_step=t_step, **element_values(before=before, after=after))


@cache
def _ramp_model(unit) -> SymbolicPlant:
    (slope, t_start, initial), params = _parameters((
        ("slope", 1.0, None, -sp.oo, "rate of rise (output units per second)"),
        ("t_start", 0.0, "s", -sp.oo, "start time"), ("initial", 0.0, "y", -sp.oo, "output before the start")), unit)
    return SymbolicPlant("Ramp", "y = initial + slope max(0, t - t_start)", parameters=params, time=T,
                         outputs=[Output("y", [initial + slope * sp.Max(0, T - t_start)], unit=unit,
                                         description="ramp")])


def ramp(unit, slope, t_start, initial) -> SymbolicBlock:
    return SymbolicBlock(_ramp_model(unit), slope=slope, t_start=t_start, initial=initial)


@cache
def _pulse_model(unit) -> SymbolicPlant:
    (amplitude, period, duty, delay, bias), params = _parameters((
        ("amplitude", 1.0, "y", -sp.oo, "pulse height"), ("period", 1.0, "s", 0.0, "period"),
        ("duty", 0.5, None, 0.0, "fraction of the period the pulse is high"),
        ("delay", 0.0, "s", 0.0, "time of the first rising edge"), ("bias", 0.0, "y", -sp.oo, "output between pulses")),
        unit)
    params[2] = SymbolicParameter(duty, 0.5, None, 0.0, 1.0, params[2].description)
    phase = quotient(T - delay, period)
    high = phase - sp.floor(phase + 1e-12) < duty - 1e-12  # the Python block's tolerance at the edges
    y = sp.Piecewise((bias, T < delay), (bias + amplitude, high), (bias, True))
    return SymbolicPlant("Pulse", "y = bias + amplitude for the first duty of every period from delay on, else bias",
                         parameters=params, constraints=[Constraint(period > 0, "the period must be > 0 s")],
                         time=T, outputs=[Output("y", [y], unit=unit, description="pulse train")])


def pulse(unit, amplitude, period, duty, delay, bias) -> SymbolicBlock:
    return SymbolicBlock(_pulse_model(unit), amplitude=amplitude, period=period, duty=duty, delay=delay, bias=bias)


@cache
def _chirp_model(unit) -> SymbolicPlant:
    (amplitude, f0, f1, t1), params = _parameters((
        ("amplitude", 1.0, "y", -sp.oo, "amplitude"), ("f0", 0.1, "Hz", 0.0, "frequency at t = 0"),
        ("f1", 1.0, "Hz", 0.0, "frequency at t = t1"), ("t1", 100.0, "s", 0.0, "time the frequency reaches f1")), unit)
    k = quotient(f1 - f0, t1)
    # amplitude sin(2 pi (f0 t + 0.5 k t t)) in the Python block's order: ((0.5 k) t) t
    phase = grouped(2 * sp.pi) * grouped(grouped(f0 * T) + grouped(grouped(grouped(0.5 * k) * T) * T))
    return SymbolicPlant("Chirp", "y = amplitude sin(2 pi (f0 t + k t^2 / 2)), k = (f1 - f0) / t1",
                         parameters=params, constraints=[Constraint(t1 > 0, "t1 must be > 0 s")], time=T,
                         outputs=[Output("y", [amplitude * sp.sin(phase)], unit=unit, description="frequency sweep")])


def chirp(unit, amplitude, f0, f1, t1) -> SymbolicBlock:
    return SymbolicBlock(_chirp_model(unit), amplitude=amplitude, f0=f0, f1=f1, t1=t1)
