"""The block catalogue (``python -m diagrams blocks [NAME]``), generated from the classes themselves.

Every :class:`~blocks.core.Block` class that :mod:`blocks` exports is listed. A class that can be built
with its default arguments is described from that instance (its ports as built, their sizes, units and
direct feedthrough); one that needs arguments (a function, a system, a sample time) is described from
its class: its signature, its declared :class:`~blocks.core.Parameter` s and its docstring, and the
catalogue says so. A block built says whether it gives its equations (``as_symbolic()``: the C backend
fuses it, ``fmus.export_fmu`` exports it) or runs in Python only. Nothing here is written by hand, so it cannot drift from the code.
"""

from __future__ import annotations

import difflib
import inspect
from dataclasses import dataclass, field

import blocks
from blocks.core import Block, Parameter

__all__ = ["Entry", "entries", "entry", "format_list", "format_block", "CatalogueError"]


class CatalogueError(ValueError):
    """An unknown block name (the message lists the near ones)."""


@dataclass
class Entry:
    """One block class: ``source`` is ``"instance"`` (built with its default arguments) or ``"class"``
    (needs the arguments in ``needs``); ``ports`` rows are ``(direction, name, size, unit, feedthrough,
    description)``, sizes as built (``None`` from the class: they depend on the arguments)."""

    name: str
    cls: type
    line: str
    source: str
    needs: list = field(default_factory=list)
    ports: list = field(default_factory=list)
    parameters: list = field(default_factory=list)  # (name, default, unit, range, doc)
    arguments: list = field(default_factory=list)   # (name, default) of the constructor
    kind: str = ""
    equations: bool | None = None  # as built: gives its equations (as_symbolic); None from the class


def block_classes() -> dict[str, type]:
    """The Block classes :mod:`blocks` exports, by name."""
    return {n: c for n in blocks.__all__ if isinstance(c := getattr(blocks, n), type)
            and issubclass(c, Block) and c is not Block}


def _range(p: Parameter) -> str:
    lo = "" if p.low is None else f"{'>' if p.low_open else '>='} {p.low:g}"
    hi = "" if p.high is None else f"{'<' if p.high_open else '<='} {p.high:g}"
    return ", ".join(s for s in (lo, hi) if s) or "any"


def _kind(b) -> str:
    if b.cosim:
        return "co-simulation"
    if b.hybrid:
        return "hybrid (events)"
    if b.sample_time is not None:
        return f"discrete (Ts = {b.sample_time:g} s)"
    if b.n_states:
        return f"continuous ({b.n_states} state{'s' if b.n_states > 1 else ''})"
    return "static" if b.inputs else "source"


def _describe(name: str, cls: type) -> Entry:
    doc = inspect.getdoc(cls) or ""
    line = doc.strip().split("\n\n")[0].replace("\n", " ")
    line = line if len(line) <= 110 else line[:109].rstrip() + "…"
    sig = inspect.signature(cls.__init__)
    args = [(k, v.default) for k, v in list(sig.parameters.items())[1:]
            if v.kind not in (v.VAR_POSITIONAL, v.VAR_KEYWORD)]
    needs = [k for k, d in args if d is inspect.Parameter.empty]
    e = Entry(name, cls, line, "class", needs, arguments=[(k, d) for k, d in args if d is not inspect.Parameter.empty])
    for pname, p in cls.parameters().items():
        e.parameters.append((pname, p.default, p.unit, _range(p), p.doc))
    block = None
    if not needs:
        try:
            block = cls()
        except Exception:  # noqa: BLE001 - a class whose defaults do not build is described from its class
            block = None
    if block is not None:
        e.source, e.kind, e.equations = "instance", _kind(block), block.as_symbolic() is not None
        for p in block.inputs:
            e.ports.append(("in", p.name, p.size, p.unit, "", p.description))
        for p in block.outputs:
            deps = block.output_dependencies(p.name)
            e.ports.append(("out", p.name, p.size, p.unit,
                            ("depends on " + ", ".join(deps)) if deps else "no direct feedthrough", p.description))
    else:
        for what, ports in (("in", cls.inputs), ("out", cls.outputs)):
            for p in ports:  # ports declared on the class, if any
                e.ports.append((what, p.name, p.size, p.unit, "", p.description))
    return e


def entries() -> list[Entry]:
    """Every exported block class, in alphabetical order."""
    return [_describe(n, c) for n, c in sorted(block_classes().items())]


def entry(name: str) -> Entry:
    classes = block_classes()
    if name not in classes:
        near = difflib.get_close_matches(name, list(classes), n=3, cutoff=0.5) or sorted(
            n for n in classes if n.lower() == name.lower())
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        raise CatalogueError(f"no block named {name!r} in the library{hint} (python -m diagrams blocks lists them)")
    return _describe(name, classes[name])


def _unit(u) -> str:
    return "-" if u is None else u


def _port_rows(e: Entry, full: bool) -> list[str]:
    rows = []
    for what, pname, size, unit, feed, desc in e.ports:
        text = f"    {what:3s} {pname}[{size}] {_unit(unit)}" + (f"  {feed}" if feed else "")
        rows.append(text + (f"  - {desc}" if full and desc else ""))
    return rows


def _parameter_rows(e: Entry, full: bool) -> list[str]:
    rows = []
    for pname, default, unit, rng, doc in e.parameters:
        text = f"    {pname} = {default!r} {_unit(unit)}, {rng}"
        rows.append(text + (f"  - {doc}" if full and doc else ""))
    return rows


def _source_line(e: Entry) -> str:
    if e.source == "instance":
        law = "equations: fuses into C, exports as an FMU" if e.equations else "Python only"
        return f"({e.kind}; {law}; ports as built with the default arguments)"
    return f"(described from its class: it needs {', '.join(e.needs) or 'other arguments'}; ports depend on them)"


def format_list() -> str:
    """Every block: its line, ports (name[size] unit, feedthrough) and parameters (default, unit, range)."""
    out = []
    es = entries()
    for e in es:
        out.append(f"{e.name}: {e.line}")
        out.append(f"    {_source_line(e)}")
        out += _port_rows(e, False)
        out += _parameter_rows(e, False)
        declared = {p[0] for p in e.parameters}
        rest = [f"{k}={d!r}" for k, d in e.arguments if k not in declared]
        if rest or e.needs:
            out.append("    arguments: " + ", ".join(e.needs + rest))
        out.append("")
    out.append(f"{len(es)} blocks; python -m diagrams blocks NAME shows one in full")
    return "\n".join(out)


def format_block(name: str) -> str:
    """One block in full: its signature, whole docstring, ports with descriptions, parameters with their doc."""
    e = entry(name)
    sig = inspect.signature(e.cls.__init__)
    text = str(sig).replace("(self, ", "(").replace("(self)", "()")
    out = [f"{e.name}{text}", f"  from blocks import {e.name}    ({e.cls.__module__})", "",
           inspect.getdoc(e.cls) or "(no docstring)", "", _source_line(e)]
    if e.ports:
        out += ["ports:"] + _port_rows(e, True)
    if e.parameters:
        out += ["parameters (validated when set):"] + _parameter_rows(e, True)
    declared = {p[0] for p in e.parameters}
    rest = [(k, d) for k, d in e.arguments if k not in declared]
    if rest or e.needs:
        out += ["arguments:"] + [f"    {k} (required)" for k in e.needs] + [f"    {k} = {d!r}" for k, d in rest]
    return "\n".join(out)
