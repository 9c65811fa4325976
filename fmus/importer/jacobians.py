"""A model-exchange FMU's Jacobians at a point, from its directional derivatives (FMI 2.0
``fmi2GetDirectionalDerivative``, FMI 3.0 ``fmi3GetDirectionalDerivative``) or, FMI 3.0, its adjoint
derivatives (``fmi3GetAdjointDerivative``, used where it offers them and there are fewer unknowns than
knowns: one call per row instead of one per column).

The knowns are the continuous states (the variables the ``Derivatives`` of the ModelStructure are the
``derivative=`` of, in that order: the order of the state vector) and the float inputs; the unknowns the
state derivatives and the float outputs; an output that is a state itself (the same variable) has the
unit row of that state, not asked of the FMU (the Reference FMU VanDerPol answers 0 for d x0 / d x0). Integer, Boolean, String and Binary ports are piecewise constant
(their rows and columns are zero). Where the FMU offers neither, or has outputs the standard does not
promise derivatives of (observed locals, Float32 ports), :func:`fmu_jacobians` returns None and the
analysis takes central differences of the FMU's own functions, re-setting time, states and inputs at each
probe (in continuous-time mode they are the whole point: no FMU state needs saving).
"""

from __future__ import annotations

from ctypes import c_double, c_uint

import numpy as np

__all__ = ["fmu_jacobians", "asks_directional"]

_FLOAT64 = ("Real", "Float64")


def _places(ports, size, skip=()) -> tuple[list, list, int, list]:
    """(value references, places in the stacked vector, its length, the places of the ``skip`` variables by
    value reference) of the Float64 variables of ``ports``."""
    vrs, places, at, skipped = [], [], 0, []
    for _, vs in ports:
        for var in vs:
            n = size(var)
            if var.type in _FLOAT64:
                if var.valueReference in skip:
                    skipped.append((var.valueReference, range(at, at + n)))
                else:
                    vrs.append(var.valueReference)
                    places.extend(range(at, at + n))
            at += n
    return vrs, places, at, skipped


def asks_directional(blk) -> bool:
    """Whether :func:`fmu_jacobians` asks the FMU (model exchange, directional derivatives provided, no
    observed variables or Float32 ports), or returns None."""
    if blk.interface != "me" or not getattr(blk.kind, "providesDirectionalDerivative", False) or blk.observed_names:
        return False
    return not any(v.type == "Float32" for _, vs in blk.in_ports + blk.out_ports for v in vs)


def fmu_jacobians(blk, t: float, x, u, adjoint: bool | None = None) -> tuple | None:
    """``(dfdx, dfdu, dgdx, dgdu, how)`` of the model-exchange :class:`~.block.FmuBlock` ``blk`` at
    ``(t, x, u)``, or None (see the module docstring). ``adjoint``: None chooses (see there), True or False
    asks for the adjoint or the directional derivatives."""
    kind = blk.kind
    if not asks_directional(blk):
        return None
    blk.derivatives(t, x, u)  # the point set, and the FMU's values computed there
    md, n = blk.md, blk.n_states
    states = [d.variable.derivative.valueReference for d in md.derivatives]
    rates = [d.variable.valueReference for d in md.derivatives]
    first = dict(zip(states, np.cumsum([0] + [blk.size(d.variable) for d in md.derivatives])))
    in_vrs, in_places, nu, _ = _places(blk.in_ports, blk.size)
    out_vrs, out_places, ny, outputs_that_are_states = _places(blk.out_ports, blk.size, first)
    knowns, unknowns = states + in_vrs, rates + out_vrs
    cols = list(range(n)) + [n + p for p in in_places]  # the full matrix's columns of the known values
    rows = list(range(n)) + [n + p for p in out_places]
    J = np.zeros((n + ny, n + nu))
    for vr, places in outputs_that_are_states:  # the state itself: its unit rows, not asked of the FMU
        for k, place in enumerate(places):
            J[n + place, first[vr] + k] = 1.0
    fmi = blk._fmi
    k_ref, u_ref = (c_uint * len(knowns))(*knowns), (c_uint * len(unknowns))(*unknowns)
    if adjoint is None:
        adjoint = getattr(kind, "providesAdjointDerivatives", False) and blk.version == "3" and len(rows) < len(cols)
    n_in, n_out = (len(rows), len(cols)) if adjoint else (len(cols), len(rows))
    if not knowns or not unknowns:
        n_in = 0  # nothing to ask
    seed, result = (c_double * max(n_in, 1))(), (c_double * max(n_out, 1))()
    for i in range(n_in):
        seed[i] = 1.0
        if adjoint:
            fmi.adjoint_derivative(u_ref, len(unknowns), k_ref, len(knowns), seed, n_in, result, n_out)
            J[rows[i], cols] = result[:n_out]
        else:
            fmi.directional_derivative(u_ref, len(unknowns), k_ref, len(knowns), seed, n_in, result, n_out)
            J[rows, cols[i]] = result[:n_out]
        seed[i] = 0.0
    function = f"fmi{blk.version}Get{'Adjoint' if adjoint else 'Directional'}Derivative"
    return J[:n, :n], J[:n, n:], J[n:, :n], J[n:, n:], f"directional derivatives ({function})"
