"""A diagram: named blocks whose output ports are wired to input ports.

Ports are addressed as ``"block.port"`` (split at the first dot only, so FMU
variable names such as ``"fmu.inertia1.w"`` keep their dots), or as
``(block, "port")`` pairs. A diagram with exposed ports can be added to another
diagram as a subsystem; it is flattened (names joined with ``/``) when compiled.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from blocks.core import Block, Port
from blocks.dtypes import compatible

from .errors import DiagramError

__all__ = ["Diagram", "Flat", "flatten", "sccs"]


def _unit(u):
    return "no unit" if u is None else repr(u)


def _typed(p: Port) -> str:
    """A port's type where it is not the default float."""
    return "" if p.dtype == "float64" else f" {p.dtype}"


class Diagram(Block):
    """Named blocks and the connections between their ports.

    >>> d = Diagram()
    >>> d.add("ref", Step()); d.add("k", Gain(2.0))
    >>> d.connect("ref.y", "k.u")

    ``experiment``: None, or the run the diagram is made for, ``{"t0", "t_end", "dt"}`` (s): what an
    SSP file's default experiment gives (:func:`diagrams.ssp.load_ssp`), and what an FMU exported from
    the diagram takes as its default experiment and internal step (:func:`fmus.export_fmu`).
    """

    experiment: dict | None = None

    def __init__(self, name: str | None = None):
        self.name = name
        self.blocks: dict[str, Block] = {}
        self.connections: dict[tuple[str, str], tuple[str, str]] = {}  # dst -> src
        self.exposed_inputs: dict[str, list[tuple[str, str]]] = {}
        self.exposed_outputs: dict[str, tuple[str, str]] = {}
        self.inputs, self.outputs = (), ()

    # -- building --------------------------------------------------------------
    def add(self, name: str, block: Block) -> Block:
        """Add ``block`` under ``name`` and return it."""
        if not isinstance(name, str) or not name or "." in name or "/" in name:
            raise DiagramError(f"block name {name!r} must be a non-empty string without '.' or '/'")
        if not isinstance(block, Block):
            raise DiagramError(f"block {name!r}: {block!r} is not a Block")
        if name in self.blocks:
            raise DiagramError(f"a block named {name!r} is already in the diagram "
                               f"({self.blocks[name].describe()})")
        if block.name is not None and any(b is block for b in self.blocks.values()):
            raise DiagramError(f"{block.describe()} is already in the diagram")
        if getattr(block, "_owner", None) is not None and block._owner is not self:
            raise DiagramError(f"block {name!r} is already in another diagram as {block.name!r}; "
                               "create a new block")
        block.name, block._owner = name, self
        self.blocks[name] = block
        return block

    def _resolve(self, ref, kind: str) -> tuple[str, Port]:
        if isinstance(ref, str):
            bname, dot, pname = ref.partition(".")
            if not dot:
                raise DiagramError(f"{kind} {ref!r} must be written 'block.port'")
        elif isinstance(ref, tuple) and len(ref) == 2:
            bname, pname = ref
            if isinstance(bname, Block):
                bname = bname.name
        else:
            raise DiagramError(f"{kind} {ref!r} must be 'block.port' or (block, 'port')")
        if bname not in self.blocks:
            raise DiagramError(f"{kind} {ref!r}: no block named {bname!r} in the diagram; "
                               f"blocks: {sorted(self.blocks)}")
        blk = self.blocks[bname]
        ports = blk.outputs if kind == "source" else blk.inputs
        for p in ports:
            if p.name == pname:
                return bname, p
        what = "output" if kind == "source" else "input"
        raise DiagramError(f"{kind} {ref!r}: {blk.describe()} has no {what} {pname!r}; "
                           f"{what}s: {[p.name for p in ports]}")

    def connect(self, src, dst, check_units: bool = True) -> None:
        """Wire output ``src`` to input ``dst`` (``"block.port"`` or ``(block, "port")``)."""
        sb, sp = self._resolve(src, "source")
        db, dp = self._resolve(dst, "destination")
        key = (db, dp.name)
        if key in self.connections:
            old = ".".join(self.connections[key])
            raise DiagramError(f"input '{db}.{dp.name}' is driven twice: by '{old}' and by '{sb}.{sp.name}'")
        if sp.size != dp.size:
            raise DiagramError(f"size mismatch: '{sb}.{sp.name}' has size {sp.size} "
                               f"but '{db}.{dp.name}' has size {dp.size}")
        if not compatible(sp.dtype, dp.dtype):
            raise DiagramError(f"type mismatch: '{sb}.{sp.name}' carries {sp.dtype} values "
                               f"but '{db}.{dp.name}' takes {dp.dtype} (blocks.dtypes: text to text, bytes to bytes)")
        if check_units and sp.unit is not None and dp.unit is not None and sp.unit != dp.unit:
            raise DiagramError(f"unit mismatch: '{sb}.{sp.name}' is in {_unit(sp.unit)} "
                               f"but '{db}.{dp.name}' expects {_unit(dp.unit)}")
        self.connections[key] = (sb, sp.name)

    def replace(self, name: str, block: Block, check_units: bool = True) -> Block:
        """Put ``block`` in the place of block ``name``, keeping its wiring (a native plant swapped
        for its FMU, say). Every wired port must exist on ``block`` with the same size (and unit)."""
        if name not in self.blocks:
            raise DiagramError(f"no block named {name!r} to replace; blocks: {sorted(self.blocks)}")
        wired_in = [dp for (db, dp) in self.connections if db == name]
        wired_in += [p for ts in self.exposed_inputs.values() for b, p in ts if b == name]
        wired_out = [sp for (sb, sp) in self.connections.values() if sb == name]
        wired_out += [p for b, p in self.exposed_outputs.values() if b == name]
        old = self.blocks[name]
        if getattr(block, "_owner", None) is not None:
            raise DiagramError(f"{block.describe()} is already in a diagram; create a new block")
        for ports, new_ports, what in ((wired_in, block.inputs, "input"), (wired_out, block.outputs, "output")):
            olds = {p.name: p for p in (old.inputs if what == "input" else old.outputs)}
            news = {p.name: p for p in new_ports}
            for pname in dict.fromkeys(ports):
                if pname not in news:
                    raise DiagramError(f"cannot replace block {name!r} by {block.describe()}: it has no {what} "
                                       f"{pname!r}; {what}s: {list(news)}")
                a, b = olds[pname], news[pname]
                if not compatible(a.dtype, b.dtype):
                    raise DiagramError(f"cannot replace block {name!r}: {what} {pname!r} carries {a.dtype} on "
                                       f"{old.describe()} but {b.dtype} on {block.describe()}")
                if a.size != b.size or (check_units and None not in (a.unit, b.unit) and a.unit != b.unit):
                    raise DiagramError(f"cannot replace block {name!r}: {what} {pname!r} is "
                                       f"[{a.size}] in {_unit(a.unit)} on {old.describe()} but "
                                       f"[{b.size}] in {_unit(b.unit)} on {block.describe()}")
        old.name, old._owner = None, None
        block.name, block._owner = name, self
        self.blocks[name] = block
        return block

    def expose_input(self, name: str, *targets, unit: str | None = None, description: str = "") -> None:
        """Make input ``name`` of this diagram (as a subsystem) feed the ``targets`` inputs."""
        if not targets:
            raise DiagramError(f"exposed input {name!r} needs at least one target")
        resolved = [self._resolve(t, "destination") for t in targets]
        sizes = {p.size for _, p in resolved}
        if len(sizes) != 1:
            raise DiagramError(f"exposed input {name!r}: targets have different sizes {sorted(sizes)}")
        clash = [f"'{b}.{p.name}' ({p.dtype})" for b, p in resolved if not compatible(p.dtype, resolved[0][1].dtype)]
        if clash:
            b0, p0 = resolved[0]
            raise DiagramError(f"exposed input {name!r}: '{b0}.{p0.name}' takes {p0.dtype} values but "
                               f"{', '.join(clash)} another type")
        taken = {t for ts in self.exposed_inputs.values() for t in ts}
        for b, p in resolved:
            if (b, p.name) in self.connections or (b, p.name) in taken:
                raise DiagramError(f"exposed input {name!r}: '{b}.{p.name}' is already connected")
        self.exposed_inputs[name] = [(b, p.name) for b, p in resolved]
        unit = unit if unit is not None else resolved[0][1].unit
        self.set_ports(inputs=[*self.inputs, Port(name, sizes.pop(), unit, description, dtype=resolved[0][1].dtype)])

    def expose_output(self, name: str, source, description: str = "") -> None:
        """Make output ``name`` of this diagram (as a subsystem) carry ``source``."""
        b, p = self._resolve(source, "source")
        self.exposed_outputs[name] = (b, p.name)
        self.set_ports(outputs=[*self.outputs, Port(name, p.size, p.unit, description or p.description,
                                                    dtype=p.dtype)])

    def as_system(self, name: str | None = None):
        """This diagram's equations as one :class:`~blocks.symbolic.SymbolicSystem` (what
        :func:`fmus.export_fmu` exports): see :mod:`diagrams.compose`."""
        from .compose import compose

        return compose(self, flatten(self), name)

    # -- reading ---------------------------------------------------------------
    def __str__(self) -> str:
        flat = flatten(self)
        lines = [f"Diagram {self.name or ''}".rstrip() + f": {len(flat.blocks)} blocks, "
                 f"{len(flat.connections)} connections"]
        for name, blk in flat.blocks.items():
            kind = ("co-simulation" if blk.cosim else "discrete" if blk.sample_time is not None
                    else "continuous" if blk.n_states else "static")
            ts = f", Ts={blk.sample_time:g} s" if blk.sample_time is not None else ""
            lines.append(f"  {name}: {type(blk).__name__} ({kind}{ts}"
                         f"{', %d states' % (blk.n_states or blk.n_dstates) if blk.n_states or blk.n_dstates else ''})")
            for p in blk.inputs:
                src = flat.connections.get((name, p.name))
                frm = f" <- {src[0]}.{src[1]}" if src else " (unconnected)"
                lines.append(f"    in  {p.name}[{p.size}]{_typed(p)} {p.unit or ''}{frm}".replace("  <-", " <-"))
            for p in blk.outputs:
                lines.append(f"    out {p.name}[{p.size}]{_typed(p)} {p.unit or ''}".rstrip())
        return "\n".join(lines)

    def compute_outputs(self, t, x, u):
        raise DiagramError(f"diagram {self.name!r} is a subsystem: it is flattened, not evaluated as a block")


@dataclass
class Flat:
    """A flattened diagram: every block by its full name, and dst -> src wiring.

    ``inner_inputs``/``inner_outputs`` map a subsystem's exposed ports (by the
    subsystem's unprefixed name) to the flat ports they stand for.
    """

    blocks: dict[str, Block]
    connections: dict[tuple[str, str], tuple[str, str]]
    inner_inputs: dict = field(default_factory=dict)
    inner_outputs: dict = field(default_factory=dict)


def flatten(d: Diagram, prefix: str = "") -> Flat:
    """Replace subsystems by their blocks (names ``sub/inner``), rewiring through exposed ports."""
    flat = Flat({}, {})
    for name, blk in d.blocks.items():
        full = prefix + name
        if not isinstance(blk, Diagram):
            flat.blocks[full] = blk
            continue
        sub = flatten(blk, full + "/")
        flat.blocks.update(sub.blocks)
        flat.connections.update(sub.connections)
        for pname, targets in blk.exposed_inputs.items():
            dsts = []
            for b, p in targets:
                dsts.extend(sub.inner_inputs.get((b, p), [(full + "/" + b, p)]))
            flat.inner_inputs[(name, pname)] = dsts
        for pname, (b, p) in blk.exposed_outputs.items():
            flat.inner_outputs[(name, pname)] = sub.inner_outputs.get((b, p), (full + "/" + b, p))
    for (db, dp), (sb, sp) in d.connections.items():
        src = flat.inner_outputs.get((sb, sp), (prefix + sb, sp))
        for dst in flat.inner_inputs.get((db, dp), [(prefix + db, dp)]):
            flat.connections[dst] = src
    return flat


def sccs(nodes, edges: dict) -> list[list]:
    """Strongly connected components (Tarjan, iterative), in reverse topological order."""
    index, low, on, stack, out = {}, {}, set(), [], []
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(edges.get(root, ())))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            for w in it:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(edges.get(w, ()))))
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    out.append(comp)
    return out
