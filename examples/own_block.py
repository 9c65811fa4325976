"""Your own block, written against the block contract and tested alone with ``check_block``.

``Lag`` is a first-order lag (a continuous state); ``Drag`` is static (direct feedthrough).
``check_block`` runs each against its own declarations on random inputs and states; the
``test_*`` functions are what you would put in your own pytest file. ``ForgetfulLag`` leaves out
``depends_on=()``, so its output claims to depend on the input it never reads (a loop through it
would look algebraic): ``check_block`` names the mistake. Finally
``simulate_block`` shows the lag's step response without wiring a diagram.

    python examples/own_block.py          # or: python -m pytest examples/own_block.py
"""

import numpy as np

from blocks import Block, Parameter, Port
from blocks.testing import BlockCheckError, check_block
from diagrams import simulate_block


class Drag(Block):
    """Quadratic drag F = -c v |v| (static: F depends on v now)."""

    c = Parameter(0.5, "kg/m", low=0.0)  # validated when set: Drag(c=-1) is refused
    inputs = (Port("v", 1, "m/s"),)
    outputs = (Port("F", 1, "N"),)

    def __init__(self, c=0.5):
        self.c = c

    def compute_outputs(self, t, x, u):
        v = u[0][0]
        return ([-self.c * v * abs(v)],)


class Lag(Block):
    """x' = (u - x) / tau, y = x: a first-order lag."""

    tau = Parameter(1.0, "s", low=0.0, low_open=True)
    n_states = 1
    inputs = (Port("u", unit="m"),)
    # y is the state: it does not depend on u *now*. Declaring it lets a loop through the lag run
    # without an algebraic loop.
    outputs = (Port("y", unit="m", depends_on=()),)

    def __init__(self, tau=1.0):
        self.tau = tau

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def derivatives(self, t, x, u):
        return [(u[0][0] - x[0]) / self.tau]


class ForgetfulLag(Lag):
    """A mistake: the output port without depends_on=() says y depends on u now; it does not."""

    outputs = (Port("y", unit="m"),)


def test_drag():
    check_block(Drag(c=0.3), inputs={"v": (-20.0, 20.0)})  # the domain of v; default [-1, 1]


def test_lag():
    check_block(Lag(tau=0.5))


def test_a_wrong_declaration_is_found():
    try:
        check_block(ForgetfulLag())
    except BlockCheckError as exc:
        assert any("'y'" in p or " y " in p for p in exc.problems), exc.problems
    else:
        raise AssertionError("check_block missed the undeclared feedthrough")


def main():
    print(check_block(Drag(c=0.3), inputs={"v": (-20.0, 20.0)}))
    print(check_block(Lag(tau=0.5)))
    try:
        check_block(ForgetfulLag())
    except BlockCheckError as exc:
        print("ForgetfulLag refused:", *exc.problems, sep="\n  ")
    res = simulate_block(Lag(tau=0.5), {"u": 1.0}, t_end=3.0, dt=1e-3)
    y = res["y"][:, 0]
    i = int(np.searchsorted(res.time, 0.5))
    print(f"step response at t = tau: {y[i]:.4f} (1 - 1/e = {1 - np.exp(-1):.4f})")


if __name__ == "__main__":
    main()
