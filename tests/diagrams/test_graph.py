"""Wiring checks, ordering, algebraic loops and subsystems: each error's message is checked."""

import numpy as np
import pytest

from blocks import Constant, Delay, Gain, Integrator, Port, Step, Sum, ZeroOrderHold
from blocks.core import Block
from diagrams import AlgebraicLoopError, Diagram, DiagramError, compile_diagram, simulate


class Metres(Block):
    inputs = (Port("u", 1, "m"),)
    outputs = (Port("y", 1, "m"),)

    def compute_outputs(self, t, x, u):
        return (u[0],)


def loop(signs="+-", k=0.5):
    d = Diagram()
    d.add("r", Constant(2.0))
    d.add("s", Sum(signs))
    d.add("k", Gain(k))
    d.connect("r.y", "s.u1")
    d.connect("k.y", "s.u2")
    d.connect("s.y", "k.u")
    return d


def test_unknown_block_and_port():
    d = Diagram()
    d.add("a", Constant(1.0))
    d.add("b", Gain(2.0))
    with pytest.raises(DiagramError, match="no block named 'c' in the diagram; blocks: \\['a', 'b'\\]"):
        d.connect("c.y", "b.u")
    with pytest.raises(DiagramError, match="Constant 'a' has no output 'z'; outputs: \\['y'\\]"):
        d.connect("a.z", "b.u")
    with pytest.raises(DiagramError, match="Gain 'b' has no input 'y'; inputs: \\['u'\\]"):
        d.connect("a.y", "b.y")
    with pytest.raises(DiagramError, match="must be written 'block.port'"):
        d.connect("a", "b.u")


def test_driven_twice_size_and_unit_mismatch():
    d = Diagram()
    d.add("a", Constant(1.0, unit="m"))
    d.add("a2", Constant(1.0, unit="s"))
    d.add("v", Constant([1.0, 2.0]))
    d.add("b", Metres())
    d.connect("a.y", "b.u")
    with pytest.raises(DiagramError, match="input 'b.u' is driven twice: by 'a.y' and by 'a2.y'"):
        d.connect("a2.y", "b.u")
    d2 = Diagram()
    d2.add("v", Constant([1.0, 2.0]))
    d2.add("s", Constant(1.0, unit="s"))
    d2.add("b", Metres())
    with pytest.raises(DiagramError, match="size mismatch: 'v.y' has size 2 but 'b.u' has size 1"):
        d2.connect("v.y", "b.u")
    with pytest.raises(DiagramError, match="unit mismatch: 's.y' is in 's' but 'b.u' expects 'm'"):
        d2.connect("s.y", "b.u")
    d2.connect("s.y", "b.u", check_units=False)  # the user may override


def test_unconnected_inputs_listed():
    d = Diagram()
    d.add("s", Sum("++"))
    with pytest.raises(DiagramError, match="inputs not connected: s.u1, s.u2"):
        simulate(d, 1.0, 0.1)


def test_names_and_reuse():
    d = Diagram()
    g = d.add("g", Gain(1.0))
    with pytest.raises(DiagramError, match="a block named 'g' is already in the diagram"):
        d.add("g", Gain(1.0))
    with pytest.raises(DiagramError, match="block name 'a.b' must be"):
        d.add("a.b", Gain(1.0))
    with pytest.raises(DiagramError, match="already in another diagram"):
        Diagram().add("h", g)


def test_bad_master_arguments():
    d = loop()
    with pytest.raises(DiagramError, match="unknown solver 'rk5'"):
        simulate(d, 1.0, 0.1, solver="rk5")
    with pytest.raises(DiagramError, match="dt = -0.1 must be a positive"):
        simulate(d, 1.0, -0.1)
    with pytest.raises(DiagramError, match="log_interval = 0.15 s must be a positive multiple"):
        simulate(d, 1.0, 0.1, log_interval=0.15)
    with pytest.raises(DiagramError, match="unknown signal\\(s\\) to log: \\['s.z'\\]"):
        simulate(d, 1.0, 0.1, signals=["s.z"])
    d2 = Diagram()
    d2.add("c", Constant(1.0))
    d2.add("z", ZeroOrderHold(0.15))
    d2.connect("c.y", "z.u")
    with pytest.raises(DiagramError, match="sample time of block 'z' = 0.15 s is not a multiple of the master step dt = 0.1 s"):
        simulate(d2, 1.0, 0.1)


def test_solvable_algebraic_loop_matches_closed_form():
    # y = r - k y  =>  y = r / (1 + k)
    res = simulate(loop("+-", 0.5), 1.0, 0.1)
    np.testing.assert_allclose(res["s.y"][:, 0], 2.0 / 1.5, rtol=1e-12)
    c = compile_diagram(loop(), 0.1)
    assert [comp for comp, is_loop in c.components if is_loop] == [["s", "k"]]


def test_algebraic_loop_inside_dynamics():
    # x' = -y, y = x - 0.5 y  =>  y = x / 1.5, x = exp(-t / 1.5)
    d = Diagram()
    d.add("x", Integrator(1.0))
    d.add("s", Sum("+-"))
    d.add("k", Gain(0.5))
    d.add("neg", Gain(-1.0))
    d.connect("x.y", "s.u1"); d.connect("k.y", "s.u2"); d.connect("s.y", "k.u")
    d.connect("s.y", "neg.u"); d.connect("neg.y", "x.u")
    res = simulate(d, 2.0, 0.01)
    np.testing.assert_allclose(res["x.y"][:, 0], np.exp(-res.time / 1.5), rtol=1e-9)


def test_singular_algebraic_loop_refused_with_blocks_named():
    with pytest.raises(AlgebraicLoopError, match="algebraic loop through blocks \\['s', 'k'\\] has no solution at t = 0 s") as e:
        simulate(loop("++", 1.0), 1.0, 0.1)
    assert e.value.blocks == ("s", "k")


def test_loop_through_sampled_block_refused_at_build():
    d = Diagram()
    d.add("s", Sum("+-"))
    d.add("z", ZeroOrderHold(0.1))
    d.add("r", Constant(1.0))
    d.connect("r.y", "s.u1"); d.connect("z.y", "s.u2"); d.connect("s.y", "z.u")
    with pytest.raises(AlgebraicLoopError, match="includes the sampled block\\(s\\) \\['z'\\]"):
        compile_diagram(d, 0.1)
    # a delay has no feedthrough: the same loop with a Delay is fine, y_k = 1 - y_{k-1}
    d = Diagram()
    d.add("s", Sum("+-"))
    d.add("z", Delay(0.1))
    d.add("r", Constant(1.0))
    d.connect("r.y", "s.u1"); d.connect("z.y", "s.u2"); d.connect("s.y", "z.u")
    res = simulate(d, 0.5, 0.1)
    assert res["s.y"][:, 0].tolist() == [1.0, 0.0, 1.0, 0.0, 1.0, 0.0]


def test_evaluation_follows_feedthrough_not_insertion_order():
    d = Diagram()
    d.add("g2", Gain(3.0))
    d.add("g1", Gain(2.0))
    d.add("c", Constant(1.0))
    d.connect("g1.y", "g2.u"); d.connect("c.y", "g1.u")
    assert compile_diagram(d, 0.1).order == ["c", "g1", "g2"]
    assert simulate(d, 0.2, 0.1)["g2.y"][0, 0] == 6.0


def test_subsystem_is_flattened_and_prints():
    inner = Diagram("pi")
    inner.add("kp", Gain(2.0))
    inner.add("i", Integrator(0.0))
    inner.add("s", Sum("++"))
    inner.connect("kp.y", "s.u1"); inner.connect("i.y", "s.u2")
    inner.expose_input("e", "kp.u", "i.u")
    inner.expose_output("u", "s.y")
    outer = Diagram("loop")
    outer.add("r", Step())
    outer.add("c", inner)
    outer.add("k", Gain(1.0))
    outer.connect("r.y", "c.e"); outer.connect("c.u", "k.u")
    res = simulate(outer, 1.0, 0.01)
    # u = 2 e + integral(e) with e = 1
    np.testing.assert_allclose(res["c/s.y"][:, 0], 2.0 + res.time, rtol=1e-12)
    text = str(outer)
    assert "c/kp: Gain (static)" in text and "in  u[1] <- r.y" in text and "c/i: Integrator (continuous, 1 states)" in text
    with pytest.raises(DiagramError, match="exposed input 'x': 'kp.u' is already connected"):
        inner.expose_input("x", "kp.u")


def test_replace_keeps_the_wiring_and_checks_the_new_ports():
    d = Diagram()
    d.add("c", Constant([2.0]))
    old = d.add("g", Gain(3.0))
    d.connect("c.y", "g.u")
    new = d.replace("g", Gain(5.0))
    assert d.blocks["g"] is new and new.name == "g" and old.name is None
    assert simulate(d, 0.1, 0.1)["g.y"][-1, 0] == 10.0
    with pytest.raises(DiagramError, match="no block named 'h' to replace"):
        d.replace("h", Gain(1.0))
    with pytest.raises(DiagramError, match="it has no input 'u'; inputs: \\[\\]"):
        d.replace("g", Constant([1.0]))
    with pytest.raises(DiagramError, match=r"input 'u' is \[1\] in .* but \[2\]"):
        d.replace("g", Gain(1.0, size=2))
    with pytest.raises(DiagramError, match="is already in a diagram"):
        d.replace("g", d.blocks["c"])
