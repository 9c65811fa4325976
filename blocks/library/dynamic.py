"""Elementary dynamic blocks: integrator (continuous), zero-order hold and delay (discrete)."""

from __future__ import annotations

import numpy as np

from ..core import Block, BlockError, Parameter, Port, as_vector, check_parameter

__all__ = ["Integrator", "ZeroOrderHold", "Delay"]


class Integrator(Block):
    """``dx/dt = u, y = x`` with ``x(t0) = x0``."""

    outputs_are_states = True

    def __init__(self, x0=0.0, size: int | None = None):
        x0 = np.atleast_1d(check_parameter(self, "x0", x0, shape=None)).ravel()
        size = x0.size if size is None else check_parameter(self, "size", size, integer=True, low=1)
        self.x0 = as_vector(x0, size, "Integrator: x0")
        self.n_states = size
        self.set_ports(inputs=[Port("u", size)], outputs=[Port("y", size, depends_on=())])

    def initial_state(self):
        return self.x0.copy()

    def compute_outputs(self, t, x, u):
        return (x,)

    def derivatives(self, t, x, u):
        return u[0]

    def as_symbolic(self):
        from ..symbolic.dynamic import integrator

        return integrator(list(self.x0))


class ZeroOrderHold(Block):
    """Samples ``u`` every ``sample_time`` seconds and holds it: ``y(t) = u(t_k)``."""

    sample_time = Parameter(None, "s", low=0.0, low_open=True)

    def __init__(self, sample_time: float, size: int = 1, offset: float = 0.0):
        self.sample_time = check_parameter(self, "sample_time", sample_time)
        self.offset = check_parameter(self, "offset", offset, unit="s")
        size = check_parameter(self, "size", size, integer=True, low=1)
        self.set_ports(inputs=[Port("u", size)], outputs=[Port("y", size)])

    def compute_outputs(self, t, x, u):
        return (u[0],)

    def as_symbolic(self):
        from ..symbolic.dynamic import zero_order_hold

        return zero_order_hold(self.outputs[0].size, self.sample_time, self.offset)


class Delay(Block):
    """``y_k = u_{k-n}``: an n-sample delay at ``sample_time``, starting from ``x0``."""

    sample_time = Parameter(None, "s", low=0.0, low_open=True)

    def __init__(self, sample_time: float, n: int = 1, x0=0.0, size: int = 1):
        if not isinstance(n, int) or n < 1:
            raise BlockError(f"Delay: n = {n!r} must be an integer >= 1")
        self.sample_time = check_parameter(self, "sample_time", sample_time)
        self.n, self.size = n, check_parameter(self, "size", size, integer=True, low=1)
        self.x0 = np.tile(as_vector(check_parameter(self, "x0", x0, shape=None), self.size, "Delay: x0"), n)
        self.n_dstates = n * self.size
        self.set_ports(inputs=[Port("u", self.size)], outputs=[Port("y", self.size, depends_on=())])

    def initial_state(self):
        return self.x0.copy()

    def compute_outputs(self, t, x, u):
        return (x[: self.size],)

    def update(self, t, xd, u):
        return [*xd[self.size:], *u[0]]

    def as_symbolic(self):
        from ..symbolic.dynamic import delay

        return delay(self.n, self.size, self.sample_time, list(self.x0))
