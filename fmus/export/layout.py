"""The variables of an exported FMU and their value references (the same layout in FMI 2.0 and 3.0).

Value reference 0 is time, then the continuous states, their derivatives, the inputs, the outputs,
the model parameters, one start parameter per continuous and per discrete state (``<state>_start``,
see :func:`start_name`), the discrete states, the held values and, with Co-Simulation, the internal
RK4 step ``rk4_step``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from blocks.symbolic import SymbolicSystem

from .names import STRUCTURED_RULE, is_structured_name
from .units import base_units, derivative_unit
from .xml_text import xml_problem

__all__ = ["INTERNAL_STEP_NAME", "Var", "Layout", "variable_layout", "start_name"]

INTERNAL_STEP_NAME = "rk4_step"
_INDEX = re.compile(r"(\[[0-9,]+\])\Z")


def start_name(state: str) -> str:
    """The start parameter of ``state``: ``x`` -> ``x_start``, ``robot.q[1]`` -> ``robot.q_start[1]``,
    ``'my x'`` -> ``'my x_start'`` (the suffix goes before an array index and inside a quoted name, so the
    name stays a structured FMI name)."""
    match = _INDEX.search(state)
    base, index = (state[:match.start()], match.group(1)) if match else (state, "")
    if base.endswith("'") and len(base) > 1:
        return f"{base[:-1]}_start'{index}"
    return f"{base}_start{index}"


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
    vr_x0: int  # start parameters: NX continuous, then NXD discrete
    vr_xd: int
    vr_h: int
    vr_step: int | None

    @property
    def n_vr(self) -> int:
        return len(self.variables)


def _check_texts(system: SymbolicSystem, variables) -> None:
    """Every variable's name is a structured FMI name; the names, units and descriptions, and the model's
    description, are text XML 1.0 can hold (ValueError naming the model and the variable)."""
    problem = xml_problem(system.description)
    if problem:
        raise ValueError(f"model '{system.name}': its description {problem}")
    for v in variables:
        if not is_structured_name(v.name):
            raise ValueError(f"model '{system.name}': variable {v.name!r} is not a name under {STRUCTURED_RULE}")
        for what, text in (("unit", v.unit), ("description", v.description)):
            problem = xml_problem(text or "")
            if problem:
                raise ValueError(f"model '{system.name}': the {what} of variable {v.name!r} {problem}")


def variable_layout(system: SymbolicSystem, has_cs: bool, internal_step: float) -> Layout:
    """The variables of ``system``'s FMU; ``internal_step`` is the default of ``rk4_step`` (Co-Simulation)."""
    nx, nu, ny, npar = system.n_states, system.n_inputs, system.n_outputs, len(system.parameters)
    nxd, nh = len(system.discrete_states), len(system.held)
    vr_x = 1
    vr_dx, vr_u = vr_x + nx, vr_x + 2 * nx
    vr_y = vr_u + nu
    vr_p = vr_y + ny
    vr_x0 = vr_p + npar
    vr_xd = vr_x0 + nx + nxd
    vr_h = vr_xd + nxd
    out = [Var("time", 0, "independent", "continuous", None, None, "s", "Simulation time")]
    for i, s in enumerate(system.states):
        out.append(Var(s.name, vr_x + i, "local", "continuous", "exact", s.start, s.unit,
                       s.description or f"state {s.name}"))
    for i, s in enumerate(system.states):
        out.append(Var(f"der({s.name})", vr_dx + i, "local", "continuous", "calculated", None,
                       derivative_unit(s.unit), f"time derivative of {s.name}", derivative_of=vr_x + i))
    for i, s in enumerate(system.input_scalars):
        out.append(Var(s.name, vr_u + i, "input", "continuous", None, s.start, s.unit, s.description))
    for i, s in enumerate(system.output_scalars):
        variability = "discrete" if system.is_discrete_output(i) else "continuous"
        out.append(Var(s.name, vr_y + i, "output", variability, "calculated", None, s.unit, s.description))
    for i, p in enumerate(system.parameters):
        out.append(Var(p.name, vr_p + i, "parameter", "tunable", "exact", p.default, p.unit,
                       p.description or f"parameter {p.name}", p.min, p.max))
    for i, (s, kind) in enumerate([(s, "state") for s in system.states] +
                                  [(s, "discrete state") for s in system.discrete_states]):
        out.append(Var(start_name(s.name), vr_x0 + i, "parameter", "fixed", "exact", s.start, s.unit,
                       f"start value of the {kind} {s.name}; setting it before the end of initialization also "
                       f"sets {s.name} (whichever of the two is set last wins)"))
    for i, s in enumerate(system.discrete_states):
        out.append(Var(s.name, vr_xd + i, "local", "discrete", "exact", s.start, s.unit,
                       s.description or f"discrete state {s.name}"))
    for i, s in enumerate(system.held):
        out.append(Var(s.name, vr_h + i, "local", "discrete", "exact", s.start, s.unit,
                       s.description or f"held value {s.name}"))
    vr_step = None
    if has_cs:
        vr_step = vr_h + nh
        out.append(Var(INTERNAL_STEP_NAME, vr_step, "parameter", "tunable", "exact", internal_step, "s",
                       "Co-Simulation only: internal fixed RK4 step; each communication step H (each part "
                       "between sample hits) is split into ceil(H/rk4_step) equal substeps that end exactly "
                       "on the communication point (the hit)", 1e-12, math.inf))
    _check_texts(system, out)
    seen: dict[str, Var] = {}
    for v in out:
        if v.name in seen:
            why = (" (reserved for the Co-Simulation step size)" if v.name == INTERNAL_STEP_NAME else
                   " (a state's start parameter has that name)" if v.vr >= vr_x0 else "")
            raise ValueError(f"model '{system.name}': the name '{v.name}' is used twice{why}")
        seen[v.name] = v
    for v in out:
        if v.unit is not None:
            try:
                base_units(v.unit)
            except ValueError as error:
                raise ValueError(f"model '{system.name}': variable '{v.name}': {error}") from None
    return Layout(tuple(out), vr_x, vr_dx, vr_u, vr_y, vr_p, vr_x0, vr_xd, vr_h, vr_step)
