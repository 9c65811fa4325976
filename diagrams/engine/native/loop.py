"""The fixed-step loop of a wholly fused diagram, run in C (:func:`native_fixed_step`).

The same arithmetic as the Python loop (:func:`diagrams.engine.master._fixed_step`): the time of
point k is ``t0 + k dt``, RK4's stages at ``t + dt/2`` and ``t0 + (k + 1) dt``, the same
operation order, IEEE doubles without contraction; logging writes into preallocated arrays.
The loop runs in up to 100 chunks so that ``progress`` still moves.
"""

from __future__ import annotations

import numpy as np

from ..codegen import END

__all__ = ["native_fixed_step"]

CHUNKS = 100


def native_fixed_step(run):
    """Run ``run`` (a :class:`~diagrams.engine.run.RunSpec` of a wholly fused diagram); returns
    None, or ``(t, x)`` at the first non-finite state (the rows before it logged)."""
    c = run.compiled
    prog, nx, n, every = c.native, c.n_states, run.n, run.every
    n_sig = prog.source.n_signals
    prog.start(run.x0)
    n_rows = len(range(0, n, every))
    log_t, log_s = np.empty(max(n_rows, 1)), np.empty((max(n_rows, 1), prog.S.size))
    done, chunk = 0, max(1, -(-n // CHUNKS))
    for k_from in range(0, n, chunk):
        rows, failed = prog.fixed_steps(run.t0, run.dt, k_from, min(n, k_from + chunk), every, run.rk4,
                                        log_t[done:], log_s[done:])
        if type(run.times) is list:
            run.times.extend(log_t[done:done + rows].tolist())
        else:  # it tells progress(t, t_end) as it grows
            for t in log_t[done:done + rows].tolist():
                run.times.append(t)
        done += rows
        if failed >= 0:
            run.rows.append(log_s[:done, :n_sig])
            return run.time(failed), prog.X[:nx].tolist()
    run.rows.append(log_s[:done, :n_sig])
    if run.h_last:
        t = run.time(n)
        if run.logged(n):
            _log(run, prog, t, n, n_sig)
        t4 = run.t_end if c.array_mode else t + run.h_last  # as the Python loop's last stage
        if not prog.one_step(t, n, run.h_last, t4, run.rk4):
            return run.t_end, prog.X[:nx].tolist()
        _log(run, prog, run.t_end, END, n_sig)
    elif n % every == 0:
        _log(run, prog, run.time(n), n, n_sig)
    return None


def _log(run, prog, t, k, n_sig):
    """The signals at point ``k`` at ``t`` from the state in ``X``, as one logged row."""
    prog.evaluate(t, prog.X[:run.compiled.n_states].copy(), k)
    run.rows.append(prog.S[:n_sig].reshape(1, -1).copy())
    run.times.append(t)
