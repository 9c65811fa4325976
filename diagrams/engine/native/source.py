"""The C source of a compiled diagram's fused symbolic blocks.

Every block whose law has equations (a :class:`~blocks.symbolic.SymbolicBlock`, or a block whose
``as_symbolic()`` gives one) and that is not in an algebraic loop is *fused*; a sampled one only
where the whole diagram is (its outputs at its hits, held in ``S``; its states in ``XD``, updated
after the point's signals are logged, as the Python master does).
Consecutive fused nodes of the feedthrough order form a *run*: one C function evaluating their
outputs (and the derivatives of their continuous states), common subexpressions shared within
each block's outputs and derivatives. The sympy symbols of a block are mapped onto the arrays of
``templates/fused.c``: its states onto ``X`` at the block's state offset, its inputs onto the
``S`` entries of the signals wired to them, its parameters onto ``P`` (values passed at run
time: a sweep over a gain does not change the source, so it does not rebuild), ``time`` onto ``t``.
Python calls a run as ``call_run<r>(t, A)`` (``A``: the table of the arrays' addresses). A solver
stage calls only the runs it needs (:func:`cluster`); where it needs no Python at all, a fixed RK4
step's three stages are one C call (``call_rk4_step``, ``templates/rk4_step.c``).
"""

from __future__ import annotations

import itertools
import re
import weakref
from dataclasses import dataclass, field
from importlib.resources import files

import sympy as sp

from blocks.symbolic.c_text import c_comment
from blocks.symbolic.ccode import c_statements, c_support, needed_support, render

from ..nodes import Part, block_of, ports_of
from ..stages import stage_blocks

__all__ = ["FusedSource", "fusable_forms"]

DERIVATIVES = "derivatives"  # the derivatives of a block, after every output is known
UPDATES = "updates"  # the discrete updates of a sampled block, after the point's signals are logged


def fusable_forms(compiled) -> dict:
    """{block name: its SymbolicBlock form} of the blocks that can be fused: continuous and
    algebraic ones; the discrete (sampled) ones too where every block of the diagram is fused
    (then the whole loop runs in C, discrete updates at their hits included)."""
    looped = {block_of(b) for comp, loop in compiled.components if loop for b in comp}
    forms = {}
    for b, blk in compiled.blocks.items():
        if blk.hybrid or blk.cosim or b in looped:
            continue
        form = blk.as_symbolic()
        if form is None or (b in compiled.timing) != form.model.is_discrete:
            continue
        forms[b] = form
    if set(forms) != set(compiled.blocks):
        forms = {b: f for b, f in forms.items() if b not in compiled.timing}
    return forms


def python_outputs(compiled, forms: dict) -> set:
    """The fused blocks whose outputs Python gives: a continuous block whose one output is its state
    vector (``s = x[a:b]`` in Python, no call) and that no fused block evaluated in a run reads. Its
    derivatives stay fused; out of the runs, it does not draw a run into the stages."""
    c, found = compiled, set()
    for b in forms:
        blk = c.blocks[b]
        if blk.n_states and blk.outputs_are_states and len(blk.outputs) == 1 and b not in c.parts:
            readers = {db for (db, _), (sb, _) in c.connections.items() if sb == b}
            if not any(r in forms and r not in c.timing for r in readers):
                found.add(b)
    return found


def cluster(compiled, forms: dict) -> list:
    """``compiled.components`` reordered, still in feedthrough order, so that the fused nodes come
    together in as few runs as possible and a solver stage calls as few as possible: Python nodes are
    taken as soon as they are ready, then the fused nodes only a major pass needs (those feeding
    sampled blocks only), then the fused nodes a stage needs (:func:`stage_blocks`)."""
    comps = compiled.components
    where = {node: i for i, (comp, _) in enumerate(comps) for node in comp}
    succ = {i: set() for i in range(len(comps))}
    for node, targets in compiled.edges.items():
        for target in targets:
            if where[target] != where[node]:
                succ[where[node]].add(where[target])
    indegree = {i: 0 for i in succ}
    for i in succ:
        for j in succ[i]:
            indegree[j] += 1
    stage, python = stage_blocks(compiled), python_outputs(compiled, forms)

    def rank(i):
        comp, loop = comps[i]
        b = block_of(comp[0])
        if loop or b not in forms or b in compiled.timing or b in python:  # sampled ones are never in a run
            return 0
        return 2 if b in stage else 1

    ready, order = [i for i in succ if indegree[i] == 0], []
    while ready:
        i = min(ready, key=lambda i: (rank(i), i))  # by rank; in a rank, the original order
        ready.remove(i)
        order.append(i)
        for j in succ[i]:
            indegree[j] -= 1
            if indegree[j] == 0:
                ready.append(j)
    return [comps[i] for i in order]


#: The parameters of a run function and of ``derivatives`` (the arrays never overlap).
_SIGNATURE = "(double t, const double *restrict X, const double *restrict P, double *restrict S, double *restrict DX)"

#: What Python calls: ``call_<function>(t, A)``, ``A`` the table of the four arrays' addresses (X, P, S,
#: DX). A ctypes call costs about 0.15 us per argument: two arguments, where five took twice as long.
_ENTRY = "void call_{name}(double t, double *const *A) {{ {name}(t, A[0], A[1], A[2], A[3]); }}"

#: How many C texts :class:`FusedSource` keeps, by :meth:`FusedSource.structure`: a diagram of the same
#: structure compiled again (a sweep, a repeated run) reuses its text without any sympy work.
TEXT_CACHE = 32
_TEXTS: dict = {}

#: ``call_rk4_step``: a fixed RK4 step's three stages in C where they need no Python (``stage``).
_RK4 = files(__package__) / "templates" / "rk4_step.c"

_IDENT = re.compile(r"\b[A-Za-z_][A-Za-z0-9_]*\b")
_TEMPLATES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()  # model -> {kind: lines}


def _template(model, kind) -> list[str]:
    """The C statements of one part of ``model`` (``kind``: a tuple of output ports, DERIVATIVES or
    UPDATES) in the model's own symbol names and the destinations ``ZT0, ZT1, ...``; printed once
    per model and part (a diagram only renames: its
    blocks of one model share the work), in the names lambdify prints too (the same operand order).
    Some of the outputs (a :class:`~diagrams.engine.nodes.Part`) are the statements of all of them,
    pruned to what those need: the common subexpressions of all the outputs, as Python's ``g`` has
    them (the part's own would group its sums and products otherwise: other roundings)."""
    parts = _TEMPLATES.setdefault(model, {})
    if kind not in parts:
        every = tuple(p.name for p in model.outputs)
        if kind not in (DERIVATIVES, UPDATES) and kind != every:
            sizes = {p.name: len(p.expressions) for p in model.outputs}
            starts = dict(zip(every, itertools.accumulate([0] + [sizes[n] for n in every])))
            wanted = [starts[port] + k for port in kind for k in range(sizes[port])]
            parts[kind] = _pruned(_template(model, every), wanted)
            return parts[kind]
        if kind == DERIVATIVES:
            exprs = list(model.derivative_expressions)
        elif kind == UPDATES:
            exprs = list(model.update_expressions)
        else:
            exprs = [e for port in kind for e in next(p for p in model.outputs if p.name == port).expressions]
        # common subexpressions named x0, x1, ... as lambdify names them (sympy orders operands by
        # name, so the C sums and products come in lambdify's order); locals of the node's C block
        parts[kind] = c_statements([sp.sympify(e) for e in exprs], [f"ZT{j}" for j in range(len(exprs))],
                                       prefix="x", indent="        ") if exprs else []
    return parts[kind]


_DESTINATION = re.compile(r"\bZT(\d+)\b")


def _pruned(lines: list[str], wanted: list[int]) -> list[str]:
    """The statements of ``lines`` that the destinations ``ZT<j>`` for ``j`` in ``wanted`` need (their
    common subexpressions, transitively), those destinations numbered ``ZT0, ZT1, ...`` in that order."""
    local, target = {}, {}
    for i, line in enumerate(lines):
        name = line.split("=", 1)[0].split()[-1]
        found = _DESTINATION.fullmatch(name)
        if found:
            target[int(found.group(1))] = i
        else:
            local[name] = i
    keep, todo = set(), [target[j] for j in wanted]
    while todo:
        i = todo.pop()
        if i not in keep:
            keep.add(i)
            todo += [local[n] for n in _IDENT.findall(lines[i].split("=", 1)[1]) if n in local]
    number = {j: k for k, j in enumerate(wanted)}
    return [_DESTINATION.sub(lambda m: f"ZT{number[int(m.group(1))]}", lines[i], count=1) for i in sorted(keep)]


def _support(model) -> tuple[str, ...]:
    """The support templates ``model``'s C calls (``pcg64_uniform``...), found once per model."""
    parts = _TEMPLATES.setdefault(model, {})
    if "support" not in parts:
        parts["support"] = needed_support(model.output_expressions + model.evolution_expressions)
    return parts["support"]


def _places(model, reps) -> tuple:
    """Where the model's elements are, as (offset, stride) in ``rep`` (the copy, 0 where the model is
    not a loop): its states', its inputs' (port name, place) and its outputs' (port name, place), in
    the (one) model's order."""
    if reps is not None:
        return (reps.states, [(p, (o, s)) for p, o, s in reps.inputs], [(p, (o, s)) for p, o, s in reps.outputs])
    flat = lambda ports, size: [(p.name, (e, 0)) for p in ports for e in range(size(p))]
    return ([(i, 0) for i in range(len(model.state_symbols))], flat(model.inputs, lambda p: p.size),
            flat(model.outputs, lambda p: p.size))


def _at(base: int, place) -> str:
    """The C index of an element at ``place`` (offset, stride) past ``base``."""
    offset, stride = place
    return f"{base + offset}" if stride == 0 else f"{base + offset} + {stride} * rep"


@dataclass
class Run:
    """Consecutive fused nodes: their C function ``run<index>``, the signals it reads that Python
    blocks produce (``ext``), the signals it produces (``outs``)."""

    index: int
    nodes: list = field(default_factory=list)
    ext: list = field(default_factory=list)
    outs: list = field(default_factory=list)

    @property
    def blocks(self) -> set:
        return {block_of(n) for n in self.nodes}


class FusedSource:
    """The runs of ``compiled``'s fused blocks and their C text (``text``)."""

    def __init__(self, compiled, forms: dict, components=None):
        self.c, self.forms = compiled, forms
        self.components = compiled.components if components is None else components
        self.sig_offset, n = {}, 0
        for s in compiled.signals:
            self.sig_offset[(s.block, s.port)] = n
            n += s.size
        self.n_signals = n
        self.param_offset, n = {}, 0
        for b, form in forms.items():
            self.param_offset[b] = n
            n += len(form.params_values)
        self.params = [v for form in forms.values() for v in form.params_values]
        self.discrete_offset, n = {}, 0
        for b, form in forms.items():
            if b in compiled.timing:
                self.discrete_offset[b] = n
                n += form.n_dstates
        self.n_dstates = n
        self.python = python_outputs(compiled, forms)
        self.stage = stage_blocks(compiled)  # the blocks a solver stage evaluates
        self.runs = self._runs()
        self.fold_run = self._fold()  # the run that computes the fused derivatives too, or None
        self.whole = set(forms) == set(compiled.blocks)  # then the stepping loop may run in C
        self.stage_nodes = self._stage_nodes()  # a stage in C (``call_stage``, ``call_rk4_step``), or None
        key = self.structure()
        self.text = _TEXTS.pop(key, None) or self._text()
        _TEXTS[key] = self.text  # the most recent last
        while len(_TEXTS) > TEXT_CACHE:
            del _TEXTS[next(iter(_TEXTS))]

    def structure(self) -> tuple:
        """Everything the C text depends on: the nodes in order, the fused blocks' models (the
        objects: a model is built once and shared by its blocks), kinds and wiring, the signal and
        state layout, the sample timing, the split nodes, the folding. Parameter values are not in
        it (they are run-time values in ``P``)."""
        c = self.c
        return (tuple((tuple(comp), loop) for comp, loop in self.components),
                tuple((b, form.model, type(c.blocks[b]).__name__, c.state_slice.get(b), c.timing.get(b),
                       tuple(c.connections[(b, p.name)] for p in c.blocks[b].inputs))
                      for b, form in self.forms.items()),
                tuple((s.block, s.port, s.size) for s in c.signals), c.n_states,
                tuple((b, tuple(parts)) for b, parts in c.parts.items()),
                None if self.fold_run is None else self.fold_run.index, self.whole,
                None if self.stage_nodes is None else tuple(self.stage_nodes))

    @property
    def folded(self) -> bool:
        """Does the last run a stage calls compute the fused derivatives too (:meth:`_fold`)?"""
        return self.fold_run is not None

    def _runs(self) -> list[Run]:
        runs, current = [], None
        for comp, loop in self.components:
            node = comp[0]
            b = block_of(node)
            if loop or b not in self.forms or b in self.c.timing or b in self.python:
                current = None
                continue
            if current is None:
                current = Run(len(runs))
                runs.append(current)
            current.nodes.append(node)
        self.in_runs = set().union(*(run.blocks for run in runs))  # what Python does not evaluate
        for run in runs:
            for node in run.nodes:
                b = block_of(node)
                ports = self._ports(node)
                run.outs += [(b, p) for p in ports]
                blk = self.c.blocks[b]
                read = {i for p in ports for i in blk.output_dependencies(p)}
                for port in blk.inputs:
                    if port.name not in read:
                        continue
                    src = self.c.connections[(b, port.name)]
                    if src[0] not in self.in_runs and src not in run.ext:
                        run.ext.append(src)
        return runs

    def _fold(self) -> "Run | None":
        """The run that can compute the fused derivatives too (one C call less per stage): the last
        run a solver stage calls (one with a block of :func:`stage_blocks`; a run only a major pass
        calls would leave the stages' derivatives stale), if every Python signal the derivatives read
        is computed before that run starts; then it reads them."""
        if not self.runs or not any(f.n_states for f in self.forms.values()):
            return None
        last = next((run for run in reversed(self.runs) if run.blocks & self.stage), None)
        if last is None:
            return None
        nodes = [n for comp, _ in self.components for n in comp]
        before = {(block_of(n), p) for n in nodes[:nodes.index(last.nodes[0])] for p in ports_of(self.c.blocks, n)}
        if not all(sig in before for sig in self.derivative_ext):
            return None
        last.ext += [sig for sig in self.derivative_ext if sig not in last.ext]
        return last

    def _stage_nodes(self) -> list | None:
        """The fused nodes a solver stage evaluates, in order, where a stage needs no Python: every
        block of :func:`stage_blocks` fused (in a run, or one of :attr:`python` whose output no fused
        block reads), none co-simulated or hybrid; the sampled blocks' held outputs are in ``S`` from
        the last major pass. Then a stage is one C call (``call_stage``), a fixed RK4 step's three
        stages too (``call_rk4_step``). Else None."""
        c, stage = self.c, self.stage
        if self.whole or not c.n_states or c.cosim_blocks or c.hybrid:
            return None
        if not all(b in self.in_runs or b in self.python for b in stage):
            return None
        fused = stage & self.in_runs
        return [comp[0] for comp, _ in self.components if block_of(comp[0]) in fused]

    @property
    def derivative_ext(self) -> list:
        """The signals of Python blocks that the fused blocks' derivatives read."""
        ext = []
        for b, form in self.forms.items():
            if form.n_states:
                for port in self.c.blocks[b].inputs:
                    src = self.c.connections[(b, port.name)]
                    if src[0] not in self.in_runs and src not in ext:
                        ext.append(src)
        return ext

    def _ports(self, node) -> list[str]:
        """The output ports a node evaluates (all of its block's, or a part's)."""
        return list(ports_of(self.c.blocks, node))

    def _time_only(self, node) -> bool:
        """The node's outputs depend on the time alone: a continuous block without states whose outputs
        read none of its inputs (a reference, a source; the sampled ones keep their hits)."""
        b = block_of(node)
        if isinstance(node, Part) or b in self.c.timing or self.forms[b].n_states:
            return False
        blk = self.c.blocks[b]
        return not any(blk.output_dependencies(p) for p in self._ports(node))

    def _node_code(self, node, k: int, b: str | None = None) -> list[str]:
        """The C statements of one node: its outputs (or, ``node`` = DERIVATIVES, block ``b``'s derivatives).
        A model written out from n copies of one (``replicas`` with ``loop``) is a loop over the one
        model's statements (:func:`_places`)."""
        b = b if node in (DERIVATIVES, UPDATES) else block_of(node)
        form, blk = self.forms[b], self.c.blocks[b]
        model = form.model
        reps = model.replicas if model.replicas is not None and model.replicas.loop else None
        one = reps.one if reps is not None else model
        states, inputs, outputs = _places(model, reps)
        names = {}  # the (one) model's symbol names -> the C array entries they are in this diagram
        if model.time is not None:
            names[model.time.name] = "t"
        if form.n_states or form.n_dstates:
            array, a = ("X", self.c.state_slice[b][0]) if form.n_states else ("XD", self.discrete_offset[b])
            names.update({s.name: f"{array}[{_at(a, place)}]" for s, place in zip(one.state_symbols, states)})
        offsets = {mport.name: self.sig_offset[self.c.connections[(b, port.name)]]  # the ports in order
                   for port, mport in zip(blk.inputs, model.inputs)}
        names.update({s.name: f"S[{_at(offsets[port], place)}]"
                      for s, (port, place) in zip(one.input_symbols, inputs)})
        po = self.param_offset[b]
        names.update({s.name: f"P[{po + i}]" for i, s in enumerate(model.parameter_symbols)})
        targets = []
        if node == DERIVATIVES:
            a = self.c.state_slice[b][0]
            targets = [f"DX[{_at(a, place)}]" for place in states]
        elif node == UPDATES:
            targets = [f"next[{_at(0, place)}]" for place in states]
        else:
            ports = self._ports(node)
            for port in ports:
                off = self.sig_offset[(b, port)]
                targets += [f"S[{_at(off, place)}]" for name, place in outputs if name == port]
        kind = node if node in (DERIVATIVES, UPDATES) else tuple(ports)
        lines = _template(one, kind)
        if not lines:
            return []
        names.update({f"ZT{j}": target for j, target in enumerate(targets)})
        body = [_IDENT.sub(lambda m: names.get(m.group(0), m.group(0)), line) for line in lines]
        if reps is not None:
            body = [f"        for (long rep = 0; rep < {reps.n}; rep++) {{", *body, "        }"]
        what = c_comment(f"{b}: {type(blk).__name__}" + (f" (outputs {', '.join(node.outputs)})" if isinstance(
            node, Part) else f" ({node})" if node in (DERIVATIVES, UPDATES) else ""))
        head = f"    {{ /* {what} */"
        if b in self.c.timing:  # at its sample hits only
            period, offset = self.c.timing[b]
            hit = f"k >= {offset} && (k - {offset}) % {period} == 0"
            if node == UPDATES:
                a, n = self.discrete_offset[b], form.n_dstates
                return [f"    if ({hit}) {{ /* {what} */", f"        double next[{n}];", *body,
                        f"        memcpy(XD + {a}, next, {n} * sizeof(double));", "    }"]
            return [f"    if (major && {hit}) {{ /* {what} */", *body, "    }"]
        return [head] + body + ["    }"]

    def _text(self) -> str:
        runs_c, k = [], 0
        code = {}  # node -> its C lines
        for comp, loop in self.components:
            node = comp[0]
            b = block_of(node)
            if not loop and b in self.forms:
                code[node] = self._node_code(node, k)
                k += 1
        derivs = []
        for b, form in self.forms.items():
            if form.n_states:
                derivs += self._node_code(DERIVATIVES, k, b)
                k += 1
        updates = []
        for b in self.discrete_offset:
            updates += self._node_code(UPDATES, k, b)
            k += 1
        for run in self.runs:
            body = [line for node in run.nodes for line in code[node]]
            if run is self.fold_run:
                body += derivs
            runs_c += [f"static void run{run.index}{_SIGNATURE}",
                       "{", "    const long k = -1, major = 0; (void)k; (void)major;", *body, "}",
                       _ENTRY.format(name=f"run{run.index}"), ""]
        runs_c += [f"static void derivatives{_SIGNATURE}", "{", *derivs, "}", _ENTRY.format(name="derivatives"), ""]
        if self.stage_nodes is not None:
            body = [line for node in self.stage_nodes for line in code[node]] + derivs
            runs_c += [f"static void stage{_SIGNATURE}", "{", "    const long k = -1, major = 0; (void)k; (void)major;",
                       *body, "}", _ENTRY.format(name="stage"), render("rk4_step.c", _RK4.read_text(encoding="utf-8")), ""]
        sources, every = [], []  # the t-only nodes' lines, hoisted; the others' in order
        for comp, _ in self.components:
            if comp[0] in code:
                (sources if self._time_only(comp[0]) else every).extend(code[comp[0]])
        every += derivs
        template = files(__package__) / "templates" / "fused.c"
        support = c_support(name for form in self.forms.values() for name in _support(form.model))
        return render("fused.c", template.read_text(encoding="utf-8"), SUPPORT=support, NX=str(max(self.c.n_states, 1)),
                      NS=str(max(self.n_signals, 1)), NXD=str(max(self.n_dstates, 1)), RUNS="\n".join(runs_c),
                      SOURCES="\n".join("    " + line for line in sources) if self.whole else "",
                      EVAL="\n".join(every) if self.whole else "    (void)t; (void)X; (void)P; (void)S; (void)DX;",
                      UPDATES="\n".join(updates))
