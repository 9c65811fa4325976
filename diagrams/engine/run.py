"""One run's specification: what the master's integration loops share."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["RunSpec"]


@dataclass(frozen=True)
class RunSpec:
    """A compiled diagram run from ``t0`` for ``n`` master steps of ``dt``, from state ``x0``.

    Signals are logged at every ``every``-th communication point into the ``rows``/``times``
    buffers (kept by the master when a run fails). ``solver`` is ``"rk4"``, ``"euler"`` or a
    SciPy method; ``rtol``/``atol`` apply to the SciPy methods only.
    """

    compiled: Any  # a diagrams.engine.compile.Compiled (not imported: compile imports this module's users)
    x0: Any
    t0: float
    dt: float
    n: int
    every: int
    solver: str
    rtol: float
    atol: float
    rows: list
    times: list

    @property
    def rk4(self) -> bool:
        return self.solver == "rk4"

    def hit_steps(self) -> list[int]:
        """The steps ``0``, ``n`` and every sample hit in between, sorted (a SciPy solver's segments)."""
        return sorted({0, self.n} | {k for p, o in self.compiled.timing.values() for k in range(o, self.n, p)})

    def log(self, t: float, row) -> None:
        self.rows.append(row)
        self.times.append(t)

    def log_end(self, x) -> None:
        """The signals at ``t0 + n dt``, if a log point: hits at the end show, nothing advances."""
        if self.n % self.every == 0:
            c, t = self.compiled, self.t0 + self.n * self.dt
            self.log(t, c.major(t, self.n, x if c.array_mode else list(x), False)[0])
