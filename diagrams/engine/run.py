"""One run's specification: what the master's integration loops share."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .codegen import END

__all__ = ["RunSpec"]


@dataclass(frozen=True)
class RunSpec:
    """A compiled diagram run from ``t0`` for ``n`` master steps of ``dt``, from state ``x0``, and, if
    ``h_last`` > 0, one shorter last step of ``h_last`` from ``t0 + n dt`` to ``t_end``.

    Steps are numbered ``k = 0 .. k_end - 1``, point ``k`` is at :meth:`time` ``(k)``. Signals are
    logged at every ``every``-th communication point (and ``t_end``) into the ``rows``/``times``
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
    h_last: float = 0.0
    t_end: float | None = None
    keep: Any = None  # the indices of the signals kept in the result (None: all), for loops that log only those

    @property
    def rk4(self) -> bool:
        return self.solver == "rk4"

    @property
    def k_end(self) -> int:
        """The index of the last point: ``n``, or ``n + 1`` after a shortened last step."""
        return self.n + 1 if self.h_last else self.n

    def time(self, k: int) -> float:
        """``t0 + k dt``; ``t_end`` itself for the point after a shortened last step."""
        return self.t_end if self.h_last and k == self.n + 1 else self.t0 + k * self.dt

    def logged(self, k: int) -> bool:
        """Is point ``k`` logged? Every ``every``-th, and ``t_end`` after a shortened last step."""
        return k % self.every == 0 or (bool(self.h_last) and k == self.n + 1)

    def hit_steps(self) -> list[int]:
        """The steps ``0``, ``n``, the end and every sample hit in between, sorted (a SciPy solver's segments)."""
        return sorted({0, self.n, self.k_end} | {k for p, o in self.compiled.timing.values()
                                                 for k in range(o, self.n, p)})

    def breaks(self, ta: float, tb: float) -> list[float]:
        """The times strictly inside ``(ta, tb)`` where a block's outputs jump with time alone
        (``Block.time_breaks``), sorted: an adaptive solver's integration ends at each."""
        if not self.compiled.breaking:
            return []
        tol = 1e-12 * max(1.0, abs(tb))
        return sorted({float(t) for blk in self.compiled.breaking for t in blk.time_breaks(ta, tb)
                       if ta + tol < t < tb - tol})

    def log(self, t: float, row) -> None:
        self.rows.append(row)
        self.times.append(t)

    def log_end(self, x) -> None:
        """The signals at ``t0 + n dt``, if a log point: hits at the end show, nothing advances. After a
        shortened last step, those at ``t_end`` (no sample hit there; the co-simulation blocks' outputs)."""
        if self.h_last:
            c = self.compiled
            self.log(self.t_end, c.major(self.t_end, END, x if c.array_mode else list(x), False)[0])
        elif self.n % self.every == 0:
            c, t = self.compiled, self.t0 + self.n * self.dt
            self.log(t, c.major(t, self.n, x if c.array_mode else list(x), False)[0])
