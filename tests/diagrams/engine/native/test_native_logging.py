"""The C backend's logging and in-process caches: signals logged by C straight into their result
arrays (a selection, progress, a failure), the mixed path in array mode, and the fused C text
reused for a diagram of the same structure (only for the same structure)."""

import math

import numpy as np
import pytest
import sympy as sp

from blocks import Block, Constant, Gain, Port, Sum
from blocks.symbolic import Output, State, SymbolicBlock, SymbolicPlant
from diagrams import Diagram, SimulationError, compile_diagram, simulate
from diagrams.engine.compile import ARRAY_MODE_STATES
from diagrams.engine.native import find_compiler, source
from tests.example_plants import oscillator, saturated_law
from tests.same_results import same

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)

x = sp.Symbol("x")

OSC, PD = oscillator(), saturated_law()  # models are objects built once (as the library's are, by functools.cache)


def loop_diagram(k_value=4.0, swapped=False, models=(OSC, PD)):
    """The oscillator under the law of the error to a constant reference; ``swapped``: the error's
    inputs swapped (the same blocks, another wiring)."""
    d = Diagram("loop")
    d.add("m", SymbolicBlock(models[0], k=k_value))
    d.add("ctrl", SymbolicBlock(models[1]))
    d.add("ref", Constant(0.25))
    d.add("err", Sum("+-"))
    d.connect("m.pos" if not swapped else "ref.y", "err.u1")
    d.connect("ref.y" if not swapped else "m.pos", "err.u2")
    d.connect("err.y", "ctrl.e")
    d.connect("ctrl.F", "m.F")
    return d


def test_a_selection_of_signals_is_logged_alone_and_as_in_python():
    d = loop_diagram()
    r_py = simulate(d, 1.5, 1e-3, signals=["ctrl.F", "m.pos"], backend="python")
    r_c = simulate(d, 1.5, 1e-3, signals=["ctrl.F", "m.pos"], backend="c")
    assert r_c.names == r_py.names and sorted(r_c.names) == ["ctrl.F", "m.pos"]
    same(r_py, r_c)
    assert all(r_c[n].flags.c_contiguous and r_c[n].shape == (1501, 1) for n in r_c.names)


def test_progress_moves_through_the_c_loop_and_changes_nothing():
    d = loop_diagram()
    calls = []
    r_watched = simulate(d, 2.0, 1e-3, backend="c", progress=lambda t, t_end: calls.append((t, t_end)))
    same(simulate(d, 2.0, 1e-3, backend="c"), r_watched)
    times = [t for t, _ in calls]
    assert 50 <= len(calls) <= 102 and times == sorted(times)
    assert calls[-1] == (2.0, 2.0) and all(t_end == 2.0 for _, t_end in calls)


def test_a_failure_names_the_signal_with_the_c_rows_kept_for_a_selection():
    """The C rows (one block) and the failing point the master appends (one row) are joined."""
    d = Diagram("blow")
    d.add("b", SymbolicBlock(SymbolicPlant("blow", "dx/dt = x^2", states=[State(x, 1.0)], outputs=[Output("y", [x])],
                                           derivatives=[x ** 2])))
    d.add("g", Gain(2.0))
    d.connect("b.y", "g.u")
    # (the signals kept are those searched: g.y is named)
    with pytest.raises(SimulationError, match=r"non-finite value in signal 'g.y' at t = 1.03 s \(block 'g', port "
                                              r"'y'\); result kept up to t = 1.02 s"):
        simulate(d, 2.0, 1e-2, signals=["g.y"], backend="c")
    with pytest.raises(SimulationError) as info:
        simulate(d, 2.0, 1e-2, signals=["g.y"], backend="c")
    r = info.value.result
    assert r.names == ["g.y"] and len(r.time) == len(r["g.y"]) == 103 and r.time[-1] == pytest.approx(1.02)
    with np.errstate(over="ignore"):
        xs = [1.0]  # the RK4 steps of dx/dt = x^2 as the C loop takes them
        for _ in range(102):
            h, xk = 1e-2, xs[-1]
            k1 = xk * xk
            k2 = (xk + 0.5 * h * k1) ** 2
            k3 = (xk + 0.5 * h * k2) ** 2
            k4 = (xk + h * k3) ** 2
            xs.append(xk + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4))
    assert np.array_equal(r["g.y"][:, 0], 2.0 * np.array(xs))


class HalfWithCos(Block):
    """A Python block (no equations) reading a fused block's output."""
    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        return ([-0.5 * u[0][0] + 0.01 * math.cos(t)],)


def test_the_mixed_path_in_array_mode_is_bitwise_python():
    n = ARRAY_MODE_STATES // 2 + 1  # oscillators of 2 states: the state is a numpy array
    d = Diagram("many")
    for i in range(n):
        d.add(f"m{i}", SymbolicBlock(oscillator(), k=1.0 + i))
        d.add(f"p{i}", HalfWithCos())
        d.connect(f"m{i}.pos", f"p{i}.u")
        d.connect(f"p{i}.y", f"m{i}.F")
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.array_mode and compiled.backend == "c" and not compiled.native.whole
    assert sorted(compiled.native.fused) == sorted(f"m{i}" for i in range(n))
    r_c = simulate(compiled, 1.0, 1e-3)
    same(simulate(d, 1.0, 1e-3, backend="python"), r_c)
    assert not np.allclose(r_c["m0.pos"], r_c["m1.pos"])  # the gains differ


def test_the_fused_text_is_reused_for_the_same_structure_only():
    source._TEXTS.clear()
    first = compile_diagram(loop_diagram(4.0), 1e-3, backend="c").native.source
    again = compile_diagram(loop_diagram(9.0), 1e-3, backend="c").native.source  # values are not structure
    assert again.structure() == first.structure() and again.text is first.text
    swapped = compile_diagram(loop_diagram(swapped=True), 1e-3, backend="c").native.source
    assert swapped.structure() != first.structure() and swapped.text != first.text
    other = compile_diagram(loop_diagram(4.0, models=(oscillator(), saturated_law())), 1e-3, backend="c").native.source
    # equal equations in other model objects: another key (models are keys by identity), the same text
    assert other.structure() != first.structure() and other.text == first.text
    source._TEXTS.clear()
    assert compile_diagram(loop_diagram(4.0), 1e-3, backend="c").native.source.text == first.text  # printed anew
    d = loop_diagram(swapped=True)
    same(simulate(d, 1.0, 1e-3, backend="python"), simulate(d, 1.0, 1e-3, backend="c"))
