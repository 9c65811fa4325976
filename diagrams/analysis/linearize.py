"""``linearize``: a continuous diagram's linear model between its exposed inputs and outputs at a point."""

from __future__ import annotations

import numpy as np

from ..graph import Diagram
from .model import PointModel

__all__ = ["linearize"]


def linearize(diagram: Diagram, t: float = 0.0, x=None, u=None):
    """``control.StateSpace`` of ``dx = A dx + B du``, ``dy = C dx + D du`` at ``(t, x, u)``.

    Inputs are the diagram's exposed inputs (``Diagram.expose_input``), outputs its exposed outputs
    (``Diagram.expose_output``), states every block's continuous states, named ``block.state[i]``
    (a vector port's scalars ``name[i]``). ``x``: None (the blocks' initial states), the full state
    vector, or ``{block: values}`` over the initial states; ``u``: None (zeros), the stacked input
    vector, or ``{input: values}``. Exact where blocks give their Jacobians (a PlantBlock of a
    SymbolicPlant, a continuous StateSpace), central finite differences of the other blocks'
    methods; ``sys.jacobians`` says which, per block (:mod:`diagrams.analysis.model`). A model-exchange
    FMU is started at ``t`` for it (its initial event with the inputs the diagram gives it at ``u`` and
    the other blocks' initial states), its states then set to ``x``, and stopped after; its Jacobians
    come from its directional derivatives where it provides them, else by central differences.
    """
    import control

    model = PointModel(diagram, "linearize")
    uv = model.input_vector(u)
    with model.running(float(t), uv):
        A, B, C, D, how = model.jacobian(float(t), model.state_vector(x), uv)
    names = dict(outputs=model.output_names or None, states=model.state_names or None, name=diagram.name)
    if B.shape[1]:
        sys = control.ss(A, B, C, D, 0, inputs=model.input_names, **names)
    else:  # python-control reads an empty (1, 0) B or D as (0, 0) and refuses: made with one input, then none
        sys = control.ss(A, np.zeros((A.shape[0], 1)), C, np.zeros((C.shape[0], 1)), 0, inputs=["none"], **names)
        sys.B, sys.D, sys.ninputs, sys.input_index = B, D, 0, {}
    sys.jacobians = how
    return sys
