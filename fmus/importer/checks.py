"""What :func:`blocks.testing.check_block` checks of an FMU beyond the contract of every block
(:meth:`FmuBlock.own_checks <fmus.importer.block.FmuBlock.own_checks>`), each a claim of the model
description set against what the binary does:

* **derivative links** (``derivative=``): model exchange, at random points, the declared state variables
  read (``GetReal``) equal the state vector the FMU was given, element by element, and the declared
  derivative variables equal ``GetDerivatives``; co-simulation (where the ModelStructure lists
  derivatives), the state's mean slope over one of the FMU's own steps lies between the derivative
  variable's values at its two ends (5 % margin: the mean value theorem);
* **directional derivatives** (where the FMU provides them, model exchange): against central
  differences of its derivatives and outputs, entry by entry;
* **FMU state** (``canGetAndSetFMUstate``): a snapshot restored gives back the same values: model
  exchange, the states, derivatives and outputs read right after ``SetFMUstate``, with nothing set;
  co-simulation, the same steps from a restored snapshot give the same bits;
* **run alone**: the FMU alone under the master over its default experiment (at most 1000 steps of a
  hundredth of it), inputs at their start values, events handled as in a diagram: an FMU whose events do
  not settle or whose calls fail shows here.

The declared dependencies of the outputs are the contract's feedthrough check, on inputs drawn within
the variables' min/max (:meth:`FmuBlock.input_ranges`); where no output declares one, the **hidden
dependencies** check probes them all the same (the inputs set, an output must not move). Each problem
names the variables.
"""

from __future__ import annotations

import math
from ctypes import c_double, c_uint

import numpy as np

from blocks.differences import difference_jacobians

from .jacobians import asks_directional
from .variables import _INT_RANGE, number

__all__ = ["fmu_checks", "input_ranges"]

_REAL = ("Real", "Float64", "Float32")


def input_ranges(blk) -> dict:
    """``{port: (low, high)}``: per element, [-1, 1] within the variable's min/max and its type's range
    (inside them where they leave no room there), [0, 1] for a Boolean; ``f(rng)`` for an Enumeration (one
    of its items) and a String or Binary port (a text or bytes of its own)."""
    out = {}
    for name, vs in blk.in_ports:
        if vs[0].type in ("String", "Binary"):  # a text or bytes of its own at each probe
            size = sum(blk.size(v) for v in vs)
            out[name] = (lambda rng, n=size: [f"probe {rng.integers(1 << 30)}" for _ in range(n)]) \
                if vs[0].type == "String" else (lambda rng, n=size: [rng.bytes(4) for _ in range(n)])
            continue
        items = [int(i.value) for i in getattr(vs[0].declaredType, "items", None) or []]
        if vs[0].type == "Enumeration" and items:  # one of its items
            out[name] = lambda rng, items=items, n=sum(blk.size(v) for v in vs): rng.choice(items, n)
            continue
        lo, hi = [], []
        for var in vs:
            a, b = _INT_RANGE.get(var.type, (-math.inf, math.inf))
            a = a if var.min is None else float(var.min)
            b = b if var.max is None else float(var.max)
            if var.type == "Boolean":
                a, b = 0.0, 1.0
            low, high = max(a, -1.0), min(b, 1.0)
            if low > high:  # [-1, 1] outside the range: two units of it from its nearer end
                low, high = (a, min(b, a + 2.0)) if a > 1.0 else (max(a, b - 2.0), b)
            lo += [low] * blk.size(var)
            hi += [high] * blk.size(var)
        out[name] = (np.array(lo), np.array(hi))
    return out


def _starts(blk, variables) -> list:
    """The variables' start values as their port carries them, flat (0, "" or b"" where none is given)."""
    out = []
    for var in variables:
        n, text = blk.size(var), var.start
        if var.type in ("String", "Binary"):
            one = text or "" if var.type == "String" else _hex(text)
            out += [one] * n
        elif text is None:
            out += [0] * n
        else:
            parts = str(text).split() if n > 1 else [text]
            out += [number(x, var.type) for x in parts][:n] + [0] * (n - len(parts))
    return out


def _hex(text) -> bytes:
    try:
        return bytes.fromhex(text or "")
    except ValueError:
        return b""


def fmu_checks(blk) -> list:
    """``[(name, check or the reason it does not apply)]``; a check is ``f(blk, problems, rng, n, t0, draw)``."""
    me = blk.interface == "me"
    links = [d for d in blk.md.derivatives if d.variable.derivative is not None]
    return [
        ("hidden dependencies", _hidden if blk.inputs and not blk.feedthrough else
         "no inputs" if not blk.inputs else "the feedthrough check probes every output against every input"),
        ("derivative links", (_links_me if me else _links_cs) if links else "no derivatives declared"),
        ("directional derivatives", _directional if asks_directional(blk) else
         "the FMU provides none" if not blk.kind.providesDirectionalDerivative else
         "co-simulation: checked in model exchange" if not me else
         "observed variables or Float32 ports: the analyses take differences"),
        ("FMU state", (_state_me if me else _state_cs) if blk.can_roll_back else "canGetAndSetFMUstate is false"),
        ("run alone", "String or Binary inputs (simulate_block feeds numbers)" if any(
            vs[0].type in ("String", "Binary") for _, vs in blk.in_ports) else _alone),
    ]


def _point(blk, rng, t0, draw):
    x = np.asarray(blk.initial_state(), dtype=float)
    return t0 + rng.uniform(0.0, 1.0), x + rng.uniform(-0.5, 0.5, x.size), tuple(f(rng) for f in draw)


def _read(blk, variables) -> list:
    """The values of Real variables, straight from the FMU (``GetReal``/``GetFloat64``)."""
    vrs = [v.valueReference for v in variables]
    n = sum(blk.size(v) for v in variables)
    values = (c_double * max(n, 1))()
    suffix = "Real" if blk.version == "2" else "Float64"
    blk._fmi.call(f"Get{suffix}", *blk._fmi.array_arguments((c_uint * len(vrs))(*vrs), len(vrs), values, n))
    return list(values[:n])


def _close(a, b, rtol=1e-9, atol=1e-12) -> bool:
    return abs(a - b) <= atol + rtol * max(abs(a), abs(b))


def _hidden(blk, problems, rng, n, t0, draw):
    """No output declares a dependency on an input (the master then reads them before it sets the inputs):
    none may move with one, the inputs set all the same. Once initialized: in initialization mode an output
    may depend on an input through a calculated start (the ModelStructure's InitialUnknowns)."""

    def started():
        blk.start(t0)
        if blk.interface == "cs":
            blk.compute_outputs(t0, None, None)  # the end of its initialization
    for _ in range(n):
        started()
        t, x, u = _point(blk, rng, t0, draw)
        x = x if blk.n_states else None
        y0 = [list(y) for y in blk.compute_outputs(t, x, u)]
        for j, (name, _) in enumerate(blk.in_ports):
            v = list(u)
            v[j] = draw[j](rng)
            started()
            y1 = [list(y) for y in blk.compute_outputs(t, x, tuple(v))]
            moved = [p.name for p, a, b in zip(blk.outputs, y0, y1) if a != b]
            if moved:
                problems.append(f"output {moved[0]!r} moves with input {name!r}, on which it declares no dependency "
                                "(ModelStructure/Outputs dependencies): a master reads it before it sets the input")
                return


def _links_me(blk, problems, rng, n, t0, draw):
    derivs = [d.variable for d in blk.md.derivatives]
    states = [v.derivative for v in derivs]
    for _ in range(max(3, n // 4)):
        blk.start(t0)
        t, x, u = _point(blk, rng, t0, draw)
        dx = blk.derivatives(t, x, u)
        seen_x, seen_dx = _read(blk, states), _read(blk, derivs)
        for i, (var, rate) in enumerate(zip(states, derivs)):
            if not _close(seen_x[i], x[i]):
                problems.append(f"state {i} of the state vector is declared to be {var.name!r} (the derivative= of "
                                f"{rate.name!r}), but with the state vector set to {x[i]:.6g} there, {var.name!r} "
                                f"reads {seen_x[i]:.6g}")
                return
            if not _close(seen_dx[i], dx[i]):
                problems.append(f"{rate.name!r} is declared the derivative of state {i} ({var.name!r}), but reads "
                                f"{seen_dx[i]:.6g} where GetDerivatives gives {dx[i]:.6g}")
                return


def _links_cs(blk, problems, rng, n, t0, draw):
    derivs = [d.variable for d in blk.md.derivatives if d.variable.type in _REAL and not d.variable.dimensions]
    states = [v.derivative for v in derivs]
    h = blk.sample_time or 1e-2  # its own step: a fixed-step solver inside may not move on a shorter one
    for _ in range(3):
        blk.start(t0)
        u = tuple(f(rng) for f in draw)
        blk.compute_outputs(t0, None, u)
        before, rates = _read(blk, states), _read(blk, derivs)
        blk.do_step(t0, h, u)
        after, rates_after = _read(blk, states), _read(blk, derivs)
        for var, rate, a, b, r0, r1 in zip(states, derivs, before, after, rates, rates_after):
            slope, tol = (b - a) / h, 0.05 * (abs(r0) + abs(r1)) + 1e-9 * (1.0 + abs(a))
            if not min(r0, r1) - tol <= slope <= max(r0, r1) + tol:  # the mean value theorem, with a margin
                problems.append(f"{rate.name!r} is declared the derivative of {var.name!r} (derivative=), but reads "
                                f"{r0:.6g} to {r1:.6g} where {var.name!r} moves at {slope:.6g} over a step of {h:g} s")
                return


def _directional(blk, problems, rng, n, t0, draw):
    names = _jacobian_names(blk)
    for _ in range(3):
        blk.start(t0)
        t, x, u = _point(blk, rng, t0, draw)
        given = blk.jacobians(t, x, u)
        differenced = difference_jacobians(blk, t, x, u)
        for block_name, got, want in zip(("d der/d x", "d der/d u", "d y/d x", "d y/d u"), given[:4], differenced):
            if block_name == "d y/d u" and not blk.feedthrough:
                continue  # outputs without feedthrough are not differenced in u: the hidden dependencies check
            bad = np.abs(got - want) > 1e-5 * (1.0 + np.abs(want))
            if bad.any():
                i, j = map(int, np.argwhere(bad)[0])
                rows, cols = names[block_name]
                problems.append(f"the directional derivative d {rows[i]} / d {cols[j]} is {got[i, j]:.6g}, central "
                                f"differences give {want[i, j]:.6g} (t = {t:g})")
                return


def _jacobian_names(blk) -> dict:
    def scalars(ports):
        return [f"{name}[{k}]" if len(vs) > 1 or blk.size(vs[0]) > 1 else name
                for name, vs in ports for k in range(sum(blk.size(v) for v in vs))]
    rates = [d.variable.name for d in blk.md.derivatives]
    states = [d.variable.derivative.name for d in blk.md.derivatives]
    ins, outs = scalars(blk.in_ports), scalars(blk.out_ports)
    return {"d der/d x": (rates, states), "d der/d u": (rates, ins), "d y/d x": (outs, states),
            "d y/d u": (outs, ins)}


def _state_me(blk, problems, rng, n, t0, draw):
    for _ in range(3):
        blk.start(t0)
        t, x, u = _point(blk, rng, t0, draw)
        want = (list(map(float, x)), list(blk.derivatives(t, x, u)), [list(y) for y in blk.compute_outputs(t, x, u)])
        snapshot = blk._fmi.get_fmu_state()
        try:
            t2, x2, u2 = _point(blk, rng, t0, draw)
            blk.derivatives(t2, x2 + 1.0, u2)  # elsewhere
            blk._fmi.set_fmu_state(snapshot)
            blk._forget_point()  # read straight from the FMU: nothing set again
            got = (blk._get_states(), _derivatives(blk), [list(y) for y in blk._get_outputs()])
        finally:
            blk._fmi.free_fmu_state(snapshot)
        for what, a, b in zip(("the states", "the derivatives", "the outputs"), want, got):
            if a != b:
                problems.append(f"SetFMUstate does not restore {what}: {a} when the snapshot was taken, {b} after "
                                "it was set back")
                return


def _derivatives(blk):
    blk._check(blk._f_dx(blk.c, blk._dx, blk.n_states), "GetDerivatives")
    return list(blk._dx[:blk.n_states])


def _state_cs(blk, problems, rng, n, t0, draw):
    dt = blk.sample_time or 1e-2
    blk.start(t0)
    us = [tuple(f(rng) for f in draw) for _ in range(5)]
    blk.compute_outputs(t0, None, us[0])
    snapshot = blk.get_state()
    try:
        runs = []
        for run in range(2):
            if run:
                blk.set_state(snapshot)
            bits = []
            for k, u in enumerate(us):
                blk.do_step(t0 + k * dt, dt, u)
                bits.append([list(y) for y in blk.compute_outputs(t0 + (k + 1) * dt, None, None)])
            runs.append(bits)
    finally:
        blk.free_state(snapshot)
    if runs[0] != runs[1]:
        k = next(i for i, (a, b) in enumerate(zip(*runs)) if a != b)
        problems.append(f"SetFMUstate does not restore the FMU: the same {len(us)} steps from the restored "
                        f"snapshot give other outputs (first at step {k + 1}: {runs[0][k]} then {runs[1][k]})")


def _alone(blk, problems, rng, n, t0, draw):
    from diagrams.errors import SimulationError
    from diagrams.testing import simulate_block

    ex = blk.md.defaultExperiment
    t_start = float(ex.startTime) if ex is not None and ex.startTime is not None else t0
    t_end = float(ex.stopTime) if ex is not None and ex.stopTime is not None else t_start + 1.0
    dt = blk.sample_time or (t_end - t_start) / 100.0
    t_end = min(t_end, t_start + 1000 * dt)
    starts = {name: _starts(blk, vs) for name, vs in blk.in_ports}
    try:
        r = simulate_block(blk, starts, t_end, dt, t0=t_start)
    except SimulationError as exc:
        problems.append(f"alone from its start values over [{t_start:g}, {t_end:g}] s: {exc}")
        return
    bad = next((name for name in r.names if not np.all(np.isfinite(np.asarray(r[name], dtype=float)))), None)
    if bad is not None:
        problems.append(f"alone from its start values over [{t_start:g}, {t_end:g}] s: {bad} is not finite")
