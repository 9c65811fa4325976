"""The master scheduler: one call runs a diagram from ``t0`` to ``t_end``.

Per communication point ``t_k = t0 + k dt`` (never accumulated, so no drift):

1. discrete and co-simulation blocks with a hit at ``k`` compute their outputs,
   which are held (zero-order hold) until their next hit; every continuous
   block's outputs are evaluated in feedthrough order; signals are logged;
2. discrete states are updated and co-simulation blocks step from ``t_k`` by
   their own period, Gauss-Seidel or Jacobi, inputs held or extrapolated
   (:mod:`diagrams.engine.cosim`);
3. the continuous states of all blocks are integrated together, as one ODE,
   over ``[t_k, t_k + dt]``: fixed-step ``"rk4"`` (the default; every stage
   re-evaluates the feedthrough graph, so fourth order holds across blocks) or
   ``"euler"``; or any of SciPy's ``solve_ivp`` methods (``"RK45"``, ``"DOP853"``,
   ``"LSODA"``, ``"Radau"``, ``"BDF"``...), which then integrate from one
   sample hit to the next and are read at the log points from their dense output; the implicit
   ones (Radau, BDF, LSODA) get the exact Jacobian where the blocks are equations
   (:mod:`diagrams.engine.jacobian`).

Hybrid blocks (model-exchange FMUs, or native blocks with events) have their
time, state and step events located and handled inside the steps, the
communication grid kept (:mod:`diagrams.engine.events`).

A non-finite state stops the run: :class:`SimulationError` names the block, the
port and the time, and carries the result up to the last finite point.
"""

from __future__ import annotations

import math
from math import isfinite

import numpy as np

from blocks.core import TerminateSimulation

from ..errors import BlockContractError, DiagramError, RunRequestError, SimulationError
from ..graph import Diagram
from ..results import Result
from .codegen import END
from .compile import Compiled, compile_diagram
from .events import fixed_step_hybrid, has_events, scipy_hybrid
from .jacobian import IMPLICIT, exact_jacobian
from .limits import check_log_size, check_step, check_steps, check_times
from .native.loop import native_fixed_step
from .run import RunSpec

__all__ = ["simulate", "FIXED_STEP", "SCIPY_METHODS"]

FIXED_STEP = ("rk4", "euler")
SCIPY_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def simulate(diagram: Diagram, t_end: float, dt: float, t0: float = 0.0, solver: str = "rk4",
             log_interval: float | None = None, signals=None, rtol: float = 1e-8,
             atol: float = 1e-10, coupling: str = "gauss-seidel", extrapolation: str = "hold",
             cosim_iterations: int = 1, cosim_tolerance: float = 1e-10, progress=None,
             backend: str = "auto") -> Result:
    """Run ``diagram`` from ``t0`` to ``t_end`` with master step ``dt``.

    If ``t_end - t0`` is not a multiple of ``dt`` the run ends with one shorter step to ``t_end``
    (as FMPy and Simulink do): the clock stays ``t0 + k dt``, discrete blocks keep their hits,
    and a co-simulation step that would pass ``t_end`` ends there (the block must declare
    ``can_vary_step``; otherwise the run is refused before it starts).

    ``log_interval`` (a multiple of ``dt``; default ``dt``) sets how often signals
    are recorded; ``signals`` (names ``"block.port"``) limits which are kept.
    ``rtol``/``atol`` apply to the SciPy solvers only. ``coupling``
    (``"gauss-seidel"`` or ``"jacobi"``) and ``extrapolation`` (``"hold"`` or
    ``"linear"``) say how co-simulation blocks step, and ``cosim_iterations`` how often each
    communication step is redone from the blocks' saved states (:mod:`diagrams.engine.cosim`).
    Hybrid blocks (model-exchange FMUs) have their events handled (:mod:`diagrams.engine.events`).
    ``progress(t, t_end)``, if given, is called as the run advances (about 100 times, at logged
    points; it costs nothing when not given).

    ``backend``: ``"python"`` (every block's own Python), ``"c"`` (the blocks written as equations
    fused into generated C, built once and cached; where every block is fused and the solver is
    ``"rk4"`` or ``"euler"`` the whole stepping loop runs in C) or ``"auto"`` (C where a compiler is
    found, else Python with a one-line notice), :mod:`diagrams.engine.backend`. A diagram already
    compiled keeps the backend it was compiled with.
    """
    if solver not in FIXED_STEP + SCIPY_METHODS:
        raise DiagramError(f"unknown solver {solver!r}; choose one of {', '.join(FIXED_STEP + SCIPY_METHODS)}")
    t0, t_end = check_times(t0, t_end, diagram.dt if isinstance(diagram, Compiled) else check_step(dt))
    every = _every(log_interval, diagram.dt if isinstance(diagram, Compiled) else float(dt))
    compiled = diagram if isinstance(diagram, Compiled) else compile_diagram(
        diagram, dt, coupling, extrapolation, cosim_iterations, cosim_tolerance, backend)
    dt = compiled.dt
    n, h_last = _steps(t_end - t0, dt)
    if h_last:
        _check_short_steps(compiled, t0, t_end, n)
    keep = _selection(compiled, signals)
    native = compiled.native is not None and compiled.native.whole and solver in FIXED_STEP and not compiled.hybrid
    check_log_size(compiled, n / every + 2, keep, native)
    check_steps(n, dt)

    rows, times = [], ([] if progress is None else _ProgressTimes(progress, t0, t_end))
    try:
        try:
            x = compiled.reset(t0, t_end if h_last else None)
            if compiled.hybrid and has_events(compiled):
                loop = fixed_step_hybrid if solver in FIXED_STEP else scipy_hybrid
            elif compiled.native is not None and compiled.native.whole and solver in FIXED_STEP:
                loop = native_fixed_step
            else:
                loop = _fixed_step if solver in FIXED_STEP else _scipy
            failure = loop(RunSpec(compiled, x, t0, dt, n, every, solver, rtol, atol, rows, times,
                                   h_last, t_end, keep))
        except SimulationError as exc:
            if exc.result is None:  # raised in a loop (events that do not settle): keep what was computed
                exc.result = Result.from_rows(compiled, times, rows, keep)
            raise
        except (DiagramError, BlockContractError):
            raise
        except TerminateSimulation as stop:  # a block ended the run: a normal end, where it is
            _keep_row(stop, rows, times)
            result = Result.from_rows(compiled, times, rows, keep)
            result.terminated = str(stop)
            return result
        except Exception as exc:  # a block raised: name it, keep what was computed
            _keep_row(exc, rows, times)
            partial = Result.from_rows(compiled, times, rows, keep)
            t_fail = times[-1] if times else t0
            raise SimulationError(f"{_culprit(compiled, exc)} raised {type(exc).__name__}: {exc} "
                                  f"in the step from t = {t_fail:g} s; result kept up to that time",
                                  partial, t_fail) from exc
        if failure is not None:  # record the signals at the failure, to name the first bad one
            t_fail, x_fail = failure
            try:
                rows.append(compiled.major(t_fail, -1, x_fail, False)[0])
                times.append(t_fail)
            except Exception:  # noqa: BLE001 - the state error below still names the block
                pass
    finally:
        for blk in compiled.blocks.values():
            blk.stop()
    result = Result.from_rows(compiled, times, rows, keep)
    bad = result.first_non_finite()
    if failure is not None or bad is not None:
        _raise_non_finite(compiled, result, failure, bad)
    return result


class _ProgressTimes(list):
    """The list of logged times, telling ``progress(t, t_end)`` every hundredth of the run."""

    def __init__(self, progress, t0: float, t_end: float):
        super().__init__()
        self._progress, self._t_end = progress, t_end
        self._every = (t_end - t0) / 100.0
        self._next = t0

    def append(self, t):
        super().append(t)
        self.reached(t)

    def reached(self, t):
        """The run is at ``t`` (a point the C loop logged with its own times)."""
        if t >= self._next or t >= self._t_end:
            self._next = t + self._every
            self._progress(t, self._t_end)


def _every(log_interval, dt) -> int:
    """How many master steps apart the logged points are (``log_interval`` a multiple of ``dt``)."""
    if log_interval is None:
        return 1
    ok = isinstance(log_interval, (int, float)) and not isinstance(log_interval, bool) and math.isfinite(log_interval)
    every = round(log_interval / dt) if ok else 0
    if every < 1 or abs(every * dt - log_interval) > 1e-9 * max(dt, log_interval):
        raise RunRequestError(f"log_interval = {log_interval!r} s must be a positive multiple of dt = {dt:g} s")
    return every


def _steps(span, dt):
    """``(n, h_last)``: ``n`` whole master steps in ``span``, then a shorter last one of ``h_last``
    (0.0 if ``span`` is a multiple of ``dt``), as FMPy and Simulink end a run."""
    n = round(span / dt)
    if abs(n * dt - span) <= 1e-9 * max(span, 1.0):
        return n, 0.0
    n = math.floor(span / dt)
    return n, span - n * dt


def _check_short_steps(c, t0, t_end, n):
    """Every co-simulation block whose last step is shortened to end at ``t_end`` can vary its step."""
    for b in c.cosim_blocks:
        blk, (p, o) = c.blocks[b], c.timing[b]
        if o > n or blk.can_vary_step:
            continue
        t_last = t0 + (o + (n - o) // p * p) * c.dt
        raise DiagramError(
            f"{blk.describe()} cannot vary its communication step (can_vary_step is False), but the run "
            f"ends at t_end = {t_end:g} s, off the grid of dt = {c.dt:g} s: its last step, from t = {t_last:g} s, "
            f"would be shortened from {c.period[b]:g} s to {t_end - t_last:g} s; choose t_end - t0 a "
            f"multiple of its step (t_end = {t_last:g} or {t_last + c.period[b]:g} s)")


def _keep_row(exc, rows, times):
    """The signals of the point a block raised while advancing from (see diagrams.engine.compile)."""
    row = getattr(exc, "diagram_row", None)
    if row is not None and (not times or row[0] > times[-1]):
        times.append(row[0])
        rows.append(row[1])


def _selection(compiled, signals):
    if signals is None:
        return None
    names = {s.name: i for i, s in enumerate(compiled.signals)}
    unknown = [s for s in signals if s not in names]
    if unknown:
        raise DiagramError(f"unknown signal(s) to log: {unknown}; signals: {sorted(names)}")
    return [names[s] for s in signals]


def _fixed_step(run: RunSpec):
    """Fixed-step loop; returns None, or (t, x) at the first non-finite state."""
    c, x, t0, dt, n, every, rk4 = run.compiled, run.x0, run.t0, run.dt, run.n, run.every, run.rk4
    major, stage, rk4_step = c.major, c.stage, c.rk4_step
    hh, h6 = 0.5 * dt, dt / 6.0
    arr = c.array_mode
    has_states, log, stamp = bool(c.n_states), run.rows.append, run.times.append
    finite = (lambda v: bool(np.isfinite(v).all())) if arr else (lambda v: all(map(isfinite, v)))
    for k in range(n):
        t = t0 + k * dt
        sig, k1 = major(t, k, x, True)
        if k % every == 0:
            log(sig)
            stamp(t)
        if not has_states:
            continue
        if not rk4:
            x = x + dt * k1 if arr else [a + dt * b for a, b in zip(x, k1)]
        elif arr:
            k2 = stage(t + hh, x + hh * k1)
            k3 = stage(t + hh, x + hh * k2)
            k4 = stage(t0 + (k + 1) * dt, x + dt * k3)
            x = x + h6 * (k1 + 2.0 * (k2 + k3) + k4)
        else:
            x = rk4_step(t0, dt, k, x, k1)
        if not finite(x):
            return t0 + (k + 1) * dt, x
    if run.h_last:
        x = _last_step(run, x)
        if not finite(x):
            return run.t_end, x
    run.log_end(x)
    return None


def _last_step(run: RunSpec, x):
    """The shorter last step, from ``t0 + n dt`` to ``t_end`` (the loop of :func:`_fixed_step`)."""
    c, n, h = run.compiled, run.n, run.h_last
    t = run.time(n)
    sig, k1 = c.major(t, n, x, True)
    if run.logged(n):
        run.log(t, sig)
    if not c.n_states:
        return x
    if not run.rk4:
        return x + h * k1 if c.array_mode else [a + h * b for a, b in zip(x, k1)]
    if c.array_mode:
        k2 = c.stage(t + 0.5 * h, x + 0.5 * h * k1)
        k3 = c.stage(t + 0.5 * h, x + 0.5 * h * k2)
        k4 = c.stage(run.t_end, x + h * k3)
        return x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
    return c.rk4_step(t, h, 0, x, k1)


def _scipy(run: RunSpec):
    """Adaptive SciPy integration between sample hits, read at the log points."""
    from scipy.integrate import solve_ivp

    c, n, every, method = run.compiled, run.n, run.every, run.solver
    x = np.asarray(run.x0, dtype=float)
    hits = run.hit_steps()
    jac = exact_jacobian(c) if method in IMPLICIT and c.n_states else None  # else SciPy differences
    for ka, kb in zip(hits[:-1], hits[1:]):
        ta, tb = run.time(ka), run.time(kb)
        sig, _ = c.major(ta, ka, x, True)
        if ka % every == 0:
            run.log(ta, sig)
        logs = [k for k in range(ka + 1, kb + 1) if run.logged(k)]
        pieces, xb = [], x  # (end, dense output): one per piece between the sources' jumps (time_breaks)
        if c.n_states:
            cuts = run.breaks(ta, tb)
            for a, b in zip([ta, *cuts], [*cuts, tb]):
                sol = solve_ivp(lambda t, y: c.stage(t, y), (a, b), xb, method=method, rtol=run.rtol,
                                atol=run.atol, dense_output=True, **({"jac": jac} if jac is not None else {}))
                if not sol.success:
                    raise SimulationError(f"solver {method} failed between t = {a:g} and {b:g} s: {sol.message}")
                pieces.append((b, sol.sol))
                xb = sol.y[:, -1]
        for k in logs:
            if k == kb and kb != run.k_end:
                continue  # logged by the next segment's major pass
            tk = run.time(k)
            xk = next(dense for end, dense in pieces if tk <= end)(tk) if pieces else x
            kk = (END if run.h_last else n) if k == run.k_end else -1
            run.log(tk, c.major(tk, kk, xk if c.array_mode else list(xk), False)[0])
        if not np.all(np.isfinite(xb)):
            return tb, xb
        x = xb
    return None


def _culprit(c, exc) -> str:
    """The block whose method raised ``exc``, found in the traceback (costs nothing while running)."""
    owners = {id(b): n for n, b in c.blocks.items()}
    tb, found = exc.__traceback__, None
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if obj is not None and id(obj) in owners:
            found = f"block '{owners[id(obj)]}' ({type(obj).__name__})"
        tb = tb.tb_next
    return found or "the diagram"


def _origin(c, result, t):
    """Among the signals first non-finite at ``t``, one whose block's inputs are still finite."""
    i = int(np.searchsorted(result.time, t))
    bad = [n for n, v in result.signals.items() if not np.isfinite(v[i]).all()]
    src_bad = set(bad)
    for name in bad:
        block = name.split(".", 1)[0]
        feeds = [f"{sb}.{sp}" for (db, _), (sb, sp) in c.connections.items() if db == block]
        if not any(f in src_bad for f in feeds):
            return name
    return bad[0]


def _raise_non_finite(c, result, failure, bad):
    if bad is not None:
        name, t = bad
        name = _origin(c, result, t)
        keep = result.time < t
        partial = result.slice(keep)
        raise SimulationError(f"non-finite value in signal '{name}' at t = {t:g} s "
                              f"(block '{name.split('.', 1)[0]}', port '{name.split('.', 1)[1]}'); "
                              f"result kept up to t = {partial.time[-1] if len(partial.time) else t:g} s",
                              partial, t)
    t, x = failure
    i = next(i for i, v in enumerate(x) if not math.isfinite(v))
    raise SimulationError(f"non-finite continuous state of block {c.state_owner(i)} at t = {t:g} s; "
                          f"result kept up to t = {result.time[-1]:g} s", result, t)
