"""A math-function block: any Python function of the inputs, with declared ports."""

from __future__ import annotations

from ..core import Block, BlockError, Port

__all__ = ["Function"]


class Function(Block):
    """``y = fn(u)``: ``Function(lambda u: [u[0] ** 2])``, or several ports:
    ``Function(lambda a, b: ([a[0] * b[0]],), inputs=[Port("a"), Port("b")], outputs=[Port("y", unit="W")])``.

    ``fn`` is called with one sequence of floats per input port (in order) and returns the output's
    value (one output) or a tuple of one value per output port. Ports are :class:`~blocks.core.Port`
    or names (scalar, no unit); default one scalar input ``u`` and one scalar output ``y``. Every output
    depends directly on every input unless its port says otherwise (``depends_on``). No states;
    ``fn`` must be pure (a function of its arguments only): the master calls it at every solver stage.
    """

    def __init__(self, fn, inputs=("u",), outputs=("y",)):
        if not callable(fn):
            raise BlockError(f"{self.describe()}: fn = {fn!r} is not callable")
        self.fn = fn
        self.set_ports(inputs=[p if isinstance(p, Port) else Port(p) for p in inputs],
                       outputs=[p if isinstance(p, Port) else Port(p) for p in outputs])
        if not self.outputs:
            raise BlockError(f"{self.describe()}: needs at least one output port")
        self._single = len(self.outputs) == 1

    def compute_outputs(self, t, x, u):
        y = self.fn(*u) if u is not None else self.fn()
        return (y,) if self._single else tuple(y)
