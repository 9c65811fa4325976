"""Running a drawn diagram, and the comparisons the random-diagram properties make.

A run of a drawn diagram either ends, or stops at a non-finite value because the drawn dynamics grow
without bound (a legal diagram can: an integrator in a positive feedback, a product of states), or stops
where its events never settle (a relay in a loop that has no consistent value): such a stop is an
:class:`Outcome` with its message and the result up to it. Any other error is the master's
(or a block's) and propagates: the property fails with it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from hypothesis import reject

from diagrams import AlgebraicLoopWarning, SimulationError, simulate
from diagrams.results import Result

__all__ = ["Outcome", "run", "assert_same_bits", "settle", "event_times"]


@dataclass
class Outcome:
    """A run's result and the diagram it ran (its blocks keep what they saw: a relay's switchings);
    ``stop``: the message of a stop at a non-finite value (then ``result`` is partial)."""

    result: Result
    diagram: object
    stop: str | None = None


def _no_solution(exc: SimulationError) -> bool:
    """A stop of the dynamics, not of the master: a non-finite value, or events that never settle (a relay
    fed by its own output with no consistent value: ``Relay(-0.019, -0.355, -0.897, 0.472)`` switched on
    by its off value and off by its on value, a run of 1000 events at t0 on every solver and backend)."""
    text = str(exc)
    return text.startswith(("non-finite", "events do not settle")) and exc.result is not None


def run(spec, t_end: float, dt: float, **options) -> Outcome:
    """``spec`` built afresh and simulated (``options`` go to :func:`diagrams.simulate`)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AlgebraicLoopWarning)  # the drawn loops are meant
        diagram = spec.build()
        try:
            return Outcome(simulate(diagram, t_end, dt, **options), diagram)
        except SimulationError as exc:
            if _no_solution(exc):
                return Outcome(exc.result, diagram, str(exc))
            raise


def assert_same_bits(a: Result, b: Result, what: str = "") -> None:
    """The same times, the same signals in the same order, every value the same bits."""
    assert np.array_equal(a.time, b.time), f"{what}: times differ"
    assert a.names == b.names, f"{what}: signals {a.names} != {b.names}"
    for name in a.names:
        x, y = a[name], b[name]
        if not np.array_equal(x, y):
            bad = np.argwhere(x != y)[0]
            raise AssertionError(f"{what}: {name} differs first at t = {a.time[bad[0]]!r}: {x[tuple(bad)]!r} != "
                                 f"{y[tuple(bad)]!r} (max |diff| {np.nanmax(np.abs(x - y)):.3g})")


def settle(*outcomes: Outcome) -> list[Result]:
    """The results, once every outcome ran to its end; a draw whose dynamics diverged or chatter without
    end is rejected (it shows nothing of the master), once the properties compared what they could."""
    if any(o.stop for o in outcomes):
        reject()
    return [o.result for o in outcomes]


def event_times(diagram) -> list[float]:
    """The times of the events the diagram's hybrid blocks handled in its last run (a Relay's switchings,
    the drawn hybrid blocks' ``events``)."""
    from diagrams.graph import flatten

    times = []
    for blk in flatten(diagram).blocks.values():
        times += [t for t, _ in getattr(blk, "switches", ())] + list(getattr(blk, "events", ()))
    return times
