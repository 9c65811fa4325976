"""The fixed-step loop of a wholly fused diagram, run in C (:func:`native_fixed_step`).

The same arithmetic as the Python loop (:func:`diagrams.engine.master._fixed_step`): the time of
point k is ``t0 + k dt``, RK4's stages at ``t + dt/2`` and ``t0 + (k + 1) dt``, the same
operation order, IEEE doubles without contraction; logging writes into preallocated arrays.
The loop runs in one call, or in up to 100 chunks where ``progress`` is watched.
"""

from __future__ import annotations

from ..codegen import END

__all__ = ["native_fixed_step"]

CHUNKS = 100


def native_fixed_step(run):
    """Run ``run`` (a :class:`~diagrams.engine.run.RunSpec` of a wholly fused diagram); returns
    None, or ``(t, x)`` at the first non-finite state (the rows before it logged). The signals
    logged (``run.keep``) go straight into their result arrays: one
    :class:`~diagrams.results.Logged` block in ``run.rows``, its times with it (not in ``run.times``)."""
    c = run.compiled
    prog, nx, n, every = c.native, c.n_states, run.n, run.every
    prog.start(run.x0)
    log = prog.log_buffers(len(range(0, n, every)) + 2, run.keep)  # + point n and t_end
    plain = type(run.times) is list  # else it tells progress(t, t_end) as the run advances: about 100 calls
    done, chunk = 0, max(1, n if plain else -(-n // CHUNKS))
    if not plain:
        run.times.reached(run.t0)  # as the Python loop tells it, at its first point
    for k_from in range(0, n, chunk):
        rows, failed = prog.fixed_steps(run.t0, run.dt, k_from, min(n, k_from + chunk), every, run.rk4, log, done)
        done += rows
        if rows and not plain:
            run.times.reached(float(log.time[done - 1]))
        if failed >= 0:
            run.rows.append(log.logged(done))
            return run.time(failed), prog.X[:nx].tolist()
    if run.h_last:
        t = run.time(n)
        if run.logged(n):
            done = _log(run, prog, log, done, t, n)
        t4 = run.t_end if c.array_mode else t + run.h_last  # as the Python loop's last stage
        if not prog.one_step(t, n, run.h_last, t4, run.rk4):
            run.rows.append(log.logged(done))
            return run.t_end, prog.X[:nx].tolist()
        done = _log(run, prog, log, done, run.t_end, END)
    elif n % every == 0:
        done = _log(run, prog, log, done, run.time(n), n)
    run.rows.append(log.logged(done))
    return None


def _log(run, prog, log, row, t, k):
    """The signals at point ``k`` at ``t`` from the state in ``X``, as row ``row`` of ``log``; the next row."""
    prog.evaluate(t, prog.X[:run.compiled.n_states].copy(), k)
    prog.log_point(log, row, t)
    if type(run.times) is not list:
        run.times.reached(t)
    return row + 1
