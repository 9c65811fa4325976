"""Static arithmetic blocks: gain, offset, sum, product, saturation (direct feedthrough)."""

from __future__ import annotations

import numpy as np

from ..core import Block, BlockError, Port, as_vector, check_parameter

__all__ = ["Gain", "Offset", "Sum", "Product", "Saturation"]


class Gain(Block):
    """``y = k u``: ``k`` a scalar (then ``size`` sets the port size) or a matrix (p x m)."""

    def __init__(self, k=1.0, size: int = 1):
        k = np.asarray(check_parameter(self, "k", k, shape=None))
        size = check_parameter(self, "size", size, integer=True, low=1)
        if k.ndim == 0:
            self.k, self.matrix = float(k), None
            m = p = size
        elif k.ndim == 2:
            self.k, self.matrix = None, k
            p, m = k.shape
        else:
            raise BlockError(f"Gain: k must be a scalar or a matrix, got shape {k.shape}")
        self.set_ports(inputs=[Port("u", m)], outputs=[Port("y", p)])

    def compute_outputs(self, t, x, u):
        if self.matrix is not None:
            return (self.matrix @ u[0],)
        k = self.k
        return ([k * v for v in u[0]],)

    def as_symbolic(self):
        from ..symbolic.library import gain

        return gain(self.output_port("y").size, self.k) if self.matrix is None else None


class Offset(Block):
    """``y = u + b``: ``b`` a scalar or a vector of ``size`` (a bias; with :class:`Gain`, the ``y = k u + b`` of an
    SSP ``LinearTransformation`` or a unit conversion such as degC -> K).

    Ports: input ``u`` [size], output ``y`` [size] (depends on ``u``); no units: it carries whatever it is given.
    No states.
    """

    def __init__(self, b=0.0, size: int = 1):
        size = check_parameter(self, "size", size, integer=True, low=1)
        self.b = as_vector(check_parameter(self, "b", b, shape=None), size, "Offset: b").tolist()
        self.set_ports(inputs=[Port("u", size, None, "signal")],
                       outputs=[Port("y", size, None, "u + b")])

    def compute_outputs(self, t, x, u):
        return ([v + b for v, b in zip(u[0], self.b)],)

    def as_symbolic(self):
        from ..symbolic.library import offset

        return offset(self.b)


class Sum(Block):
    """``y = s1 u1 + s2 u2 + ...`` with signs given as a string such as ``"+-"``."""

    def __init__(self, signs: str = "++", size: int = 1):
        if not signs or set(signs) - {"+", "-"}:
            raise BlockError(f"Sum: signs {signs!r} must be a non-empty string of '+' and '-'")
        size = check_parameter(self, "size", size, integer=True, low=1)
        self.signs = [1.0 if s == "+" else -1.0 for s in signs]
        self.set_ports(inputs=[Port(f"u{i + 1}", size) for i in range(len(signs))],
                       outputs=[Port("y", size)])
        if signs == "+-":
            self.compute_outputs = self._difference

    def _difference(self, t, x, u):
        return ([a - b for a, b in zip(u[0], u[1])],)

    def compute_outputs(self, t, x, u):
        acc = [s * v for v in u[0]] if (s := self.signs[0]) != 1.0 else list(u[0])
        for s, ui in zip(self.signs[1:], u[1:]):
            acc = [a + s * v for a, v in zip(acc, ui)]
        return (acc,)

    def as_symbolic(self):
        from ..symbolic.library import signed_sum

        return signed_sum(self.signs, self.output_port("y").size)


class Product(Block):
    """Element-wise product (and quotient) of the inputs: ops such as ``"**/"``."""

    def __init__(self, ops: str = "**", size: int = 1):
        if not ops or set(ops) - {"*", "/"}:
            raise BlockError(f"Product: ops {ops!r} must be a non-empty string of '*' and '/'")
        size = check_parameter(self, "size", size, integer=True, low=1)
        self.ops = ops
        self.set_ports(inputs=[Port(f"u{i + 1}", size) for i in range(len(ops))],
                       outputs=[Port("y", size)])

    def compute_outputs(self, t, x, u):
        acc = [1.0] * self.outputs[0].size
        for op, ui in zip(self.ops, u):
            acc = [a * v for a, v in zip(acc, ui)] if op == "*" else [a / v for a, v in zip(acc, ui)]
        return (acc,)

    def as_symbolic(self):
        from ..symbolic.library import product

        return product(self.ops, self.outputs[0].size)


class Saturation(Block):
    """``y = min(max(u, lower), upper)`` element-wise."""

    def __init__(self, lower=-1.0, upper=1.0, size: int = 1):
        size = check_parameter(self, "size", size, integer=True, low=1)
        lo = as_vector(check_parameter(self, "lower", lower, shape=None), size, "Saturation: lower")
        hi = as_vector(check_parameter(self, "upper", upper, shape=None), size, "Saturation: upper")
        if np.any(lo > hi):
            raise BlockError(f"Saturation: lower {lo.tolist()} exceeds upper {hi.tolist()}")
        self.lower, self.upper = lo.tolist(), hi.tolist()
        self.set_ports(inputs=[Port("u", size)], outputs=[Port("y", size)])

    def compute_outputs(self, t, x, u):
        return ([min(max(v, a), b) for v, a, b in zip(u[0], self.lower, self.upper)],)

    def as_symbolic(self):
        from ..symbolic.library import saturation

        return saturation(self.lower, self.upper)
