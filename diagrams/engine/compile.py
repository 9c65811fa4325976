"""Compile a diagram once into straight-line Python for the master to call.

The diagram is flattened, validated, and sorted by direct feedthrough into
components (Tarjan's strongly connected components; a component of more than
one block, or a block feeding itself, is an algebraic loop). Then two functions
are generated, with every block method bound as a local and every signal a
local variable, so a solver stage costs one Python call per block and nothing
more:

``major(t, k, x, advance) -> (signals, dxdt)``
    at the communication point ``t = t0 + k dt``: discrete and co-simulation
    blocks with a hit at step ``k`` recompute their outputs (held until their
    next hit), every output is evaluated in order, the continuous derivatives are
    computed, and, if ``advance``, the discrete states are updated and the
    co-simulation blocks stepped.
``stage(t, x) -> dxdt``
    a solver stage: continuous blocks only (discrete outputs are held), pruned to
    what the derivatives need.

With co-simulation blocks, ``cs_inputs<j>(t, x)`` gives block ``j``'s inputs
from the held outputs (for :mod:`diagrams.engine.cosim`'s Gauss-Seidel and
extrapolation); with hybrid blocks, ``probe(t, x)`` gives their inputs at a
point inside a step (for :mod:`diagrams.engine.events`). A block that
``splits_outputs`` has its input-free outputs evaluated in a node of their own
ahead of its inputs (FMI's per-output dependencies).

``compiled.source`` holds the generated text, for reading and debugging.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from blocks.core import Block
from ..errors import AlgebraicLoopError, DiagramError
from ..graph import Diagram, flatten, sccs

__all__ = ["Compiled", "compile_diagram", "ARRAY_MODE_STATES"]

#: Tag of the node that evaluates a block's input-free outputs ahead of the rest: ``(PRE, name)``.
PRE = "pre"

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


def _steps(value: float, dt: float, what: str) -> int:
    n = round(value / dt)
    if abs(n * dt - value) > 1e-9 * max(abs(value), dt):
        raise DiagramError(f"{what} = {value:g} s is not a multiple of the master step dt = {dt:g} s")
    return n


class Compiled:
    """A diagram flattened, ordered and turned into the two step functions."""

    def __init__(self, diagram: Diagram, dt: float, coupling: str = "gauss-seidel", extrapolation: str = "hold",
                 cosim_iterations: int = 1, cosim_tolerance: float = 1e-10):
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
        self._generate()

    # -- checks and layout ---------------------------------------------------------
    def _validate(self):
        missing = [f"{b}.{p.name}" for b, blk in self.blocks.items() for p in blk.inputs
                   if (b, p.name) not in self.connections]
        if missing:
            raise DiagramError(f"input{'s' if len(missing) > 1 else ''} not connected: {', '.join(missing)}")
        for b, blk in self.blocks.items():
            if blk.n_states and blk.sample_time is not None:
                raise DiagramError(f"{blk.describe()}: a block has either continuous states or a sample time")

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
        self.sampled = [b for b, blk in self.blocks.items() if blk.sample_time is not None]
        self.timing = {}
        for b in self.sampled:
            blk = self.blocks[b]
            if not blk.sample_time > 0:
                raise DiagramError(f"{blk.describe()}: sample time {blk.sample_time!r} must be > 0")
            self.timing[b] = (_steps(blk.sample_time, self.dt, f"sample time of block {b!r}"),
                              _steps(blk.offset, self.dt, f"offset of block {b!r}"))

    def _order(self):
        """Components in feedthrough order. A block that ``splits_outputs`` (an FMU) and has outputs
        depending on no input gets a second node for those outputs (``pre``), evaluated without
        its inputs, so a loop closed through them only is no algebraic loop."""
        names = list(self.blocks)
        self.pre = {}
        for b, blk in self.blocks.items():
            free = [o.name for o in blk.outputs if not blk.output_dependencies(o.name)]
            if getattr(blk, "splits_outputs", False) and free and len(free) < len(blk.outputs):
                self.pre[b] = free
        nodes = [n for b in names for n in ((PRE, b), b)[(b not in self.pre):]]
        edges = {n: [] for n in nodes}
        for (db, dp), (sb, sp) in self.connections.items():
            blk = self.blocks[db]
            if any(dp in blk.output_dependencies(o.name) for o in blk.outputs):
                edges[(PRE, sb) if sp in self.pre.get(sb, ()) else sb].append(db)
        comps = sccs(nodes, edges)[::-1]
        self.components = []
        for comp in comps:
            comp = sorted(comp, key=nodes.index)
            loop = len(comp) > 1 or comp[0] in edges[comp[0]]
            if loop:
                bad = [b for b in comp if self.blocks[b].sample_time is not None]
                if bad:
                    raise AlgebraicLoopError(
                        f"algebraic loop through blocks {comp} includes the sampled block(s) {bad}: "
                        "break the loop with a Delay or a block without direct feedthrough", comp)
            self.components.append((comp, loop))
        self.order = [b for comp, _ in self.components for b in comp if b in self.blocks]

    # -- code generation -------------------------------------------------------------
    def _generate(self):
        ns: dict = {"np": np}
        sig = lambda b, p: f"s{self.sig_index[(b, p)]}"  # noqa: E731
        idx = {b: i for i, b in enumerate(self.blocks)}

        def inputs_of(b):
            blk = self.blocks[b]
            parts = [sig(*self.connections[(b, p.name)]) for p in blk.inputs]
            return "(" + "".join(p + ", " for p in parts) + ")"

        def xs(b):
            a, c = self.state_slice[b]
            return "x" if (a, c) == (0, self.n_states) else f"x[{a}:{c}]"

        def outs_of(b):
            blk = self.blocks[b]
            return "".join(sig(b, p.name) + ", " for p in blk.outputs)

        def output_lines(b, in_stage):
            blk, i = self.blocks[b], idx[b]
            ns[f"out{i}"] = blk.compute_outputs
            if not blk.outputs:
                return []
            if blk.sample_time is not None:
                if in_stage:
                    return [f"{outs_of(b)}= H[{i}]"]
                p, o = self.timing[b]
                hit = f"k >= {o} and (k - {o}) % {p} == 0" if (p, o) != (1, 0) else "k >= 0"
                xd = f"XD[{i}]" if blk.n_dstates else "None"
                u = inputs_of(b) if blk.feedthrough else "None"
                return [f"if {hit}:", f"    H[{i}] = out{i}(t, {xd}, {u})",
                        f"{outs_of(b)}= H[{i}]"]
            if blk.n_states and blk.outputs_are_states and len(blk.outputs) == 1:
                return [f"{outs_of(b)}= {xs(b)},"]
            x = xs(b) if blk.n_states else "None"
            u = inputs_of(b) if blk.feedthrough else "None"
            return [f"{outs_of(b)}= out{i}(t, {x}, {u})"]

        def pre_lines(b, in_stage):
            """The outputs of ``b`` that depend on no input, evaluated without its inputs."""
            blk, i = self.blocks[b], idx[b]
            picks = [(sig(b, o), j) for j, p in enumerate(blk.outputs) for o in [p.name] if o in self.pre[b]]
            if blk.sample_time is not None:
                lines = []
                if not in_stage:
                    p, o = self.timing[b]
                    hit = f"k >= {o} and (k - {o}) % {p} == 0" if (p, o) != (1, 0) else "k >= 0"
                    xd = f"XD[{i}]" if blk.n_dstates else "None"
                    lines = [f"if {hit}:", f"    H[{i}] = out{i}(t, {xd}, None)"]
                return lines + [f"{s} = H[{i}][{j}]" for s, j in picks]
            x = xs(b) if blk.n_states else "None"
            return [f"r{i} = out{i}(t, {x}, None)"] + [f"{s} = r{i}[{j}]" for s, j in picks]

        def loop_lines(k, comp):
            ext = sorted({self.connections[(b, p.name)] for b in comp for p in self.blocks[b].inputs
                          if self.connections[(b, p.name)][0] not in comp}, key=lambda s: self.sig_index[s])
            solver = LoopSolver(self, comp, ext)
            ns[f"loop{k}"] = solver
            outs = "".join(sig(b, p.name) + ", " for b in comp for p in self.blocks[b].outputs)
            args = "(" + "".join(sig(*s) + ", " for s in ext) + ")"
            return [f"{outs}= loop{k}(t, x, {args})"]

        def body(in_stage, needed):
            lines = []
            for k, (comp, loop) in enumerate(self.components):
                if needed is not None and not any((b[1] if isinstance(b, tuple) else b) in needed for b in comp):
                    continue
                if loop:
                    lines += loop_lines(k, comp)
                elif isinstance(comp[0], tuple):
                    lines += pre_lines(comp[0][1], in_stage)
                else:
                    lines += output_lines(comp[0], in_stage)
            return lines

        def derivative_lines():
            lines, parts = [], []
            for b in self.state_slice:  # the state vector's order
                blk = self.blocks[b]
                if blk.n_states:
                    i = idx[b]
                    ns[f"der{i}"] = blk.derivatives
                    lines.append(f"d{i} = der{i}(t, {xs(b)}, {inputs_of(b)})")
                    parts.append((b, i))
            if not parts:
                lines.append("dx = EMPTY")
            elif self.array_mode:
                lines.append(f"dx = np.empty({self.n_states})")
                for b, i in parts:
                    a, c = self.state_slice[b]
                    lines.append(f"dx[{a}:{c}] = d{i}")
            elif len(parts) == 1:
                lines.append(f"dx = d{parts[0][1]}")
            else:
                lines.append("dx = [" + ", ".join(f"*d{i}" for _, i in parts) + "]")
            return lines

        def upstream(targets):
            """Non-sampled blocks whose outputs the targets' inputs need (evaluated in a stage)."""
            needed = set()
            todo = [self.connections[(b, p.name)][0] for b in targets for p in self.blocks[b].inputs]
            while todo:
                b = todo.pop()
                if b in needed or self.blocks[b].sample_time is not None:
                    continue
                needed.add(b)
                todo.extend(self.connections[(b, p.name)][0] for p in self.blocks[b].inputs)
            return needed

        def held_lines(needed, targets=()):
            readers = list(needed) + list(targets)
            return [f"{outs_of(b)}= H[{idx[b]}]" for b in self.sampled
                    if self.blocks[b].outputs and any(
                        self.connections.get((n, p.name), ("",))[0] == b
                        for n in readers for p in self.blocks[n].inputs)]

        def input_function(fname, targets):
            """``fname(t, x)``: the targets' input tuples, discrete outputs held (as in a stage)."""
            need = upstream(targets)
            ret = "(" + "".join(inputs_of(b) + ", " for b in targets) + ")"
            return ([f"def {fname}(t, x):"] + ["    " + ln for ln in held_lines(need, targets) + body(True, need)]
                    + [f"    return {ret}", ""])

        # blocks a stage needs: everything upstream of a continuous state's inputs, and those blocks
        continuous = [b for b in self.blocks if self.blocks[b].n_states]
        needed = upstream(continuous) | set(continuous)
        held = held_lines(needed)

        update = []
        for b in self.sampled:
            blk, i = self.blocks[b], idx[b]
            p, o = self.timing[b]
            hit = f"k >= {o} and (k - {o}) % {p} == 0" if (p, o) != (1, 0) else "k >= 0"
            if blk.n_dstates and not blk.cosim:
                ns[f"upd{i}"] = blk.update
                update += [f"if {hit}:", f"    XD[{i}] = upd{i}(t, XD[{i}], {inputs_of(b)})"]
        extra = []
        self.cosim_blocks = [b for b in self.sampled if self.blocks[b].cosim]
        if self.cosim_blocks:
            from .cosim import Coupling

            for j, b in enumerate(self.cosim_blocks):
                extra += input_function(f"cs_inputs{j}", [b])
            update.append("COSIM(t, k, x)")
        self.hybrid = [b for b in self.blocks if getattr(self.blocks[b], "hybrid", False)]
        if self.hybrid:
            extra += input_function("probe", self.hybrid)

        allsig = "(" + "".join(f"s{i}, " for i in range(len(self.signals))) + ")"
        major = (["def major(t, k, x, advance):"]
                 + ["    " + ln for ln in body(False, None) + derivative_lines()]
                 + (["    if advance:", "        try:"] + ["            " + ln for ln in update]
                    + ["        except Exception as exc:  # the master keeps this row of signals",
                       f"            exc.diagram_row = (t, {allsig})",
                       "            raise"] if update else [])
                 + [f"    return {allsig}, dx"])
        stage_body = held + body(True, needed) + derivative_lines()
        stage = ["def stage(t, x):"] + ["    " + ln for ln in stage_body] + ["    return dx"]
        step = [] if self.array_mode else self._rk4_source(stage_body)
        self.H = [None] * len(self.blocks)
        self.XD = [None] * len(self.blocks)
        ns.update(H=self.H, XD=self.XD, EMPTY=np.zeros(0) if self.array_mode else [])
        self.source = "\n".join(major + [""] + stage + [""] + step + [""] + extra) + "\n"
        exec(compile(self.source, "<diagram>", "exec"), ns)
        self.major, self.stage = ns["major"], ns["stage"]
        self.rk4_step = ns.get("rk4_step")
        self.probe = ns.get("probe")
        if self.cosim_blocks:
            ns["COSIM"] = self.cosim = Coupling(self, [ns[f"cs_inputs{j}"] for j in range(len(self.cosim_blocks))])

    def _rk4_source(self, stage_body):
        """One classical RK4 step with the stages inlined and the state unrolled (list mode)."""
        n = self.n_states
        if not n:
            return []
        xi = [f"x{i}" for i in range(n)]

        def point(h, kname):
            return "x = [" + ", ".join(f"x{i} + {h} * {kname}[{i}]" for i in range(n)) + "]"

        lines = ["def rk4_step(t0, dt, k, x, k1):",
                 f"    {', '.join(xi)}, = x",
                 "    hh = 0.5 * dt",
                 "    t = t0 + k * dt + hh"]
        for kname, h, prev in (("k2", "hh", "k1"), ("k3", "hh", "k2"), ("k4", "dt", "k3")):
            if kname == "k4":
                lines.append("    t = t0 + (k + 1) * dt")
            lines.append("    " + point(h, prev))
            lines += ["    " + ln for ln in stage_body]
            lines.append(f"    {kname} = dx")
        lines.append("    h6 = dt / 6.0")
        lines.append("    return [" + ", ".join(
            f"x{i} + h6 * (k1[{i}] + 2.0 * (k2[{i}] + k3[{i}]) + k4[{i}])" for i in range(n)) + "]")
        return lines

    # -- run-time helpers --------------------------------------------------------------
    def reset(self, t0: float):
        """Initial state vector; discrete states and held outputs reset; blocks started."""
        for b, blk in self.blocks.items():
            blk.start(t0)
        if self.cosim_blocks:
            self.cosim.reset()
        idx = {b: i for i, b in enumerate(self.blocks)}
        for b in self.sampled:
            blk = self.blocks[b]
            self.XD[idx[b]] = list(map(float, blk.initial_state())) if blk.n_dstates else None
            self.H[idx[b]] = tuple([0.0] * p.size for p in blk.outputs)  # held until the first hit
        x = []
        for b, (a, c) in self.state_slice.items():
            x0 = np.asarray(self.blocks[b].initial_state(), dtype=float).ravel()
            if x0.size != c - a:
                raise DiagramError(f"{self.blocks[b].describe()}: initial_state() has {x0.size} values "
                                   f"for {c - a} states")
            x.extend(x0.tolist())
        return np.array(x) if self.array_mode else x

    def state_owner(self, i: int) -> str:
        for b, (a, c) in self.state_slice.items():
            if a <= i < c:
                return f"{b} (state {i - a})"
        return "?"


class LoopSolver:
    """Solves an algebraic loop ``z = F(z)`` for the outputs of its blocks (Newton, SciPy)."""

    def __init__(self, compiled: Compiled, comp: list[str], ext: list[tuple[str, str]]):
        self.names = comp
        self.blocks = [compiled.blocks[b] for b in comp]
        self.ext_pos = {s: i for i, s in enumerate(ext)}
        offsets, n = {}, 0
        for b in comp:
            for p in compiled.blocks[b].outputs:
                offsets[(b, p.name)] = (n, n + p.size)
                n += p.size
        self.n = n
        self.plan = []
        for b, blk in zip(comp, self.blocks):
            srcs = []
            for p in blk.inputs:
                s = compiled.connections[(b, p.name)]
                srcs.append(("z", *offsets[s]) if s in offsets else ("e", self.ext_pos[s], 0))
            self.plan.append((blk, compiled.state_slice.get(b), srcs,
                              [offsets[(b, p.name)] for p in blk.outputs]))
        self.z = np.zeros(n)

    def _evaluate(self, t, x, ext, z):
        out = np.empty(self.n)
        values = []
        for blk, sl, srcs, outs in self.plan:
            u = tuple(z[a:c] if kind == "z" else ext[a] for kind, a, c in srcs)
            ys = blk.compute_outputs(t, None if sl is None else x[sl[0]:sl[1]], u)
            for (a, c), y in zip(outs, ys):
                out[a:c] = y
            values.extend(ys)
        return out, values

    def __call__(self, t, x, ext):
        from scipy.optimize import root

        z = self.z
        for _ in range(3):  # cheap fixed-point tries first (contractive loops)
            fz, values = self._evaluate(t, x, ext, z)
            if np.allclose(fz, z, rtol=1e-13, atol=1e-13):
                self.z = fz
                return tuple(values)
            z = fz
        sol = root(lambda zz: self._evaluate(t, x, ext, zz)[0] - zz, z, method="hybr", tol=1e-13)
        fz, values = self._evaluate(t, x, ext, sol.x)
        resid = float(np.max(np.abs(fz - sol.x))) if self.n else 0.0
        if not np.all(np.isfinite(fz)) or resid > 1e-8 * (1.0 + float(np.max(np.abs(sol.x)))):
            raise AlgebraicLoopError(
                f"algebraic loop through blocks {self.names} has no solution at t = {t:g} s "
                f"(Newton stopped with residual {resid:.3g}: {sol.message.strip()}); "
                "the loop gain is singular: break it with a Delay or a block without direct feedthrough",
                self.names)
        self.z = sol.x
        return tuple(values)


def compile_diagram(diagram: Diagram, dt: float, coupling: str = "gauss-seidel", extrapolation: str = "hold",
                    cosim_iterations: int = 1, cosim_tolerance: float = 1e-10) -> Compiled:
    """Flatten, validate, order and generate code for ``diagram`` at master step ``dt``.

    ``coupling``, ``extrapolation`` and ``cosim_iterations`` (tolerance ``cosim_tolerance``) say
    how co-simulation blocks step (:mod:`diagrams.engine.cosim`).
    """
    from .cosim import COUPLINGS, EXTRAPOLATIONS

    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise DiagramError(f"master step dt = {dt!r} must be a positive number of seconds")
    if coupling not in COUPLINGS:
        raise DiagramError(f"unknown coupling {coupling!r}; choose one of {', '.join(COUPLINGS)}")
    if extrapolation not in EXTRAPOLATIONS:
        raise DiagramError(f"unknown extrapolation {extrapolation!r}; choose one of {', '.join(EXTRAPOLATIONS)}")
    if not (isinstance(cosim_iterations, int) and cosim_iterations >= 1):
        raise DiagramError(f"cosim_iterations = {cosim_iterations!r} must be an integer >= 1")
    return Compiled(diagram, float(dt), coupling, extrapolation, cosim_iterations, float(cosim_tolerance))
