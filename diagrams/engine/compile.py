"""Compile a diagram once: flat index arrays and call order, for the generated code and the master.

The diagram is flattened, validated, laid out (every signal and continuous state
given its index; every sampled block its period and offset in master steps) and
sorted by direct feedthrough into components (Tarjan's strongly connected
components, :mod:`diagrams.engine.nodes`: a block whose outputs depend on different
inputs is split into parts where one evaluation of it would make a false loop, FMI's
per-output dependencies; a component of more than one node, or a node feeding itself,
is an algebraic loop, :mod:`diagrams.engine.loops`). Then :mod:`diagrams.engine.codegen` writes the
step functions (``major``, ``stage``, ``rk4_step``, ``cs_inputs<j>``, ``probe``);
``compiled.source`` holds their text, for reading and debugging.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from blocks.core import Block
from blocks.dtypes import zero

from ..errors import AlgebraicLoopError, AlgebraicLoopWarning, DiagramError
from ..graph import Diagram, flatten
from .codegen import generate
from .limits import check_step
from .nodes import block_of, feedthrough_order
from . import firstcheck
from .loops import LoopSolver
from .cosim import COUPLINGS, EXTRAPOLATIONS, Coupling
from .backend import BACKENDS, choose_backend

__all__ = ["Compiled", "compile_diagram", "ARRAY_MODE_STATES"]


#: The attributes :meth:`Compiled._generate` sets (of a wholly fused diagram: at their first use).
GENERATED = frozenset({"source", "ns", "checks", "major", "stage", "rk4_step", "loop_solvers", "probe"})

#: Above this many continuous states the state is a numpy array; below, a list of floats.
ARRAY_MODE_STATES = 24


@dataclass
class Signal:
    block: str
    port: str
    size: int
    unit: str | None

    @property
    def name(self) -> str:
        return f"{self.block}.{self.port}"


def _steps(value: float, dt: float, what: str, least: int = 0) -> int:
    """``value`` in master steps (at least ``least``), or DiagramError naming ``what``."""
    n = round(value / dt)
    if n < least:
        raise DiagramError(f"{what} = {value:g} s is shorter than the master step dt = {dt:g} s: a sampled block "
                           "is hit at most once a master step")
    if abs(n * dt - value) > 1e-9 * max(abs(value), dt):
        raise DiagramError(f"{what} = {value:g} s is not a multiple of the master step dt = {dt:g} s")
    return n


class Compiled:
    """A diagram flattened, ordered and turned into its step functions."""

    def __init__(self, diagram: Diagram, dt: float, coupling: str = "gauss-seidel", extrapolation: str = "hold",
                 cosim_iterations: int = 1, cosim_tolerance: float = 1e-10, backend: str = "auto"):
        if not isinstance(diagram, Diagram):
            raise DiagramError(f"simulate needs a Diagram, got {type(diagram).__name__}")
        flat = flatten(diagram)
        if not flat.blocks:
            raise DiagramError("the diagram has no blocks")
        self.blocks: dict[str, Block] = flat.blocks
        self.connections = flat.connections
        self.dt = dt
        self.coupling, self.extrapolation = coupling, extrapolation
        self.cosim_iterations, self.cosim_tolerance = cosim_iterations, cosim_tolerance
        self._validate()
        self._layout()
        self._order()
        self.backend, self.native = choose_backend(self, backend)
        # a wholly fused diagram's own loop is C: its Python functions are written at their first use
        self._deferred = self.native is not None and self.native.whole
        if not self._deferred:
            self._generate()

    # -- checks and layout ---------------------------------------------------------
    def _validate(self):
        missing = [f"{b}.{p.name}" for b, blk in self.blocks.items() for p in blk.inputs
                   if (b, p.name) not in self.connections]
        if missing:
            how = " ".join(self._how_to_feed(*m.split(".", 1)) for m in missing)
            raise DiagramError(f"input{'s' if len(missing) > 1 else ''} not connected: {', '.join(missing)}. {how}")
        for b, blk in self.blocks.items():
            if blk.n_states and blk.sample_time is not None:
                raise DiagramError(f"{blk.describe()}: a block has either continuous states or a sample time")

    def _how_to_feed(self, b, port) -> str:
        """An unconnected input: its size, unit and description, and the lines that would feed it."""
        blk = self.blocks[b]
        p = blk.input_port(port)
        value = "0.0" if p.size == 1 else "[" + ", ".join(["0.0"] * p.size) + "]"
        unit = f', unit="{p.unit}"' if p.unit is not None else ""
        where, inner = (f"in subsystem {b.rsplit('/', 1)[0]!r}, ", b.rsplit("/", 1)[1]) if "/" in b else ("", b)
        src = f"{inner}_{port}".replace(".", "_")
        about = f', "{p.description}"' if p.description else ""
        return (f"Input '{b}.{port}' of {blk.describe()} (size {p.size}, "
                f"{'unit ' + repr(p.unit) if p.unit is not None else 'no unit'}{about}): feed it, {where}e.g. "
                f'd.add("{src}", Constant({value}{unit})); d.connect("{src}.y", "{inner}.{port}").')

    def _layout(self):
        self.signals: list[Signal] = []
        self.sig_index: dict[tuple[str, str], int] = {}
        for b, blk in self.blocks.items():
            for p in blk.outputs:
                self.sig_index[(b, p.name)] = len(self.signals)
                self.signals.append(Signal(b, p.name, p.size, p.unit))
        self.state_slice: dict[str, tuple[int, int]] = {}
        n = 0
        for b, blk in self.blocks.items():
            if blk.n_states:
                self.state_slice[b] = (n, n + blk.n_states)
                n += blk.n_states
        self.n_states = n
        self.array_mode = n > ARRAY_MODE_STATES
        # a co-simulation block with no step size of its own steps with the master's dt
        self.period = {b: self.dt if blk.sample_time is None else blk.sample_time
                       for b, blk in self.blocks.items() if blk.sample_time is not None or blk.cosim}
        self.sampled = list(self.period)
        self.timing = {}
        for b in self.sampled:
            blk = self.blocks[b]
            if not self.period[b] > 0:
                raise DiagramError(f"{blk.describe()}: sample time {blk.sample_time!r} must be > 0")
            self.timing[b] = (_steps(self.period[b], self.dt, f"sample time of block {b!r}", least=1),
                              _steps(blk.offset, self.dt, f"offset of block {b!r}"))
        self.cosim_blocks = [b for b in self.sampled if self.blocks[b].cosim]
        self.hybrid = [b for b, blk in self.blocks.items() if blk.hybrid]
        #: blocks whose outputs jump with time alone (Block.time_breaks): where SciPy's solvers stop
        self.breaking = [blk for blk in self.blocks.values() if type(blk).time_breaks is not Block.time_breaks]
        self._result_signals: dict = {}  # keep -> result_signals(keep)
        self.H = [None] * len(self.blocks)  # held outputs of the sampled blocks, by block index
        self.XD = [None] * len(self.blocks)  # discrete states, by block index

    def _order(self):
        """Nodes in feedthrough order (:func:`~diagrams.engine.nodes.feedthrough_order`: a block split
        into parts of its outputs where a false loop needs it); an algebraic loop through a sampled
        block is refused, the others are solved (said once, with what would cut them)."""
        order = feedthrough_order(self.blocks, self.connections)
        self.edges, self.parts, self.components = order.edges, order.parts, order.components
        for comp, loop in self.components:
            bad = [block_of(n) for n in comp if block_of(n) in self.timing]
            if loop and bad:
                raise AlgebraicLoopError(
                    f"algebraic loop through blocks {[str(n) for n in comp]} includes the sampled block(s) "
                    f"{list(dict.fromkeys(bad))}: break the loop with a Delay or a block without direct "
                    "feedthrough", [block_of(n) for n in comp])
        self.order = list(dict.fromkeys(block_of(n) for comp, _ in self.components for n in comp))
        loops = [comp for comp, loop in self.components if loop]
        if loops:
            warnings.warn("; ".join(self._loop_advice(comp) for comp in loops), AlgebraicLoopWarning, stacklevel=4)

    def _loop_advice(self, comp) -> str:
        """What to say of an algebraic loop: its blocks, and those whose declarations would cut it."""
        names = [block_of(b) for b in comp]
        inside, cuts = set(names), []
        for b in dict.fromkeys(names):
            blk = self.blocks[b]
            fed = {p.name for p in blk.inputs if self.connections[(b, p.name)][0] in inside}
            outs = [o.name for o in blk.outputs if fed & set(blk.output_dependencies(o.name))]
            if blk.n_states and outs:
                cuts.append(f"{blk.describe()} has continuous states but declares its output(s) {outs} as "
                            "depending on its inputs")
        advice = ("; ".join(cuts) + ": if such an output depends on the states only, declare it "
                  "Port(..., depends_on=()) to cut the loop") if cuts else (
            "none of its blocks has continuous states whose declaration would cut it: break it with a "
            "Delay or a block without direct feedthrough if it is not meant")
        return (f"algebraic loop through blocks {list(dict.fromkeys(names))}: it is solved by iteration at "
                f"every evaluation (slow); {advice}")

    # -- code generation -------------------------------------------------------------
    def __getattr__(self, name):
        """The generated functions of a wholly fused diagram (:data:`GENERATED`), written at their
        first use and armed for the run in progress (a run of its C loop never needs them)."""
        if name in GENERATED and self.__dict__.get("_deferred"):
            self._deferred = False
            self._generate()
            firstcheck.arm(self.ns, self.checks)
            return getattr(self, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def _generate(self):
        """The step functions (:mod:`diagrams.engine.codegen`), and the coupling they call."""
        self.source, ns = generate(self)
        self.ns = ns
        self.checks = firstcheck.checks(ns, list(self.blocks.values()))
        self.major, self.stage = ns["major"], ns["stage"]
        self.rk4_step = ns.get("rk4_step")
        if self.native is not None and self.native.stage is not None:  # a stage needs no Python: one C call
            self.stage = self.native.stage
            if self.rk4_step is not None:
                self.rk4_step = self.native.rk4_step
        self.loop_solvers = [v for v in ns.values() if isinstance(v, LoopSolver)]
        self.probe = ns.get("probe")
        if self.cosim_blocks:
            ns["COSIM"] = self.cosim = Coupling(self, [ns[f"cs_inputs{j}"] for j in range(len(self.cosim_blocks))])

    # -- run-time helpers --------------------------------------------------------------
    def reset(self, t0: float, t_end: float | None = None):
        """Initial state vector; discrete states and held outputs reset; blocks started; the first
        evaluation of every block checked (:mod:`diagrams.engine.firstcheck`). With ``t_end`` (a
        run whose last master step is shortened to end there) co-simulation steps end there too."""
        for b, blk in self.blocks.items():
            blk.start(t0)
        if self.native is not None:
            self.native.reset()
        if not self._deferred:  # else nothing is generated yet: armed when it is
            firstcheck.arm(self.ns, self.checks)
            for solver in self.loop_solvers:
                solver.fresh = True
        if self.cosim_blocks:
            self.cosim.reset(t_end)
        idx = {b: i for i, b in enumerate(self.blocks)}
        for b in self.sampled:
            blk = self.blocks[b]
            xd0 = blk.initial_state() if blk.n_dstates else None
            if xd0 is not None:
                firstcheck.check_vector(blk, "initial_state", xd0, blk.n_dstates, "discrete states")
            self.XD[idx[b]] = None if xd0 is None else list(map(float, xd0))
            self.H[idx[b]] = tuple([zero(p.dtype)] * p.size for p in blk.outputs)  # held until the first hit
        x = []
        for b, (a, c) in self.state_slice.items():
            x0 = np.asarray(self.blocks[b].initial_state(), dtype=float).ravel()
            if x0.size != c - a:
                raise DiagramError(f"{self.blocks[b].describe()}: initial_state() has {x0.size} values "
                                   f"for {c - a} states")
            x.extend(x0.tolist())
        return np.array(x) if self.array_mode else x

    def result_signals(self, keep=None) -> list:
        """``[(index, Signal)]`` of a result's signals in evaluation order (``keep``: indices; None:
        all; ties in signal order), made once per selection."""
        key = None if keep is None else tuple(keep)
        found = self._result_signals.get(key)
        if found is None:
            order = {b: i for i, b in enumerate(self.order)}
            idx = sorted(range(len(self.signals)) if keep is None else keep,
                         key=lambda i: (order[self.signals[i].block], i))
            found = self._result_signals[key] = [(i, self.signals[i]) for i in idx]
        return found

    def state_owner(self, i: int) -> str:
        for b, (a, c) in self.state_slice.items():
            if a <= i < c:
                return f"{b} (state {i - a})"
        return "?"


def compile_diagram(diagram: Diagram, dt: float, coupling: str = "gauss-seidel", extrapolation: str = "hold",
                    cosim_iterations: int = 1, cosim_tolerance: float = 1e-10, backend: str = "auto") -> Compiled:
    """Flatten, validate, order and generate code for ``diagram`` at master step ``dt``.

    ``coupling``, ``extrapolation`` and ``cosim_iterations`` (tolerance ``cosim_tolerance``) say
    how co-simulation blocks step (:mod:`diagrams.engine.cosim`). ``backend`` (``"python"``,
    ``"c"`` or ``"auto"``) says whether the symbolic blocks are fused into generated C
    (:mod:`diagrams.engine.backend`).
    """
    if backend not in BACKENDS:
        raise DiagramError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    dt = check_step(dt)
    if coupling not in COUPLINGS:
        raise DiagramError(f"unknown coupling {coupling!r}; choose one of {', '.join(COUPLINGS)}")
    if extrapolation not in EXTRAPOLATIONS:
        raise DiagramError(f"unknown extrapolation {extrapolation!r}; choose one of {', '.join(EXTRAPOLATIONS)}")
    if not (isinstance(cosim_iterations, int) and cosim_iterations >= 1):
        raise DiagramError(f"cosim_iterations = {cosim_iterations!r} must be an integer >= 1")
    return Compiled(diagram, float(dt), coupling, extrapolation, cosim_iterations, float(cosim_tolerance), backend)
