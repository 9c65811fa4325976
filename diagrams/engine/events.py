"""Integrating a diagram that holds hybrid blocks (model-exchange FMUs), with their events.

A hybrid block reports, besides its derivatives, event indicators ``z(t, x, u)``,
its next time event, and whether it asks for an event after a completed
integrator step; :meth:`handle_event` runs its event iteration and returns its
continuous states afterwards. Here, as the FMI standard prescribes:

* **time events**: a step is cut at the earliest announced event time, and the
  event is handled there;
* **state events**: after each step the indicators are evaluated; where one has
  changed domain (``z > 0`` to ``z <= 0`` or back) the crossing is located by the
  Illinois method (regula falsi) on the step itself (a shortened RK4 step for the
  fixed-step solvers, the dense output for SciPy's), to a time tolerance of
  ``1e-12 max(1, |t|)`` s; the event is handled at the first time past the
  crossing, and integration restarts from there;
* **step events**: ``completed_step`` is called at the end of every accepted
  step; an event is handled where a block asks for one;
* **discrete inputs** (which FMI lets an FMU take only in event mode) are
  sampled at the communication points; where they changed, an event there
  takes them in;
* **the initial event** of a block that waits for its inputs at t0
  (``needs_initial_event``) is handled at t0 with them, after the sampled
  blocks' hits there, before t0 is logged.

The communication grid is kept: a step cut by an event is completed by the
remaining part, so signals are still logged at ``t0 + k dt``. Events that do not
settle (more than ``MAX_EVENTS_PER_STEP`` in one master step: chattering, Zeno
behaviour) end the run with a :class:`SimulationError` naming the blocks.
"""

from __future__ import annotations

import numpy as np

from ..errors import SimulationError
from .firstcheck import check_vector
from .run import RunSpec

__all__ = ["fixed_step_hybrid", "scipy_hybrid", "has_events", "MAX_EVENTS_PER_STEP"]

_NONE = np.zeros(0)

#: More events than this in one master step: the events do not settle, the run ends.
MAX_EVENTS_PER_STEP = 1000


def has_events(c) -> bool:
    """After the blocks started: can any hybrid block of ``c`` have an event?"""
    return any(c.blocks[b].has_events for b in c.hybrid)


class _Hybrid:
    """The hybrid blocks of a compiled diagram and the calls made on them."""

    def __init__(self, c, t0):
        self.c, self.t0 = c, t0
        self.step, self.events = None, 0  # events counted in the current master step
        self.items = [(c.blocks[b], *c.state_slice.get(b, (0, 0))) for b in c.hybrid]
        self.n_events = sum(blk.n_events for blk, _, _ in self.items)
        self.stepped = [j for j, (blk, _, _) in enumerate(self.items) if blk.needs_completed_step]
        self.sampling = [j for j, (blk, _, _) in enumerate(self.items) if blk.discrete_inputs]
        self.initial = {j for j, (blk, _, _) in enumerate(self.items) if blk.needs_initial_event}
        self.fresh = True  # the run's first indicators are checked against the blocks' n_events

    def indicators(self, t, x):
        if not self.n_events:
            return _NONE
        us = self.c.probe(t, x)
        if self.fresh:  # the same values, each block's checked once
            zs = [check_vector(blk, "event_indicators", blk.event_indicators(t, x[a:b], u), blk.n_events,
                               "event indicators (n_events)") for (blk, a, b), u in zip(self.items, us)]
            self.fresh = False
            return np.array([z for zb in zs for z in zb], dtype=float)
        return np.array([z for (blk, a, b), u in zip(self.items, us)
                         for z in blk.event_indicators(t, x[a:b], u)], dtype=float)

    def input_events(self, t, x):
        """Blocks whose discrete inputs, sampled at this communication point, need an event (at the run's
        first point, also those whose initial event waits for their inputs)."""
        which = self.initial
        if which:  # once, at the run's first point
            self.initial = set()
        if not self.sampling:
            return which
        us = self.c.probe(t, x)
        return which | {j for j in self.sampling if self.items[j][0].input_event(us[j])}

    def owners(self, changed):
        """Indices of the blocks owning the indicators flagged in ``changed``."""
        out, i = set(), 0
        for j, (blk, _, _) in enumerate(self.items):
            if np.any(changed[i:i + blk.n_events]):
                out.add(j)
            i += blk.n_events
        return out

    def next_time(self, after):
        times = [blk.next_event_time() for blk, _, _ in self.items]
        times = [t for t in times if t is not None and t > after]
        return min(times) if times else None

    def timed(self, t, tol):
        return {j for j, (blk, _, _) in enumerate(self.items)
                if blk.next_event_time() is not None and abs(blk.next_event_time() - t) <= tol}

    def completed(self, t, x):
        if not self.stepped:
            return set()
        us = self.c.probe(t, x)
        return {j for j in self.stepped for blk, a, b in [self.items[j]] if blk.completed_step(t, x[a:b], us[j])}

    def handle(self, t, x, which):
        """Event mode for the blocks ``which`` at ``(t, x)``; returns the states after it."""
        self._count(t, which)
        x = np.array(x, dtype=float)
        us = self.c.probe(t, x)
        for j in sorted(which):
            blk, a, b = self.items[j]
            xe = blk.handle_event(t, x[a:b], us[j])
            x[a:b] = check_vector(blk, "handle_event", xe, b - a, "continuous states") if b > a else xe
        return x


    def _count(self, t, which):
        """One more event in the master step of ``t``; too many: the events do not settle."""
        dt = self.c.dt
        k = int((t - self.t0) // dt)
        if k != self.step:
            self.step, self.events = k, 0
        self.events += 1
        if self.events > MAX_EVENTS_PER_STEP:
            names = ", ".join(self.items[j][0].describe() for j in sorted(which))
            ta = self.t0 + k * dt
            raise SimulationError(
                f"events do not settle: more than {MAX_EVENTS_PER_STEP} events in the master step from "
                f"t = {ta:g} s to {ta + dt:g} s, the last at t = {t:.12g} s, of {names} (chattering or Zeno "
                "behaviour: give its switching a hysteresis, or a state that ends it)", None, t)


def _tol(t):
    return 1e-12 * max(1.0, abs(t))


def _locate(z_of, z_a, z_b, t_a, t_b):
    """First time in ``(t_a, t_b]`` where an indicator leaves the domain it had at ``t_a``.

    ``z_of(t)`` gives all indicators; Illinois on the indicator whose crossing comes first.
    Returns ``(t_hi, z_hi)`` with the domain changed at ``t_hi``.
    """
    dom = z_a > 0
    lo, hi, z_lo, z_hi = t_a, t_b, z_a, z_b
    side = 0
    for _ in range(200):
        if hi - lo <= _tol(hi):
            break
        changed = (z_hi > 0) != dom
        idx = np.flatnonzero(changed)
        # the changed indicator with the earliest linear estimate of its crossing
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = z_lo[idx] / (z_lo[idx] - z_hi[idx])
        frac = np.where(np.isfinite(frac), np.clip(frac, 0.0, 1.0), 0.5)
        j = int(np.argmin(frac))
        tm = lo + frac[j] * (hi - lo)
        tm = min(max(tm, lo + 0.01 * (hi - lo)), hi - 0.01 * (hi - lo))
        z_m = z_of(tm)
        if np.any((z_m > 0) != dom):
            hi, z_hi = tm, z_m
            if side == 1:  # Illinois: the other end stalls, halve its value
                z_lo = 0.5 * z_lo
            side = 1
        else:
            lo, z_lo = tm, z_m
            if side == -1:
                z_hi = 0.5 * z_hi
            side = -1
    return hi, (z_b if hi == t_b else z_of(hi))


def _rk(stage, t, h, x, k1, rk4, tb=None):
    """One RK4 (or Euler) step of length ``h`` from ``(t, x)``, its last stage at ``tb`` (``t + h``)."""
    if not rk4:
        return x + h * k1
    k2 = np.asarray(stage(t + 0.5 * h, x + 0.5 * h * k1), dtype=float)
    k3 = np.asarray(stage(t + 0.5 * h, x + 0.5 * h * k2), dtype=float)
    k4 = np.asarray(stage(t + h if tb is None else tb, x + h * k3), dtype=float)
    return x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)


def _as_state(c, x):
    return x if c.array_mode else list(x)


def _take_inputs(c, hy, t, x, sig, k1):
    """Discrete inputs sampled at ``t`` that changed are taken in at an event there, again until none
    changes (a block's event may change another's discrete inputs: they are fed its values after it; events
    that never settle end the run, :meth:`_Hybrid.handle`); the signals (and the first RK4 stage) are then
    those after them."""
    while True:
        which = hy.input_events(t, x)
        if not which:
            return sig, k1, x
        x = hy.handle(t, x, which)
        sig, k1 = c.major(t, -1, _as_state(c, x), False)


def fixed_step_hybrid(run: RunSpec):
    """The fixed-step loop of the master, with events; returns None or ``(t, x)`` at a non-finite state."""
    c, t0, dt, every, rk4 = run.compiled, run.t0, run.dt, run.every, run.rk4
    hy = _Hybrid(c, t0)
    stage = c.stage
    x = np.asarray(run.x0, dtype=float)
    for k in range(run.k_end):
        t, t_next = t0 + k * dt, run.time(k + 1)
        sig, k1 = c.major(t, k, _as_state(c, x), True)
        sig, k1, x = _take_inputs(c, hy, t, x, sig, k1)
        if k % every == 0:
            run.log(t, sig)
        ta, xa, k1 = t, x, np.asarray(k1, dtype=float)
        z_a = hy.indicators(ta, xa)
        while ta < t_next - _tol(t_next):
            te = hy.next_time(ta + _tol(ta))
            end = t_next if te is None or te >= t_next - _tol(t_next) else te
            if ta == t and end == t_next:  # a whole step: the step and the times of the loop without events
                xb = _rk(stage, ta, dt if k < run.n else run.h_last, xa, k1, rk4, t_next)
            else:
                xb = _rk(stage, ta, end - ta, xa, k1, rk4)
            z_b = hy.indicators(end, xb)
            if np.any((z_b > 0) != (z_a > 0)):  # a state event inside the step: locate it, cut there
                def z_of(tm, ta=ta, xa=xa, k1=k1):
                    return hy.indicators(tm, _rk(stage, ta, tm - ta, xa, k1, rk4))
                end, z_b = _locate(z_of, z_a, z_b, ta, end)
                xb = _rk(stage, ta, end - ta, xa, k1, rk4)
                which = hy.owners((z_b > 0) != (z_a > 0))
            else:
                which = hy.timed(end, _tol(end))
            which |= hy.completed(end, xb)  # after every step, also one cut at an event, as the standard's master does
            if which:
                xb = hy.handle(end, xb, which)
                z_b = hy.indicators(end, xb)
            if not np.all(np.isfinite(xb)):
                return end, xb
            ta, xa, z_a = end, xb, z_b
            if ta < t_next - _tol(t_next):
                k1 = np.asarray(stage(ta, _as_state(c, xa)), dtype=float)
        x = xa
    run.log_end(x)
    return None


def scipy_hybrid(run: RunSpec):
    """SciPy's adaptive solvers stepped one step at a time, with events, between sample hits."""
    from scipy import integrate

    c, t0, dt, every, method = run.compiled, run.t0, run.dt, run.every, run.solver
    solver_class = getattr(integrate, method)
    hy = _Hybrid(c, t0)
    fun = lambda t, y: np.asarray(c.stage(t, _as_state(c, y)), dtype=float)  # noqa: E731
    # discrete inputs are sampled at every communication point (as the fixed-step loop does), not only at
    # the sample hits: a segment ends at each point, where a change is taken in at an event
    hits = list(range(run.k_end + 1)) if hy.sampling else run.hit_steps()
    x = np.asarray(run.x0, dtype=float)
    for ka, kb in zip(hits[:-1], hits[1:]):
        ta, tb = run.time(ka), run.time(kb)
        sig, _ = c.major(ta, ka, _as_state(c, x), True)
        sig, _, x = _take_inputs(c, hy, ta, x, sig, None)
        if ka % every == 0:
            run.log(ta, sig)
        logs = [k for k in range(ka + 1, kb) if k % every == 0]
        z = hy.indicators(ta, x)
        t = ta
        while t < tb - _tol(tb):
            te = hy.next_time(t + _tol(t))
            bound = tb if te is None or te >= tb - _tol(tb) else te
            bound = min([bound, *run.breaks(t, bound)[:1]])  # a source's jump: the solver stops there too
            if not c.n_states:
                t_new, x_new, dense = bound, x, (lambda tt, x=x: x)
                solver = None
            else:
                solver = solver_class(fun, t, x, bound, rtol=run.rtol, atol=run.atol)
            while True:
                if solver is not None:
                    msg = solver.step()
                    if solver.status == "failed":
                        raise SimulationError(f"solver {method} failed at t = {solver.t:g} s: {msg}")
                    t_new, x_new, dense = solver.t, solver.y, solver.dense_output()
                z_new = hy.indicators(t_new, x_new)
                crossed = bool(np.any((z_new > 0) != (z > 0)))
                if crossed:
                    t_new, z_new = _locate(lambda tm: hy.indicators(tm, dense(tm)), z, z_new, t, t_new)
                    x_new = dense(t_new)
                due = [t0 + kk * dt for kk in logs if t < t0 + kk * dt <= t_new]
                at_end = due[-1:] if due and due[-1] >= t_new - _tol(t_new) else []
                for tk in due[:len(due) - len(at_end)]:  # before the step is completed
                    run.log(tk, c.major(tk, -1, _as_state(c, dense(tk)), False)[0])
                # the FMU hears of the completed step last: no earlier time is set after it
                which = hy.owners((z_new > 0) != (z > 0)) if crossed else hy.timed(t_new, _tol(t_new))
                which |= hy.completed(t_new, x_new)
                if which:
                    x_new = hy.handle(t_new, x_new, which)
                    z_new = hy.indicators(t_new, x_new)
                for tk in at_end:  # a log point on the step's end shows the values after its event (as RK4's)
                    run.log(tk, c.major(tk, -1, _as_state(c, x_new), False)[0])
                if not np.all(np.isfinite(x_new)):
                    return t_new, x_new
                t, x, z = t_new, np.asarray(x_new, dtype=float), z_new
                if which or solver is None or solver.status == "finished":
                    break
    run.log_end(x)
    return None
