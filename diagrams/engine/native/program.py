"""A compiled diagram's fused blocks as loaded C: the run functions, the buffers they share, and
the fixed-step loop of a wholly fused diagram.

The buffers are numpy arrays whose addresses are passed once: ``X`` (continuous states), ``P``
(parameter values, read from the blocks when a run starts: a sweep changes values, not code),
``S`` (every signal), ``DX`` (derivatives); a run and ``derivatives`` take the address of a table of
those four addresses (``args``), the loop functions the addresses themselves.
"""

from __future__ import annotations

import ctypes

import numpy as np

from ...results import Logged
from .compiler import build_library
from .source import FusedSource

__all__ = ["FusedProgram"]

_D = ctypes.c_double
_L = ctypes.c_long
_VP = ctypes.c_void_p
#: A ``double *``, passed as the array's address (an int): a run's ctypes call took 2.3-2.7 us with four
#: ``POINTER(c_double)`` objects as arguments, 1.1 us with four addresses, about 0.4-0.6 us with the one
#: address of a table of them (``call_run<r>``, :mod:`.source`) (the same run, 200 000 calls).
_PD = _VP
_LONGS = np.dtype(f"i{ctypes.sizeof(_L)}")  # a C long array


def _ptr(a: np.ndarray) -> int:
    """The address of ``a``'s data (the program keeps ``a`` alive)."""
    return a.ctypes.data


class _Functions:
    """The functions of one loaded library with their C prototypes, set once per library (a
    diagram of the same structure compiled again reuses them)."""

    def __init__(self, lib, n_runs: int):
        self.lib, self.runs = lib, []
        for i in range(n_runs):
            fn = getattr(lib, f"call_run{i}")
            fn.argtypes, fn.restype = [_D, _VP], None
            self.runs.append(fn)
        self.derivatives = lib.call_derivatives
        self.derivatives.argtypes, self.derivatives.restype = [_D, _VP], None
        self.eval = lib.fused_eval
        self.eval.argtypes, self.eval.restype = [_D, _PD, _PD, _PD, _PD, _PD, _L, ctypes.c_int], None
        self.steps = lib.fused_steps
        self.steps.argtypes = [_D, _D, _L, _L, _L, ctypes.c_int, _PD, _PD, _PD, _PD, _VP, _L, _L, _VP, _VP, _VP,
                               ctypes.POINTER(_L)]
        self.steps.restype = _L
        self.log = lib.fused_log
        self.log.argtypes, self.log.restype = [_L, _PD, _L, _VP, _VP, _VP], None
        self.step = lib.fused_step
        self.step.argtypes = [_D, _L, _D, _D, ctypes.c_int, _PD, _PD, _PD, _PD]
        self.step.restype = ctypes.c_int
        self.rk4_step = getattr(lib, "call_rk4_step", None)  # where a stage needs no Python
        self.stage = getattr(lib, "call_stage", None)
        if self.rk4_step is not None:
            self.rk4_step.argtypes, self.rk4_step.restype = [_D, _D, _L, _VP], None
            self.stage.argtypes, self.stage.restype = [_D, _VP], None


_FUNCTIONS: dict = {}  # id(library) -> its _Functions (the libraries stay loaded: compiler._LOADED)


def _functions(lib, n_runs: int) -> _Functions:
    found = _FUNCTIONS.get(id(lib))
    if found is None or found.lib is not lib:
        found = _FUNCTIONS[id(lib)] = _Functions(lib, n_runs)
    return found


class FusedProgram:
    """The C of ``compiled``'s fused blocks (``forms``: name -> SymbolicBlock; ``source``: their
    :class:`~.source.FusedSource`, in its clustered order), built or cached."""

    def __init__(self, compiled, forms: dict, source: FusedSource):
        self.lib, self.build_seconds, self.built = build_library(source.text)
        compiled.components = source.components  # only once the library is there (a failed build keeps the order)
        self.source = source
        self.forms = forms
        n_x = max(compiled.n_states, 1)
        self._x_k1 = np.zeros(2 * n_x)  # X, then RK4's first stage K1 (for ``rk4_step``): one write for both
        self.X, self.K1, self.DX = self._x_k1[:n_x], self._x_k1[n_x:], np.zeros(n_x)
        self.XD = np.zeros(max(source.n_dstates, 1))
        self.S = np.zeros(max(self.source.n_signals, 1))
        self.P = np.array(self.source.params or [0.0], dtype=float)
        self.addresses = (_ptr(self.X), _ptr(self.P), _ptr(self.S), _ptr(self.DX))
        self._table = (_VP * 5)(*self.addresses, _ptr(self.K1))
        self.args = (ctypes.addressof(self._table),)  # a run's and ``derivatives``' arguments after t
        fns = _functions(self.lib, len(source.runs))
        self.run_functions = fns.runs
        self.derivatives = fns.derivatives
        self._eval, self._steps, self._log, self._step = fns.eval, fns.steps, fns.log, fns.step
        self._xd = _ptr(self.XD)
        self._rk4 = fns.rk4_step if source.stage_nodes is not None else None
        self._stage = fns.stage if source.stage_nodes is not None else None
        self._array_mode = compiled.array_mode
        self._compiled = compiled
        self._layouts: dict = {}  # keep -> the log layout (log_layout)
        index = {b: i for i, b in enumerate(compiled.blocks)}
        self._discrete = [(a, a + forms[b].n_dstates, index[b]) for b, a in source.discrete_offset.items()]

    @property
    def whole(self) -> bool:
        """Is every block fused (the stepping loop can run in C)?"""
        return self.source.whole

    @property
    def fused(self) -> list[str]:
        return list(self.forms)

    @property
    def rk4_step(self):
        """``rk4_step(t0, dt, k, x, k1)`` of :mod:`diagrams.engine.codegen` with the three stages in one
        C call (the same bits), where a stage needs no Python (``source.stage_nodes``); else None."""
        return None if self._rk4 is None else self._rk4_step

    @property
    def stage(self):
        """``stage(t, x) -> dx`` of :mod:`diagrams.engine.codegen` in one C call (the same bits), where a
        stage needs no Python (``source.stage_nodes``); else None."""
        return None if self._stage is None else self._stage_call

    def _stage_call(self, t, x):
        self.X[:] = x
        self._stage(t, self.args[0])
        return self.DX.copy() if self._array_mode else self.DX.tolist()

    def _rk4_step(self, t0, dt, k, x, k1):
        self._x_k1[:] = [*x, *k1]  # (the n_states floats of each)
        self._rk4(t0, dt, k, self.args[0])
        return self.X.tolist()

    def reset(self) -> None:
        """A run's start: the parameters into ``P``; ``S`` zero (the sampled blocks' held outputs, as the
        master's, until their first hit: a stage in C reads them there)."""
        self.load_parameters()
        self.S[:] = 0.0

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
        held = self._compiled.XD
        for a, e, i in self._discrete:
            self.XD[a:e] = held[i]

    def evaluate(self, t: float, x, k: int = -1) -> None:
        """Every signal at ``(t, x)`` into ``S`` (the derivatives into ``DX``), the sampled blocks
        recomputed if ``k`` is one of their hits."""
        self.X[:len(x)] = x
        X, P, S, DX = self.addresses
        self._eval(t, X, self._xd, P, S, DX, k, 1)

    def log_buffers(self, n_rows: int, keep=None) -> "LogBuffers":
        """Room for ``n_rows`` logged points of the signals ``keep`` (indices; None: all)."""
        return LogBuffers(self, n_rows, keep)

    def log_layout(self, keep=None):
        """``(kept, sizes, (offsets address, sizes address))`` of the signals ``keep`` (indices; None:
        all) for :class:`LogBuffers`: their indices in order, sizes, and the C long arrays of their
        offsets into ``S`` and sizes (made once per selection)."""
        key = None if keep is None else tuple(sorted(set(keep)))
        layout = self._layouts.get(key)
        if layout is None:
            signals, offset = self._compiled.signals, self.source.sig_offset
            kept = list(range(len(signals))) if key is None else list(key)
            sizes = [signals[i].size for i in kept]
            off = np.array([offset[(signals[i].block, signals[i].port)] for i in kept] or [0], dtype=_LONGS)
            size = np.array(sizes or [0], dtype=_LONGS)
            layout = self._layouts[key] = (kept, sizes, (off.ctypes.data, size.ctypes.data), (off, size))
        return layout[:3]  # (the last entry keeps the arrays at those addresses alive)

    def fixed_steps(self, t0, dt, k_from, k_to, every, rk4, log: "LogBuffers", row0: int):
        """Master steps ``k_from .. k_to - 1`` from the state in ``X``; points logged into ``log``
        from row ``row0`` on; returns ``(rows, failed_at)`` (``failed_at`` = the point whose state is
        non-finite, or -1)."""
        fail = _L(-1)
        X, P, S, _ = self.addresses
        rows = self._steps(t0, dt, k_from, k_to, every, int(rk4), X, self._xd, P, S, log.time_address, row0,
                           *log.args, ctypes.byref(fail))
        return int(rows), int(fail.value)

    def log_point(self, log: "LogBuffers", row: int, t: float) -> None:
        """The signals in ``S`` as row ``row`` of ``log``, at ``t``."""
        log.time[row] = t
        self._log(row, self.addresses[2], *log.args)

    def one_step(self, t, k, h, t4, rk4) -> bool:
        """One step of ``h`` from point ``k`` at ``t`` (its discrete updates first, the last stage at
        ``t4``); True if the state stays finite."""
        X, P, S, _ = self.addresses
        return self._step(t, k, h, t4, int(rk4), X, self._xd, P, S) == 0


class LogBuffers:
    """The C loop's log: a time array and one C-ordered ``(n_rows, size)`` array per kept signal,
    written by the C code in place (their addresses, offsets into ``S`` and sizes as arguments).
    They are views of one allocation, which the allocator can hand back from a previous run's freed
    log (an array per signal was mapped afresh at every run: page faults as the C loop wrote it).
    A result keeps the whole block alive as long as one of its signals or its time is kept."""

    def __init__(self, program: FusedProgram, n_rows: int, keep=None):
        kept, sizes, (offsets, size_array) = program.log_layout(keep)
        block = np.empty(n_rows * (1 + sum(sizes)))
        base, start, starts = block.ctypes.data, n_rows, []
        self.time, self.data = block[:n_rows], {}
        for i, size in zip(kept, sizes):
            self.data[i] = block[start:start + n_rows * size].reshape(n_rows, size)
            starts.append(base + block.itemsize * start)
            start += n_rows * size
        self._dst = (_VP * max(len(kept), 1))(*starts)  # each kept signal's first row
        self.time_address = base
        self.args = (len(kept), offsets, size_array, ctypes.addressof(self._dst))

    def logged(self, rows: int):
        """The first ``rows`` points, as a :class:`~diagrams.results.Logged` block."""
        return Logged(self.time[:rows], {i: a[:rows] for i, a in self.data.items()})
