"""Models replicated from one (``blocks.symbolic.replicate``) fused as a C loop over the copies:
the same results as the written-out copies and as the Python backend, a C text that does not
grow with the number of copies."""


import numpy as np
import pytest
import sympy as sp

from blocks import Block, Port
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant, replicate
from blocks.symbolic.replicate import STATES
from diagrams import Diagram, compile_diagram, simulate
from diagrams.engine.native import find_compiler
from tests.same_results import same

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)


def one_oscillator():
    """A forced pendulum-like oscillator: states q, qd; input f; outputs pos (q) and w (sin(q) qd)."""
    pos, vel, f = sp.symbols("q qd force", real=True)
    k, c = sp.symbols("k c", positive=True)
    return SymbolicPlant("osc", "a forced nonlinear oscillator",
                         states=[State(pos, 0.0, "m"), State(vel, 0.0, "m/s")], inputs=[Input("f", f)],
                         outputs=[Output("pos", pos, "m"), Output("w", sp.sin(pos) * vel)],
                         parameters=[SymbolicParameter(k, 2.0), SymbolicParameter(c, 0.3)],
                         derivatives=[vel, -k * sp.sin(pos) - c * vel + f])


def one_pi(ts=0.01):
    """A sampled PI law on e = r - y: discrete state integ; inputs y, r; output u."""
    integ, y, r = sp.symbols("integ y_in r_in", real=True)
    kp, ki = sp.symbols("kp ki", positive=True)
    e = r - y
    return SymbolicPlant("pi", "a sampled PI law", inputs=[Input("y", y), Input("r", r)],
                         outputs=[Output("u", sp.Max(-3, sp.Min(3, kp * e + ki * integ)))],
                         parameters=[SymbolicParameter(kp, 4.0), SymbolicParameter(ki, 1.5)],
                         discrete_states=[State(integ, 0.0)], updates=[integ + ts * e], sample_time=ts)


class Targets(Block):
    """A Python block: the copies' set points, one per copy, moving in time."""

    def __init__(self, n):
        self.n = n
        self.set_ports(outputs=[Port("r", n, depends_on=())])

    def compute_outputs(self, t, x, u):
        return (np.sin(0.5 * t + np.arange(self.n)),)


def loop_of(n, loop, targets="python", period=None):
    d = Diagram("copies")
    plant = replicate(one_oscillator(), n, groups={STATES: (1, 1)}, loop=loop)
    x0 = np.linspace(-1.0, 1.0, 2 * n)
    d.add("plant", SymbolicBlock(plant, x0, k=2.5))
    if targets == "python":
        d.add("ref", Targets(n))
    else:  # a symbolic source: the whole diagram fuses
        tt = sp.Symbol("time", real=True)
        src = SymbolicPlant("ref1", "a set point", outputs=[Output("r", [sp.sin(0.5 * tt)])], time=tt)
        d.add("ref", SymbolicBlock(replicate(src, n, loop=loop)))
    if period is None:
        d.add("law", SymbolicBlock(replicate(_continuous_pi(), n, loop=loop)))
    else:
        d.add("law", SymbolicBlock(replicate(one_pi(period), n, loop=loop), ki=2.0))
    d.connect("plant.pos", "law.y")
    d.connect("ref.r", "law.r")
    d.connect("law.u", "plant.f")
    return d


def _continuous_pi():
    y, r = sp.symbols("y_in r_in", real=True)
    kp = sp.Symbol("kp", positive=True)
    return SymbolicPlant("p", "a proportional law", inputs=[Input("y", y), Input("r", r)],
                         outputs=[Output("u", sp.tanh(kp * (r - y)))], parameters=[SymbolicParameter(kp, 4.0)])


@pytest.mark.parametrize("targets", ["python", "symbolic"])
@pytest.mark.parametrize("period", [None, 0.01])
def test_a_loop_over_copies_is_the_python_backend_and_the_written_out_copies(targets, period):
    n = 7
    looped = loop_of(n, True, targets, period)
    compiled = compile_diagram(looped, 1e-3, backend="c")
    assert "for (long rep = 0; rep < 7; rep++)" in compiled.native.source.text
    r_c = simulate(compiled, 2.0, 1e-3)
    same(simulate(looped, 2.0, 1e-3, backend="python"), r_c, rel=1e-13)
    written = compile_diagram(loop_of(n, False, targets, period), 1e-3, backend="c")
    assert "for (long rep" not in written.native.source.text
    same(simulate(written, 2.0, 1e-3), r_c, rel=1e-13)
    assert r_c["plant.pos"].shape == (len(r_c.time), n)
    assert np.ptp(r_c["plant.pos"][:, 0]) > 0.1  # it moves


def test_the_c_text_of_a_loop_does_not_grow_with_the_copies():
    sizes = {n: len(compile_diagram(loop_of(n, True, "symbolic", 0.01), 1e-3, backend="c").native.source.text)
             for n in (3, 300)}
    assert abs(sizes[300] - sizes[3]) < 100  # only the loop bounds and offsets change
    written = len(compile_diagram(loop_of(30, False, "symbolic", 0.01), 1e-3, backend="c").native.source.text)
    assert written > 2 * sizes[3]  # written out, the text grows with the copies
