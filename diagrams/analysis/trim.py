"""``trim``: an equilibrium (operating point) of a continuous diagram, as Simulink's trim finds one."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DiagramError
from ..graph import Diagram
from .model import PointModel

__all__ = ["trim", "Trim"]


@dataclass
class Trim:
    """An operating point: states ``x`` (named ``states``), exposed inputs ``u`` (``inputs``), outputs
    ``y`` (``outputs``), the derivatives ``dx`` there and the largest residual left."""

    x: np.ndarray
    u: np.ndarray
    y: np.ndarray
    dx: np.ndarray
    residual: float
    states: list
    inputs: list
    outputs: list


def _indices(names_or_blocks, names, what, where):
    out = []
    for item in names_or_blocks:
        hits = [i for i, n in enumerate(names) if n == item or n.split(".state[")[0] == item
                or n.split("[")[0] == item]
        if not hits:
            raise DiagramError(f"trim: {what} {item!r} is not {where}; {where.split(' ', 1)[1]}s: {names}")
        out += hits
    return sorted(set(out))


def trim(diagram: Diagram, x=None, u=None, y: dict | None = None, *, fix_states=(), free_inputs=(),
         t: float = 0.0, tol: float = 1e-9) -> Trim:
    """Find ``x`` (and the ``free_inputs``) with ``dx/dt = 0`` and the exposed outputs at ``y``.

    ``x`` and ``u`` are the starting guess (and the values of the fixed ones), as for
    :func:`~diagrams.analysis.linearize.linearize`; ``y`` maps exposed outputs to their targets;
    ``fix_states`` names states (``block.state[i]``) or blocks held at ``x``; ``free_inputs`` names
    exposed inputs that are unknowns (the others are held at ``u``). Solved by least squares
    (SciPy's trust-region reflective) with the diagram's Jacobian (:mod:`.model`: exact where the
    blocks give theirs). Raises :class:`DiagramError` unless every residual ends below ``tol``.
    """
    model = PointModel(diagram, "trim")
    with model.running(t, model.input_vector(u)):
        return _solve(model, x, u, y, fix_states, free_inputs, t, tol)


def _solve(model, x, u, y, fix_states, free_inputs, t, tol) -> Trim:
    from scipy.optimize import least_squares

    x0, u0 = model.state_vector(x), model.input_vector(u)
    fixed = _indices(fix_states, model.state_names, "fixed state", "a state")
    free_x = [i for i in range(model.n_states) if i not in fixed]
    free_u = _indices(free_inputs, model.input_names, "free input", "an exposed input")
    targets = {}
    for name, value in (y or {}).items():
        rows = _indices([name], model.output_names, "output target", "an exposed output")
        v = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
        if v.size != len(rows):
            raise DiagramError(f"trim: output target {name!r} has {v.size} values for size {len(rows)}")
        targets.update(zip(rows, v))
    rows_y = sorted(targets)
    y_target = np.array([targets[i] for i in rows_y])
    if not free_x and not free_u:
        raise DiagramError("trim: nothing to solve for (every state fixed and no free input)")

    def point(z):
        xv, uv = x0.copy(), u0.copy()
        xv[free_x], uv[free_u] = z[:len(free_x)], z[len(free_x):]
        return xv, uv

    def residual(z):
        dx, yv, _, _ = model.evaluate(t, *point(z))
        return np.concatenate([dx, yv[rows_y] - y_target])

    def jacobian(z):
        A, B, C, D, _ = model.jacobian(t, *point(z))
        top = np.hstack([A[:, free_x], B[:, free_u]])
        bottom = np.hstack([C[rows_y][:, free_x], D[rows_y][:, free_u]])
        return np.vstack([top, bottom])

    z0 = np.concatenate([x0[free_x], u0[free_u]])
    sol = least_squares(residual, z0, jac=jacobian, method="trf", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                        max_nfev=200)
    xv, uv = point(sol.x)
    dx, yv, _, _ = model.evaluate(t, xv, uv)
    res = float(np.max(np.abs(residual(sol.x)))) if len(sol.fun) else 0.0
    if not res <= tol:
        worst = int(np.argmax(np.abs(residual(sol.x))))
        where = (f"d/dt {model.state_names[worst]}" if worst < model.n_states
                 else f"output {model.output_names[rows_y[worst - model.n_states]]}")
        raise DiagramError(f"trim found no equilibrium: the largest residual is {res:.3g} (at {where}) > "
                           f"tol = {tol:g}; give another starting point x, free more inputs or fix fewer states")
    return Trim(xv, uv, yv, dx, res, model.state_names, model.input_names, model.output_names)
