"""Signal routing: join scalar or vector signals into one vector and split them again."""

from __future__ import annotations

from ..core import Block, BlockError, Port

__all__ = ["Mux", "Demux"]


def _sizes(sizes, what):
    if isinstance(sizes, int):
        sizes = [1] * sizes
    sizes = list(sizes)
    if not sizes or any(not isinstance(s, int) or s < 1 for s in sizes):
        raise BlockError(f"{what}: sizes {sizes!r} must be positive integers (or a count)")
    return sizes


class Mux(Block):
    """``y = [u1, u2, ...]``: ``sizes`` is a count of scalar inputs or a list of sizes."""

    def __init__(self, sizes=2):
        sizes = _sizes(sizes, "Mux")
        self.set_ports(inputs=[Port(f"u{i + 1}", s) for i, s in enumerate(sizes)],
                       outputs=[Port("y", sum(sizes))])

    def compute_outputs(self, t, x, u):
        out = []
        for ui in u:
            out.extend(ui)
        return (out,)

    def as_symbolic(self):
        from ..symbolic.library import mux

        return mux([p.size for p in self.inputs])


class Demux(Block):
    """Splits ``u`` into outputs ``y1, y2, ...`` of the given sizes."""

    def __init__(self, sizes=2):
        sizes = _sizes(sizes, "Demux")
        self.cuts = []
        a = 0
        for s in sizes:
            self.cuts.append((a, a + s))
            a += s
        self.set_ports(inputs=[Port("u", a)], outputs=[Port(f"y{i + 1}", s) for i, s in enumerate(sizes)])

    def compute_outputs(self, t, x, u):
        v = u[0]
        return tuple(v[a:b] for a, b in self.cuts)

    def as_symbolic(self):
        from ..symbolic.library import demux

        return demux([p.size for p in self.outputs])
