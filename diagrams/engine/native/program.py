"""A compiled diagram's fused blocks as loaded C: the run functions, the buffers they share, and
the fixed-step loop of a wholly fused diagram.

The buffers are numpy arrays whose addresses are passed once: ``X`` (continuous states), ``P``
(parameter values, read from the blocks when a run starts: a sweep changes values, not code),
``S`` (every signal), ``DX`` (derivatives).
"""

from __future__ import annotations

import ctypes

import numpy as np

from .compiler import build_library
from .source import FusedSource

__all__ = ["FusedProgram"]

_D = ctypes.c_double
_PD = ctypes.POINTER(ctypes.c_double)
_L = ctypes.c_long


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
        self._steps.argtypes = [_D, _D, _L, _L, _L, ctypes.c_int, _PD, _PD, _PD, _PD, _PD, _PD, ctypes.POINTER(_L)]
        self._steps.restype = _L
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

    def fixed_steps(self, t0, dt, k_from, k_to, every, rk4, log_t, log_s):
        """Master steps ``k_from .. k_to - 1`` from the state in ``X``; rows logged into the
        arrays from their start; returns ``(rows, failed_at)`` (``failed_at`` = the point whose
        state is non-finite, or -1)."""
        fail = _L(-1)
        X, P, S, _ = self.args
        rows = self._steps(t0, dt, k_from, k_to, every, int(rk4), X, self._xd, P, S, _ptr(log_t), _ptr(log_s),
                           ctypes.byref(fail))
        return int(rows), int(fail.value)

    def one_step(self, t, k, h, t4, rk4) -> bool:
        """One step of ``h`` from point ``k`` at ``t`` (its discrete updates first, the last stage at
        ``t4``); True if the state stays finite."""
        X, P, S, _ = self.args
        return self._step(t, k, h, t4, int(rk4), X, self._xd, P, S) == 0
