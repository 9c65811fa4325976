"""The variables of an exported FMU and their value references (the same layout in FMI 2.0 and 3.0).

Value reference 0 is time, then the states, their derivatives, the inputs, the outputs, the plant
parameters and, with Co-Simulation, the internal RK4 step ``rk4_step``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from blocks.symbolic import SymbolicPlant

from .units import base_units, derivative_unit

__all__ = ["INTERNAL_STEP_NAME", "Var", "Layout", "variable_layout"]

INTERNAL_STEP_NAME = "rk4_step"


@dataclass(frozen=True)
class Var:
    """One scalar variable of the FMU."""

    name: str
    vr: int
    causality: str
    variability: str
    initial: str | None
    start: float | None
    unit: str | None
    description: str
    min: float | None = None
    max: float | None = None
    derivative_of: int | None = None  # value reference of the state


@dataclass(frozen=True)
class Layout:
    """All variables in value-reference order, and the first value reference of each group."""

    variables: tuple[Var, ...]
    vr_x: int
    vr_dx: int
    vr_u: int
    vr_y: int
    vr_p: int
    vr_step: int | None

    @property
    def n_vr(self) -> int:
        return len(self.variables)


def variable_layout(plant: SymbolicPlant, has_cs: bool, internal_step: float) -> Layout:
    """The variables of ``plant``'s FMU; ``internal_step`` is the default of ``rk4_step`` (Co-Simulation)."""
    nx, nu, ny, npar = plant.n_states, plant.n_inputs, plant.n_outputs, len(plant.parameters)
    vr_x = 1
    vr_dx, vr_u = vr_x + nx, vr_x + 2 * nx
    vr_y = vr_u + nu
    vr_p = vr_y + ny
    out = [Var("time", 0, "independent", "continuous", None, None, "s", "Simulation time")]
    for i, s in enumerate(plant.states):
        out.append(Var(s.name, vr_x + i, "local", "continuous", "exact", s.start, s.unit,
                       s.description or f"state {s.name}"))
    for i, s in enumerate(plant.states):
        out.append(Var(f"der({s.name})", vr_dx + i, "local", "continuous", "calculated", None,
                       derivative_unit(s.unit), f"time derivative of {s.name}", derivative_of=vr_x + i))
    for i, s in enumerate(plant.input_scalars):
        out.append(Var(s.name, vr_u + i, "input", "continuous", None, s.start, s.unit, s.description))
    for i, s in enumerate(plant.output_scalars):
        out.append(Var(s.name, vr_y + i, "output", "continuous", "calculated", None, s.unit, s.description))
    for i, p in enumerate(plant.parameters):
        out.append(Var(p.name, vr_p + i, "parameter", "tunable", "exact", p.default, p.unit,
                       p.description or f"parameter {p.name}", p.min, p.max))
    vr_step = None
    if has_cs:
        if INTERNAL_STEP_NAME in {v.name for v in out}:
            raise ValueError(f"plant '{plant.name}': the name '{INTERNAL_STEP_NAME}' is reserved for the "
                             f"Co-Simulation step size")
        vr_step = vr_p + npar
        out.append(Var(INTERNAL_STEP_NAME, vr_step, "parameter", "tunable", "exact", internal_step, "s",
                       "Co-Simulation only: internal fixed RK4 step; each communication step H is split into "
                       "ceil(H/rk4_step) equal substeps that end exactly on the communication point",
                       1e-12, math.inf))
    for v in out:
        if v.unit is not None:
            try:
                base_units(v.unit)
            except ValueError as error:
                raise ValueError(f"plant '{plant.name}': variable '{v.name}': {error}") from None
    return Layout(tuple(out), vr_x, vr_dx, vr_u, vr_y, vr_p, vr_step)
