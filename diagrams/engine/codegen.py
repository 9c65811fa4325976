"""The generated code of a compiled diagram: one small emitter per kind of node.

:func:`generate` writes, for a :class:`~diagrams.engine.compile.Compiled` diagram, the
straight-line Python of

``major(t, k, x, advance) -> (signals, dxdt)``
    at the communication point ``t = t0 + k dt``: discrete and co-simulation
    blocks with a hit at step ``k`` recompute their outputs (held until their
    next hit), every output is evaluated in order, the continuous derivatives are
    computed, and, if ``advance``, the discrete states are updated and the
    co-simulation blocks stepped (``COSIM``, :mod:`diagrams.engine.cosim`);
``stage(t, x) -> dxdt``
    a solver stage: continuous blocks only (discrete outputs are held), pruned to
    what the derivatives need;
``rk4_step(t0, dt, k, x, k1)``
    (list mode only) one classical RK4 step with the stages inlined;
``cs_inputs<j>(t, x)``, ``probe(t, x)``
    the inputs of co-simulation block ``j``, of the hybrid blocks, from the held outputs.

Every block method is bound as a global of the generated module (``out<i>``, ``der<i>``,
``upd<i>``, ``loop<k>``) and every signal is a local ``s<i>``, so a solver stage costs one
Python call per block and nothing more.
"""

from __future__ import annotations

import numpy as np

from .loops import LoopSolver
from .nodes import Part, block_of, ports_of, reads_of
from .stages import stage_blocks, upstream

__all__ = ["generate", "hit_test", "END"]

#: The ``k`` of the end point ``t_end`` after a shortened last master step: no sample hit there,
#: but the co-simulation blocks, whose last step ended there, give their outputs at it.
END = -2


def hit_test(period: int, offset: int) -> str:
    """Source of the test "master step ``k`` is a sample hit" of a block hit every ``period``
    steps from step ``offset`` on."""
    return f"k >= {offset} and (k - {offset}) % {period} == 0" if (period, offset) != (1, 0) else "k >= 0"


def _indent(lines, depth=1):
    return ["    " * depth + ln for ln in lines]


class _Emitter:
    """The text of the generated functions, and the namespace they run in (``ns``)."""

    def __init__(self, c):
        self.c = c
        self.ns: dict = {"np": np}
        self.idx = {b: i for i, b in enumerate(c.blocks)}
        self.loops: dict[int, LoopSolver] = {}
        self.native = c.native  # the fused C runs (diagrams.engine.native), or None
        self.run_of = {}  # node -> its run, for the fused nodes
        if self.native is not None:
            prog = self.native
            self.ns.update(X_=prog.X, S_=prog.S, DX_=prog.DX, ARGS_=prog.args, DERIVATIVES_=prog.derivatives)
            for run, fn in zip(prog.source.runs, prog.run_functions):
                self.ns[f"RUN{run.index}"] = fn
                for node in run.nodes:
                    self.run_of[node] = run

    # -- names -------------------------------------------------------------------------------
    def sig(self, b, p):
        return f"s{self.c.sig_index[(b, p)]}"

    def inputs_of(self, b, known=None, reads=()):
        """Block ``b``'s input tuple. With ``known`` (the signals computed so far in the function being
        written), an input not known yet is the block's placeholder (none of the node's outputs depends
        on it: ``reads`` are the inputs they do depend on, known by the order)."""
        parts = []
        for j, p in enumerate(self.c.blocks[b].inputs):
            src = self.c.connections[(b, p.name)]
            if known is None or src in known:
                parts.append(self.sig(*src))
                continue
            if p.name in reads:  # the order's promise: what a node's outputs depend on is computed before it
                raise AssertionError(f"{b}.{p.name} is read before it is computed")
            name = f"ph{self.idx[b]}_{j}"
            self.ns[name] = self.c.blocks[b].input_placeholder(p)
            parts.append(name)
        return "(" + "".join(p + ", " for p in parts) + ")"

    def outs_of(self, b):
        return "".join(self.sig(b, p.name) + ", " for p in self.c.blocks[b].outputs)

    def xs(self, b):
        a, c = self.c.state_slice[b]
        return "x" if (a, c) == (0, self.c.n_states) else f"x[{a}:{c}]"

    def hit(self, b):
        test = hit_test(*self.c.timing[b])
        return f"{test} or k == {END}" if self.c.blocks[b].cosim else test

    # -- one emitter per kind of node ----------------------------------------------------------
    def block_node(self, node, in_stage, known):
        """A node's outputs: sampled (held), the states themselves, or computed; a part of a block
        (:class:`~diagrams.engine.nodes.Part`) gives only its outputs."""
        b = block_of(node)
        blk, i = self.c.blocks[b], self.idx[b]
        self.ns[f"out{i}"] = blk.compute_outputs
        ports = ports_of(self.c.blocks, node)
        if not ports:
            return []
        whole = not isinstance(node, Part)
        x = (f"XD[{i}]" if blk.n_dstates else "None") if b in self.c.timing else (
            self.xs(b) if blk.n_states else "None")
        u = self.inputs_of(b, known, reads_of(self.c.blocks, node)) if blk.feedthrough else "None"
        known.update((b, p) for p in ports)
        picks = [(self.sig(b, p.name), j) for j, p in enumerate(blk.outputs) if p.name in ports]
        if b in self.c.timing:  # recomputed at its hits (major pass only), else held
            if in_stage:
                lines = []
            elif whole:
                lines = [f"if {self.hit(b)}:", f"    H[{i}] = out{i}(t, {x}, {u})"]
            else:
                lines = [f"if {self.hit(b)}:", f"    _r = out{i}(t, {x}, {u})", f"    _h = H[{i}] = list(H[{i}])"]
                lines += [f"    _h[{j}] = _r[{j}]" for _, j in picks]
            return lines + ([f"{self.outs_of(b)}= H[{i}]"] if whole else [f"{s} = H[{i}][{j}]" for s, j in picks])
        if whole and blk.n_states and blk.outputs_are_states and len(blk.outputs) == 1:
            return [f"{self.outs_of(b)}= {self.xs(b)},"]
        if whole:
            return [f"{self.outs_of(b)}= out{i}(t, {x}, {u})"]
        return [f"_r = out{i}(t, {x}, {u})"] + [f"{s} = _r[{j}]" for s, j in picks]

    def loop_node(self, k, comp, known):
        """An algebraic loop: its nodes' outputs from a :class:`LoopSolver` (one per loop); a signal
        from outside it not known yet is passed as None (the solver gives the block's placeholder)."""
        c = self.c
        if k not in self.loops:
            inside = {(block_of(n), p) for n in comp for p in ports_of(c.blocks, n)}
            ext = sorted({c.connections[(block_of(n), p.name)] for n in comp for p in c.blocks[block_of(n)].inputs
                          if c.connections[(block_of(n), p.name)] not in inside}, key=lambda s: c.sig_index[s])
            self.loops[k] = self.ns[f"loop{k}"] = LoopSolver(c, comp, ext)
        outs = "".join(self.sig(block_of(n), p) + ", " for n in comp for p in ports_of(c.blocks, n))
        args = "(" + "".join((self.sig(*s) if s in known else "None") + ", " for s in self.loops[k].ext) + ")"
        known.update((block_of(n), p) for n in comp for p in ports_of(c.blocks, n))
        return [f"{outs}= loop{k}(t, x, {args})"]

    def run_node(self, run):
        """A run of fused blocks: the Python blocks' signals it reads into ``S_``, one C call, its
        signals out of ``S_`` (:mod:`diagrams.engine.native`)."""
        src, lines = self.native.source, []
        for sig in run.ext:
            off = src.sig_offset[sig]
            lines.append(f"S_[{off}:{off + self.c.signals[self.c.sig_index[sig]].size}] = {self.sig(*sig)}")
        lines.append(f"RUN{run.index}(t, *ARGS_)")
        if not self.c.array_mode:  # lists of floats, as the Python blocks give them
            lines.append("_v = S_.tolist()")
        for b, p in run.outs:
            off = src.sig_offset[(b, p)]
            part = f"{off}:{off + self.c.blocks[b].output_port(p).size}"
            lines.append(f"{self.sig(b, p)} = " + (f"S_[{part}].copy()" if self.c.array_mode else f"_v[{part}]"))
        return lines

    def with_runs(self, needed):
        """``needed`` grown by every block of a run one of them is in, and what those read."""
        if self.native is None:
            return needed
        needed = set(needed)
        while True:
            grown = set(needed)
            for run in self.native.source.runs:
                if run.blocks & grown:
                    grown |= run.blocks
            grown |= upstream(self.c, grown, every_input=False)
            if grown == needed:
                return needed
            needed = grown

    def body(self, in_stage, needed, known):
        """Every node in order (only those of the ``needed`` blocks, if given); ``known``: the signals
        computed before, grown by those the nodes compute."""
        lines = []
        if self.native is not None and any(self.c.blocks[b].n_states for b in self.native.forms):
            lines.append(f"X_[:{self.c.n_states}] = x")  # the fused runs read the states from X_
        for k, (comp, loop) in enumerate(self.c.components):
            if needed is not None and not any(block_of(b) in needed for b in comp):
                continue
            run = self.run_of.get(comp[0]) if not loop else None
            if run is not None:
                if comp[0] == run.nodes[0]:
                    lines += self.run_node(run)
                    known.update(run.outs)
                continue
            if loop:
                lines += self.loop_node(k, comp, known)
            else:
                lines += self.block_node(comp[0], in_stage, known)
        return lines

    def derivatives(self):
        """``dx``: every continuous block's derivatives, in the state vector's order."""
        c, lines, parts = self.c, [], []
        fused = set(self.native.forms) if self.native is not None else set()
        if fused & set(c.state_slice):
            src = self.native.source
            if not src.folded:  # else the last run computed them
                for sig in src.derivative_ext:
                    off = src.sig_offset[sig]
                    lines.append(f"S_[{off}:{off + c.signals[c.sig_index[sig]].size}] = {self.sig(*sig)}")
                lines.append("DERIVATIVES_(t, *ARGS_)")
            if not c.array_mode:  # (in array mode the slices of DX_ are copied into dx below)
                lines.append("_dx = DX_.tolist()")
        for b in c.state_slice:
            blk = c.blocks[b]
            if blk.n_states:
                i = self.idx[b]
                if b in fused:
                    a, e = c.state_slice[b]
                    lines.append(f"d{i} = DX_[{a}:{e}]" if c.array_mode else f"d{i} = _dx[{a}:{e}]")
                else:
                    self.ns[f"der{i}"] = blk.derivatives
                    lines.append(f"d{i} = der{i}(t, {self.xs(b)}, {self.inputs_of(b)})")
                parts.append((b, i))
        if not parts:
            lines.append("dx = EMPTY")
        elif c.array_mode:
            lines.append(f"dx = np.empty({c.n_states})")
            for b, i in parts:
                a, e = c.state_slice[b]
                lines.append(f"dx[{a}:{e}] = d{i}")
        elif len(parts) == 1:
            lines.append(f"dx = d{parts[0][1]}")
        else:
            lines.append("dx = [" + ", ".join(f"*d{i}" for _, i in parts) + "]")
        return lines

    def advance(self):
        """After a major pass: the discrete updates at their hits, then the co-simulation steps."""
        lines = []
        for b in self.c.sampled:
            blk, i = self.c.blocks[b], self.idx[b]
            if blk.n_dstates and not blk.cosim:
                self.ns[f"upd{i}"] = blk.update
                lines += [f"if {self.hit(b)}:", f"    XD[{i}] = upd{i}(t, XD[{i}], {self.inputs_of(b)})"]
        if self.c.cosim_blocks:
            lines.append("COSIM(t, k, x)")
        return lines

    # -- what a stage needs ----------------------------------------------------------------------
    def upstream(self, targets):
        """Non-sampled blocks whose outputs the targets' inputs need (evaluated in a stage)."""
        return upstream(self.c, targets)

    def held(self, needed, known, targets=()):
        """The held outputs of the sampled blocks that the ``needed`` blocks or ``targets`` read (added
        to ``known``)."""
        c, readers, lines = self.c, list(needed) + list(targets), []
        for b in c.sampled:
            if c.blocks[b].outputs and any(c.connections.get((n, p.name), ("",))[0] == b
                                           for n in readers for p in c.blocks[n].inputs):
                lines.append(f"{self.outs_of(b)}= H[{self.idx[b]}]")
                known.update((b, p.name) for p in c.blocks[b].outputs)
        return lines

    # -- the functions -------------------------------------------------------------------------
    def input_function(self, fname, targets):
        """``fname(t, x)``: the targets' input tuples, discrete outputs held (as in a stage)."""
        need, known = self.with_runs(self.upstream(targets)), set()
        lines = self.held(need, known, targets) + self.body(True, need, known)
        ret = "(" + "".join(self.inputs_of(b) + ", " for b in targets) + ")"
        return [f"def {fname}(t, x):"] + _indent(lines) + [f"    return {ret}", ""]

    def major(self, update):
        allsig = "(" + "".join(f"s{i}, " for i in range(len(self.c.signals))) + ")"
        lines = ["def major(t, k, x, advance):"] + _indent(self.body(False, None, set()) + self.derivatives())
        if update:
            lines += (["    if advance:", "        try:"] + _indent(update, 3)
                      + ["        except Exception as exc:  # the master keeps this row of signals",
                         f"            exc.diagram_row = (t, {allsig})",
                         "            raise"])
        return lines + [f"    return {allsig}, dx"]

    def stage_body(self):
        """A stage: everything upstream of a continuous state's inputs, and those blocks."""
        needed, known = self.with_runs(stage_blocks(self.c)), set()
        return self.held(needed, known) + self.body(True, needed, known) + self.derivatives()

    def rk4_step(self, stage_body):
        """One classical RK4 step with the stages inlined and the state unrolled (list mode)."""
        n = self.c.n_states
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
            lines += _indent(stage_body)
            lines.append(f"    {kname} = dx")
        lines.append("    h6 = dt / 6.0")
        lines.append("    return [" + ", ".join(
            f"x{i} + h6 * (k1[{i}] + 2.0 * (k2[{i}] + k3[{i}]) + k4[{i}])" for i in range(n)) + "]")
        return lines


def generate(c) -> tuple[str, dict]:
    """The source of ``c``'s functions and the namespace they were executed in."""
    e = _Emitter(c)
    update = e.advance()
    extra = []
    for j, b in enumerate(c.cosim_blocks):
        extra += e.input_function(f"cs_inputs{j}", [b])
    if c.hybrid:
        extra += e.input_function("probe", c.hybrid)
    major = e.major(update)
    stage_body = e.stage_body()
    stage = ["def stage(t, x):"] + _indent(stage_body) + ["    return dx"]
    step = [] if c.array_mode else e.rk4_step(stage_body)
    e.ns.update(H=c.H, XD=c.XD, EMPTY=np.zeros(0) if c.array_mode else [])
    source = "\n".join(major + [""] + stage + [""] + step + [""] + extra) + "\n"
    code = _CODE.pop(source, None) or compile(source, "<diagram>", "exec")
    _CODE[source] = code  # the most recent last
    while len(_CODE) > CODE_CACHE:
        del _CODE[next(iter(_CODE))]
    exec(code, e.ns)
    return source, e.ns


#: How many compiled sources :func:`generate` keeps: a diagram of the same structure compiled again
#: (a sweep, a benchmark repeat) reuses the code object and only executes it in a fresh namespace.
CODE_CACHE = 64
_CODE: dict = {}
