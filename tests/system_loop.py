"""A reference run of a :class:`~blocks.symbolic.SymbolicSystem`, written for the tests: classical RK4
at a fixed step with the master's semantics at the hits (the held values refreshed from the values
just before the hit, the point logged, the discrete states updated), the equations lambdified."""

from __future__ import annotations

import numpy as np
import sympy as sp


def run_system(system, t_end: float, dt: float, inputs=None, params=None):
    """(times, outputs (n, ny), states (n, nx)) of ``system`` from 0 to ``t_end``; ``inputs(t)`` gives the
    flat input vector (zeros if None); ``params`` overrides parameter defaults by name."""
    t = system.time if system.time is not None else sp.Dummy("t")
    args = (t, list(system.state_symbols), list(system.discrete_symbols), list(system.held_symbols),
            list(system.input_symbols), list(system.parameter_symbols))

    def fn(exprs):
        return sp.lambdify(args, list(exprs) or [sp.S.Zero], modules="math", cse=True)

    f, g = fn(system.derivative_expressions), fn(system.output_expressions)
    upd, held = fn(system.update_expressions), fn(system.held_expressions)
    p = [float((params or {}).get(q.name, q.default)) for q in system.parameters]
    x = np.array([s.start for s in system.states], float)
    xd = [s.start for s in system.discrete_states]
    h = [s.start for s in system.held]
    u_of = inputs or (lambda _t: [0.0] * system.n_inputs)
    n = int(round(t_end / dt))
    period = int(round(system.sample_time / dt)) if system.has_clock else 0
    first = int(round(system.offset / dt)) if system.has_clock else 0
    times, ys, xs = [], [], []

    def deriv(tt, xx):
        return np.array(f(tt, list(xx), xd, h, list(u_of(tt)), p)[:system.n_states], float)

    for k in range(n + 1):
        tk = k * dt
        u = list(u_of(tk))
        hit = period and k >= first and (k - first) % period == 0
        if hit:
            h_new = list(held(tk, list(x), xd, h, u, p))[:len(h)]
            xd = list(upd(tk, list(x), xd, h, u, p))[:len(xd)]
            h = h_new
        times.append(tk)
        ys.append(list(g(tk, list(x), xd, h, u, p))[:system.n_outputs])
        xs.append(x.copy())
        if k == n:
            break
        if system.n_states:
            k1 = deriv(tk, x)
            k2 = deriv(tk + dt / 2, x + dt / 2 * k1)
            k3 = deriv(tk + dt / 2, x + dt / 2 * k2)
            k4 = deriv(tk + dt, x + dt * k3)
            x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(times), np.array(ys, float), np.array(xs, float)
