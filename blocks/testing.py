"""``check_block``: a block's declarations checked against what it does, for users' own pytest.

On random finite inputs (uniform in [-1, 1] unless ``inputs=`` says otherwise) and states
(the initial state plus uniform [-1, 1]) it checks (a) the contract of :mod:`blocks.contract`
(outputs, derivatives, update, event indicators), (b) the declared direct feedthrough against a
numerical probe (an input-free output must not move with an input; a declared dependency must
show at least once), (c) that ``start(t0)`` resets the block (two runs after ``start`` give the
same bits; a co-simulation block advanced by ``do_step``) and (d) that each declared
:class:`~blocks.core.Parameter` refuses NaN. Every problem found is listed in one
:class:`BlockCheckError`; else a :class:`BlockCheckReport` is returned.

A block may add to this: ``input_ranges()`` (``{port: (low, high)}`` or ``{port: f(rng)}``: where its
inputs are drawn, unless ``inputs=`` says otherwise) and ``own_checks()`` (``[(name, check)]``, a
check ``f(block, problems, rng, n, t0, draw)`` that appends what it finds, or, where it does not
apply, the reason as a string); an FMU's are in :mod:`fmus.importer.checks`. A block that computes
nothing before it starts (``needs_start``) is started at ``t0`` for the checks and stopped after.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .contract import checked_outputs, checked_vector
from .core import Block
from .errors import BlockError, ParameterError

__all__ = ["BlockCheckError", "BlockCheckReport", "check_block"]

CHECKS = ("contract", "feedthrough", "reset", "parameters")
_TEXT = ("str", "bytes")  # port types whose values are no numbers


class BlockCheckError(BlockError):
    """:func:`check_block` found problems; ``problems`` lists them (the message too, one a line)."""

    def __init__(self, block: str, problems: list[str]):
        self.block, self.problems = block, list(problems)
        super().__init__(f"{block}: {len(problems)} problem(s) found by check_block:\n"
                         + "\n".join(f"  - {p}" for p in problems))


@dataclass
class BlockCheckReport:
    """What :func:`check_block` ran on ``block`` (``n`` probes) and what it skipped, with the reason."""

    block: str
    n: int
    ran: list[str] = field(default_factory=list)
    skipped: dict[str, str] = field(default_factory=dict)
    unused_dependencies: list[str] = field(default_factory=list)

    def __str__(self):
        skipped = "; ".join(f"{k} skipped: {v}" for k, v in self.skipped.items())
        return f"{self.block}: {', '.join(self.ran) or 'nothing'} passed ({self.n} probes)" + (
            f"; {skipped}" if skipped else "")


def _whole_block_skip(block) -> str | None:
    package = type(block).__module__.split(".")[0]
    if package == "diagrams":
        return "a diagram or master-side block: check its blocks one by one"
    if block.cosim and type(block).compute_outputs is Block.compute_outputs:
        return "a co-simulation block advances itself with do_step(); there is no compute_outputs() to probe"
    return None


def _samplers(block, inputs) -> list[Callable]:
    inputs = dict(inputs or {})
    names = [p.name for p in block.inputs]
    unknown = sorted(set(inputs) - set(names))
    if unknown:
        raise BlockError(f"check_block: {block.describe()} has no input {unknown[0]!r}; inputs: {names}")
    own = getattr(block, "input_ranges", None)
    inputs = {**(own() if callable(own) else {}), **inputs}
    out = []
    for p in block.inputs:
        spec = inputs.get(p.name, (-1.0, 1.0))
        if callable(spec):
            kind = object if p.dtype in _TEXT else float  # a str or bytes port: its values as they are
            out.append(lambda rng, f=spec, p=p, kind=kind: np.asarray(f(rng), dtype=kind).reshape(p.size))
        else:
            lo, hi = spec
            out.append(lambda rng, lo=lo, hi=hi, p=p: rng.uniform(lo, hi, p.size))
    return out


def _run(problems: list, what: str, fn, *args):
    """``fn(*args)``, or None with the exception recorded as a problem."""
    try:
        return fn(*args)
    except Exception as exc:  # a block's own error is a finding, not a crash of the check
        problems.append(f"{what} raised {type(exc).__name__}: {exc}")
        return None


def _outputs(block, t, x, u, method="compute_outputs"):
    if block.outputs_are_states and type(block).compute_outputs is Block.compute_outputs:
        ys = checked_outputs(block, (x,), "initial_state")  # the master reads the states as the outputs
        return [np.asarray(ys[0], dtype=float).reshape(block.outputs[0].size)]
    if block.hybrid and block.discrete_inputs and u is not None and block.input_event(u):
        block.handle_event(t, x, u)  # discrete inputs are taken at an event, as the master does
    ys = checked_outputs(block, block.compute_outputs(t, x, u if block.feedthrough else None), method)
    return [np.asarray(y, dtype=object if p.dtype in _TEXT else float).reshape(p.size)
            for p, y in zip(block.outputs, ys)]


def _bits(y: np.ndarray) -> bytes:
    return y.tobytes() if y.dtype != object else repr(y.tolist()).encode()


def _contract(block, rng, draw, state, t0, n, problems):
    for _ in range(n):
        t, x, u = t0 + rng.uniform(0.0, 10.0), state(), tuple(f(rng) for f in draw)
        _run(problems, "start()", block.start, t0)
        ys = _run(problems, "compute_outputs()", _outputs, block, t, x, u)
        if ys is not None:
            bad = [p.name for p, y in zip(block.outputs, ys) if y.dtype != object and not np.all(np.isfinite(y))]
            if bad:
                problems.append(f"compute_outputs() gave non-finite values on output(s) {bad} "
                                f"for finite inputs and states (t = {t:g})")
        if block.n_states:
            _run(problems, "derivatives()", lambda: checked_vector(
                block, "derivatives", block.derivatives(t, x, u), block.n_states, "continuous states"))
        if block.n_dstates:
            _run(problems, "update()", lambda: checked_vector(
                block, "update", block.update(t, x, u), block.n_dstates, "discrete states"))
        if block.hybrid and block.n_events:
            _run(problems, "event_indicators()", lambda: checked_vector(
                block, "event_indicators", block.event_indicators(t, x, u), block.n_events, "event indicators"))
        if problems:
            return


def _feedthrough(block, rng, draw, state, t0, n, problems, unused):
    seen = {(o.name, i.name): False for o in block.outputs for i in block.inputs
            if i.name in block.output_dependencies(o.name)}
    for _ in range(n):
        t, x, u = t0 + rng.uniform(0.0, 10.0), state(), [f(rng) for f in draw]
        block.start(t0)
        y0 = _outputs(block, t, x, tuple(u))
        for j, port in enumerate(block.inputs):
            v = list(u)
            v[j] = draw[j](rng)
            block.start(t0)  # outputs from the same internal memory
            y1 = _outputs(block, t, x, tuple(v))
            for o, a, b in zip(block.outputs, y0, y1):
                moved = not np.array_equal(a, b)
                if (o.name, port.name) in seen:
                    seen[o.name, port.name] |= moved
                elif moved:
                    problems.append(f"output {o.name!r} is declared not to depend on input {port.name!r} "
                                    f"(depends_on) but changed when only {port.name!r} changed (t = {t:g})")
                    return
    for (o, i), shown in seen.items():
        if not shown:
            unused.append(f"output {o!r} declares a direct dependency on input {i!r} that never showed "
                            f"over {n} random probes (declare depends_on without it)")


def _sequence(block, rng_inputs, x0, t0, steps):
    """The bits of ``steps`` calls after ``start(t0)``: outputs, and the state they advance."""
    block.start(t0)
    dt = block.sample_time or 1e-2
    x, bits = (None if x0 is None else np.array(x0, dtype=float)), []
    for k, u in enumerate(rng_inputs[:steps]):
        t = t0 + block.offset + k * dt
        bits.extend(_bits(y) for y in _outputs(block, t, x, u))
        if block.cosim:
            block.do_step(t, dt, u)
        elif block.n_dstates:
            x = np.asarray(block.update(t, x, u), dtype=float)
        elif block.n_states:
            x = x + dt * np.asarray(block.derivatives(t, x, u), dtype=float)
        if x is not None:
            bits.append(x.tobytes())
    return bits


def _reset(block, rng, draw, t0, n, problems):
    us = [tuple(f(rng) for f in draw) for _ in range(n)]
    nx = block.n_states or block.n_dstates
    x0 = np.asarray(block.initial_state(), dtype=float) if nx else None
    first = _sequence(block, us, x0, t0, n)
    _sequence(block, us[::-1], x0, t0, n)  # something else in between
    again = _sequence(block, us, x0, t0, n)
    if first != again:
        k = next(i for i, (a, b) in enumerate(zip(first, again)) if a != b) if len(first) == len(again) else 0
        problems.append(f"start({t0:g}) does not reset the block: a second run of the same {n} calls after "
                        f"start() gave other bits (first difference at value {k})")


def _parameters(block, problems):
    for name in block.parameters():
        twin = copy.copy(block)
        try:
            setattr(twin, name, float("nan"))
        except ParameterError:
            continue
        except Exception as exc:
            problems.append(f"parameter {name} = nan raised {type(exc).__name__}, not ParameterError: {exc}")
            continue
        problems.append(f"parameter {name} accepted nan (a declared Parameter must refuse it)")


def check_block(block, *, seed: int = 0, n: int = 20, inputs: dict | None = None, t0: float = 0.0,
                unused_dependencies: str = "error") -> BlockCheckReport:
    """Check ``block`` against its declarations on ``n`` random probes (see the module docstring).

    ``inputs`` maps an input port to ``(low, high)`` bounds or to a callable ``f(rng)`` giving its
    value, for blocks whose domain is restricted. A declared dependency that never shows is a problem
    with ``unused_dependencies="error"``; with ``"report"`` it is listed in the report's
    ``unused_dependencies`` (an over-declaration is safe but may make a loop look algebraic). Raises :class:`BlockCheckError` listing every
    problem found; returns a :class:`BlockCheckReport` of what ran and what was skipped (and why).
    """
    report = BlockCheckReport(block.describe(), n)
    reason = _whole_block_skip(block)
    if reason:
        report.skipped = {c: reason for c in CHECKS}
        return report
    rng = np.random.default_rng(seed)
    draw = _samplers(block, inputs)
    if unused_dependencies not in ("error", "report"):
        raise BlockError(f"check_block: unused_dependencies = {unused_dependencies!r} must be 'error' or 'report'")
    if block.needs_start:  # its initial state is known once it runs (an FMU): started here, stopped after
        block.start(t0)
    try:
        _checks(block, report, rng, draw, n, t0, unused_dependencies)
    finally:
        if block.needs_start:
            block.stop()
    return report


def _checks(block, report, rng, draw, n, t0, unused_dependencies):
    nx = block.n_states or block.n_dstates
    x_init = np.asarray(block.initial_state(), dtype=float) if nx else None

    def state():
        return None if x_init is None else x_init + rng.uniform(-1.0, 1.0, nx)

    problems: list[str] = []
    unused = report.unused_dependencies
    own = getattr(block, "own_checks", None)
    extra = [(name, run if isinstance(run, str) else lambda run=run: run(block, problems, rng, n, t0, draw))
             for name, run in (own() if callable(own) else [])]
    for name, run in (("contract", lambda: _contract(block, rng, draw, state, t0, n, problems)),
                      ("feedthrough", lambda: _feedthrough(block, rng, draw, state, t0, n, problems, unused)),
                      ("reset", lambda: _reset(block, rng, draw, t0, n, problems)),
                      ("parameters", lambda: _parameters(block, problems)), *extra):
        if isinstance(run, str):  # a block's own check that does not apply, and why
            report.skipped[name] = run
            continue
        if name == "feedthrough" and not (block.inputs and block.feedthrough):
            report.skipped[name] = ("no inputs" if not block.inputs else
                                    "no output depends on an input (compute_outputs gets u = None)")
            continue
        if name == "parameters" and not block.parameters():
            report.skipped[name] = "no declared Parameter"
            continue
        if name != "contract" and any(p.startswith("contract: ") for p in problems):
            report.skipped[name] = "the contract check failed"
            continue
        before = len(problems)
        _run(problems, name + " check", run)
        problems[before:] = [f"{name}: {p}" for p in problems[before:]]
        report.ran.append(name)
    if unused_dependencies == "error":
        problems += [f"feedthrough: {p}" for p in unused]
    if problems:
        raise BlockCheckError(block.describe(), problems)
