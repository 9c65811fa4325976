"""A compiled diagram's fused blocks as loaded C: the run functions, the buffers they share, and
the fixed-step loop of a wholly fused diagram.

The buffers are numpy arrays whose addresses are passed once: ``X`` (continuous states), ``P``
(parameter values, read from the blocks when a run starts: a sweep changes values, not code),
``S`` (every signal), ``DX`` (derivatives).
"""

from __future__ import annotations

import ctypes

import numpy as np

from ...results import Logged
from .compiler import build_library
from .source import FusedSource

__all__ = ["FusedProgram"]

_D = ctypes.c_double
_PD = ctypes.POINTER(ctypes.c_double)
_L = ctypes.c_long
_VP = ctypes.c_void_p
_LONGS = np.dtype(f"i{ctypes.sizeof(_L)}")  # a C long array


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(_PD)


class FusedProgram:
    """The C of ``compiled``'s fused blocks (``forms``: name -> SymbolicBlock; ``source``: their
    :class:`~.source.FusedSource`, in its clustered order), built or cached."""

    def __init__(self, compiled, forms: dict, source: FusedSource):
        self.lib, self.build_seconds, self.built = build_library(source.text)
        compiled.components = source.components  # only once the library is there (a failed build keeps the order)
        self.source = source
        self.forms = forms
        n_x = max(compiled.n_states, 1)
        self.X, self.DX = np.zeros(n_x), np.zeros(n_x)
        self.XD = np.zeros(max(source.n_dstates, 1))
        self.S = np.zeros(max(self.source.n_signals, 1))
        self.P = np.array(self.source.params or [0.0], dtype=float)
        self.args = (_ptr(self.X), _ptr(self.P), _ptr(self.S), _ptr(self.DX))
        self.run_functions = []
        for run in self.source.runs:
            fn = getattr(self.lib, f"run{run.index}")
            fn.argtypes, fn.restype = [_D, _PD, _PD, _PD, _PD], None
            self.run_functions.append(fn)
        self.derivatives = self.lib.derivatives
        self.derivatives.argtypes, self.derivatives.restype = [_D, _PD, _PD, _PD, _PD], None
        self._eval = self.lib.fused_eval
        self._eval.argtypes, self._eval.restype = [_D, _PD, _PD, _PD, _PD, _PD, _L, ctypes.c_int], None
        self._steps = self.lib.fused_steps
        self._steps.argtypes = [_D, _D, _L, _L, _L, ctypes.c_int, _PD, _PD, _PD, _PD, _VP, _L, _L, _VP, _VP, _VP,
                                ctypes.POINTER(_L)]
        self._steps.restype = _L
        self._log = self.lib.fused_log
        self._log.argtypes, self._log.restype = [_L, _PD, _L, _VP, _VP, _VP], None
        self._step = self.lib.fused_step
        self._step.argtypes = [_D, _L, _D, _D, ctypes.c_int, _PD, _PD, _PD, _PD]
        self._step.restype = ctypes.c_int
        self._xd = _ptr(self.XD)
        self._compiled = compiled

    @property
    def whole(self) -> bool:
        """Is every block fused (the stepping loop can run in C)?"""
        return self.source.whole

    @property
    def fused(self) -> list[str]:
        return list(self.forms)

    def load_parameters(self) -> None:
        """The blocks' current parameter values into ``P``."""
        if self.source.params:
            self.P[:] = [v for form in self.forms.values() for v in form.params_values]

    # -- the wholly fused loop ---------------------------------------------------------
    def start(self, x0) -> None:
        """A run's start: the states, the discrete states (the master's, already checked), the held
        outputs zero until their first hit, the parameters."""
        self.load_parameters()
        self.X[:len(x0)] = x0
        self.S[:] = 0.0
        c, idx = self._compiled, {b: i for i, b in enumerate(self._compiled.blocks)}
        for b, a in self.source.discrete_offset.items():
            self.XD[a:a + self.forms[b].n_dstates] = c.XD[idx[b]]

    def evaluate(self, t: float, x, k: int = -1) -> None:
        """Every signal at ``(t, x)`` into ``S`` (the derivatives into ``DX``), the sampled blocks
        recomputed if ``k`` is one of their hits."""
        self.X[:len(x)] = x
        X, P, S, DX = self.args
        self._eval(t, X, self._xd, P, S, DX, k, 1)

    def log_buffers(self, n_rows: int, keep=None) -> "LogBuffers":
        """Room for ``n_rows`` logged points of the signals ``keep`` (indices; None: all)."""
        return LogBuffers(self, n_rows, keep)

    def fixed_steps(self, t0, dt, k_from, k_to, every, rk4, log: "LogBuffers", row0: int):
        """Master steps ``k_from .. k_to - 1`` from the state in ``X``; points logged into ``log``
        from row ``row0`` on; returns ``(rows, failed_at)`` (``failed_at`` = the point whose state is
        non-finite, or -1)."""
        fail = _L(-1)
        X, P, S, _ = self.args
        rows = self._steps(t0, dt, k_from, k_to, every, int(rk4), X, self._xd, P, S, log.time_address, row0,
                           *log.args, ctypes.byref(fail))
        return int(rows), int(fail.value)

    def log_point(self, log: "LogBuffers", row: int, t: float) -> None:
        """The signals in ``S`` as row ``row`` of ``log``, at ``t``."""
        log.time[row] = t
        self._log(row, self.args[2], *log.args)

    def one_step(self, t, k, h, t4, rk4) -> bool:
        """One step of ``h`` from point ``k`` at ``t`` (its discrete updates first, the last stage at
        ``t4``); True if the state stays finite."""
        X, P, S, _ = self.args
        return self._step(t, k, h, t4, int(rk4), X, self._xd, P, S) == 0


class LogBuffers:
    """The C loop's log: a time array and one C-ordered ``(n_rows, size)`` array per kept signal,
    written by the C code in place (their addresses, offsets into ``S`` and sizes as arguments)."""

    def __init__(self, program: FusedProgram, n_rows: int, keep=None):
        signals = program._compiled.signals
        offset = program.source.sig_offset
        kept = range(len(signals)) if keep is None else sorted(set(keep))
        self.time = np.empty(n_rows)
        self.data = {i: np.empty((n_rows, signals[i].size)) for i in kept}
        self._off = np.array([offset[(signals[i].block, signals[i].port)] for i in kept] or [0], dtype=_LONGS)
        self._size = np.array([signals[i].size for i in kept] or [0], dtype=_LONGS)
        self._dst = np.array([a.ctypes.data for a in self.data.values()] or [0], dtype=np.uintp)
        self.time_address = self.time.ctypes.data
        self.args = (len(self.data), self._off.ctypes.data, self._size.ctypes.data, self._dst.ctypes.data)

    def logged(self, rows: int):
        """The first ``rows`` points, as a :class:`~diagrams.results.Logged` block."""
        return Logged(self.time[:rows], {i: a[:rows] for i, a in self.data.items()})
