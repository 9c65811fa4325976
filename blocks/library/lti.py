"""python-control's linear systems as blocks.

``StateSpace(control.ss(A, B, C, D))`` is continuous when ``sys.dt == 0``
(``dx/dt = A x + B u``) and discrete with sample time ``sys.dt`` otherwise
(``x[k+1] = A x[k] + B u[k]``); in both ``y = C x + D u``. A
``TransferFunction`` is realised as a state space (``control.tf2ss``).
The output depends directly on the input only where ``D`` is non-zero.

Each row of ``A x + B u`` (and ``C x + D u``) is one running sum in Python floats, left to right over the
x terms then the u terms, as the block's equations (:func:`blocks.symbolic.dynamic.state_space`) add
them: numpy's ``@`` goes through BLAS, whose kernels may fuse multiply-adds and reorder the sums (other
bits on another machine, and other bits than the fused C, which does neither).
"""

from __future__ import annotations

import numpy as np

from ..core import Block, BlockError, Port, as_vector, check_parameter

__all__ = ["StateSpace", "TransferFunction"]


class StateSpace(Block):
    """A (MIMO) linear state-space system from python-control, continuous or discrete."""

    def __init__(self, sys, x0=None, input_unit: str | None = None, output_unit: str | None = None):
        import control

        if isinstance(sys, control.TransferFunction):
            sys = control.tf2ss(_checked_tf(self, sys))
        if not isinstance(sys, control.StateSpace):
            raise BlockError(f"StateSpace: expected a control.StateSpace or TransferFunction, "
                             f"got {type(sys).__name__}")
        if sys.dt is True:
            raise BlockError("StateSpace: a discrete system needs a numeric sample time (sys.dt is True)")
        self.sys = sys
        self.A, self.B, self.C, self.D = (np.asarray(check_parameter(self, k, m, shape=(None, None)))
                                          for k, m in zip("ABCD", (sys.A, sys.B, sys.C, sys.D)))
        n, m, p = self.A.shape[0], self.B.shape[1], self.C.shape[0]
        x0 = 0.0 if x0 is None else check_parameter(self, "x0", x0, shape=None)
        self.x0 = as_vector(x0, n, f"{self.describe()}: x0") if n else np.zeros(0)
        discrete = bool(sys.dt)
        if discrete:
            self.sample_time, self.n_dstates = float(sys.dt), n
        else:
            self.n_states = n
        feed = () if not np.any(self.D) else None
        self.set_ports(inputs=[Port("u", m, input_unit, "input")],
                       outputs=[Port("y", p, output_unit, "output", depends_on=feed)])
        self._has_d = feed is None
        self._ab = [a + b for a, b in zip(self.A.tolist(), self.B.tolist())]  # the rows over (x, u)
        self._cd = [c + d for c, d in zip(self.C.tolist(), self.D.tolist())]
        self._c = self.C.tolist()

    def initial_state(self):
        return self.x0.copy()

    def compute_outputs(self, t, x, u):
        if x is None or len(x) == 0:
            return ([0.0] * len(self._cd) if u is None else _rows(self._cd, u[0]),)
        return (_rows(self._cd, [*x, *u[0]]) if self._has_d else _rows(self._c, x),)

    def derivatives(self, t, x, u):
        return _rows(self._ab, [*x, *u[0]])

    update = derivatives  # x[k+1] = A x[k] + B u[k]

    def as_symbolic(self):
        """Its equations, every entry of A, B, C (and D where non-zero) a parameter, with this block's sums
        (the module docstring)."""
        from ..symbolic.dynamic import state_space
        from ..symbolic.plant import as_identifier

        # the model is named after the class, made an identifier: a subclass's name may hold anything
        return state_space(as_identifier(type(self).__name__), self.A, self.B, self.C, self.D, self.sample_time, list(self.x0),
                           self.inputs[0].unit, self.outputs[0].unit)


class TransferFunction(StateSpace):
    """A transfer function from python-control (``control.tf``), realised as a state space."""

    def __init__(self, sys, x0=None, input_unit: str | None = None, output_unit: str | None = None):
        import control

        if not isinstance(sys, control.TransferFunction):
            raise BlockError(f"TransferFunction: expected a control.TransferFunction, got {type(sys).__name__}")
        super().__init__(control.tf2ss(_checked_tf(self, sys)), x0, input_unit, output_unit)
        self.tf = sys


def _rows(rows, v) -> list[float]:
    """``M v`` for ``M`` given as rows of floats: each entry one running sum of ``M[i][j] v[j]``, j ascending
    (the module docstring)."""
    out = []
    for row in rows:
        acc = row[0] * v[0]
        for a, b in zip(row[1:], v[1:]):
            acc += a * b
        out.append(acc)
    return out


def _checked_tf(block, sys):
    """``sys`` once its numerator and denominator coefficients are finite numbers (else ParameterError)."""
    for name in ("num", "den"):
        for row in getattr(sys, name):
            for coeffs in row:
                check_parameter(block, name, coeffs, shape=(None,))
    return sys
