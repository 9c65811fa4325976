"""A diagram's wiring as Graphviz DOT text (and SVG/PNG/PDF where the ``dot`` program exists)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from .graph import Diagram, flatten

__all__ = ["to_dot", "draw", "check_target", "FORMATS"]

FORMATS = (".dot", ".svg", ".png", ".pdf")  #: what draw() writes


def _q(s: str) -> str:
    return '"' + s.replace('"', r'\"') + '"'


def to_dot(diagram: Diagram) -> str:
    """DOT text: one record node per block (inputs left, outputs right), one edge per connection."""
    flat = flatten(diagram)
    lines = [f"digraph {_q(diagram.name or 'diagram')} {{", "  rankdir=LR;",
             "  node [shape=record, fontname=Helvetica, fontsize=10];", "  edge [fontsize=8];"]
    groups: dict[str, list[str]] = {}
    for name, blk in flat.blocks.items():
        kind = ("CS" if blk.cosim else f"Ts={blk.sample_time:g}s" if blk.sample_time is not None
                else f"{blk.n_states} states" if blk.n_states else "static")
        ins = "|".join(f"<i_{p.name}>{p.name}" for p in blk.inputs)
        outs = "|".join(f"<o_{p.name}>{p.name}" for p in blk.outputs)
        label = f"{{{{{ins}}}|{name.rsplit('/', 1)[-1]}\\n{type(blk).__name__} ({kind})|{{{outs}}}}}"
        groups.setdefault(name.rsplit("/", 1)[0] if "/" in name else "", []).append(
            f"  {_q(name)} [label={_q(label)}];")
    for i, (group, nodes) in enumerate(groups.items()):
        if group:
            lines += [f"  subgraph cluster_{i} {{", f"    label={_q(group)};"] + ["  " + n for n in nodes] + ["  }"]
        else:
            lines += nodes
    for (db, dp), (sb, sp) in flat.connections.items():
        port = flat.blocks[sb].output_port(sp)
        lines.append(f"  {_q(sb)}:{_q('o_' + sp)} -> {_q(db)}:{_q('i_' + dp)} "
                     f"[label={_q(f'{port.size}' + (f' {port.unit}' if port.unit else ''))}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def check_target(path) -> Path:
    """``path`` as a Path if :func:`draw` can write it (by its suffix), else ValueError saying what it can."""
    path = Path(path)
    if path.suffix not in FORMATS:
        raise ValueError(f"cannot draw to {str(path)!r}: the suffix must be one of {', '.join(FORMATS)}")
    return path


def draw(diagram: Diagram, path) -> list[Path]:
    """Write ``path`` as DOT (``.dot``) or, with Graphviz's ``dot`` program, rendered as SVG, PNG or PDF
    (the ``.dot`` beside it is written too). Another suffix is refused before anything is written."""
    path = check_target(path)
    exe = shutil.which("dot")
    if path.suffix != ".dot" and exe is None:
        raise FileNotFoundError(f"rendering {path.suffix} needs Graphviz's 'dot' program (apt-get install graphviz); "
                                f"{path.with_suffix('.dot').name} can be written without it")
    dot_path = path.with_suffix(".dot")
    dot_path.write_text(to_dot(diagram))
    written = [dot_path]
    if path.suffix != ".dot":
        subprocess.run([exe, f"-T{path.suffix[1:]}", str(dot_path), "-o", str(path)], check=True)
        written.append(path)
    return written
