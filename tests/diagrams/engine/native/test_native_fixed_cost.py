"""What a C-backend run keeps between runs to cost less per call (diagrams.engine.native.program,
diagrams.engine.compile): the prototypes of a library, the log layout, the Python functions of a
wholly fused diagram written only when used. None of it may leak from one run or diagram into another."""

import numpy as np
import pytest
import sympy as sp

from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from diagrams import BlockContractError, Diagram, compile_diagram, simulate
from diagrams.engine.native import find_compiler
from tests.example_diagrams import loop_diagram
from tests.same_results import same

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)

def decay_diagram(rate):
    """x' = -rate x from x = 1 (another equation for each rate: another library)."""
    x = sp.Symbol("x")
    d = Diagram("decay")
    d.add("p", SymbolicBlock(SymbolicPlant("decay", "decay", states=[State(x, 1.0)], outputs=[Output("y", [x])],
                                           derivatives=[-rate * x])))
    return d


def test_libraries_loaded_together_keep_their_own_functions():
    a, b = compile_diagram(decay_diagram(1), 0.01, backend="c"), compile_diagram(decay_diagram(3), 0.01, backend="c")
    a2 = compile_diagram(decay_diagram(1), 0.01, backend="c")
    assert a.native.lib is a2.native.lib and a.native.lib is not b.native.lib
    assert a.native._steps is a2.native._steps and a.native._steps is not b.native._steps
    for compiled, rate in ((a, 1), (b, 3), (a2, 1)):
        r = simulate(compiled, 1.0, 0.01)
        same(r, simulate(decay_diagram(rate), 1.0, 0.01, backend="python"))
        # RK4 of x' = -r x multiplies x by 1 - z + z^2/2 - z^3/6 + z^4/24 (z = r dt) per step
        z = rate * 0.01
        assert r["p.y"][-1, 0] == pytest.approx((1 - z + z * z / 2 - z ** 3 / 6 + z ** 4 / 24) ** 100, rel=1e-12)


def test_a_changed_parameter_reuses_the_functions_with_its_own_values():
    soft, stiff = compile_diagram(loop_diagram(4.0), 1e-3, backend="c"), compile_diagram(loop_diagram(9.0), 1e-3,
                                                                                           backend="c")
    assert soft.native._steps is stiff.native._steps
    r_soft, r_stiff = simulate(soft, 1.0, 1e-3), simulate(stiff, 1.0, 1e-3)
    same(r_soft, simulate(loop_diagram(4.0), 1.0, 1e-3, backend="python"))
    same(r_stiff, simulate(loop_diagram(9.0), 1.0, 1e-3, backend="python"))
    assert not np.allclose(r_soft["m.pos"], r_stiff["m.pos"])


def test_each_run_logs_into_its_own_memory():
    compiled = compile_diagram(loop_diagram(), 1e-3, backend="c")
    first = simulate(compiled, 1.0, 1e-3)
    kept = {n: first[n].copy() for n in first.names}
    second = simulate(compiled, 1.0, 1e-3)  # the same length: the allocator may hand back freed memory only
    third = simulate(compiled, 1.0, 1e-3, signals=["m.pos"])
    same(first, second)
    assert np.array_equal(third["m.pos"], kept["m.pos"])
    for name in first.names:
        assert np.array_equal(first[name], kept[name]) and first[name].flags.c_contiguous
        assert not np.shares_memory(first[name], second[name])
    first["m.pos"][:] = np.nan  # the signals of one result are apart from each other and from its time
    assert np.array_equal(first["m.vel"], kept["m.vel"]) and np.isfinite(first.time).all()


def test_a_wholly_fused_diagram_writes_its_python_only_when_a_run_needs_it():
    compiled = compile_diagram(loop_diagram(), 1e-3, backend="c")
    assert compiled.native.whole and "major" not in vars(compiled)
    r_c = simulate(compiled, 1.0, 1e-3)  # the C loop
    assert "major" not in vars(compiled)
    r_scipy = simulate(compiled, 1.0, 1e-3, solver="RK45")  # SciPy calls the Python functions
    assert "major" in vars(compiled) and "def major" in compiled.source
    same(r_c, simulate(loop_diagram(), 1.0, 1e-3, backend="python"))
    r_py = simulate(loop_diagram(), 1.0, 1e-3, solver="RK45", backend="python")
    assert all(np.allclose(r_scipy[n], r_py[n], rtol=1e-12, atol=1e-12) for n in r_py.names)
    with pytest.raises(AttributeError, match="'Compiled' object has no attribute 'no_such_thing'"):
        compiled.no_such_thing  # noqa: B018


def discrete_pi():
    """A discrete PI on the error: z[k+1] = z[k] + Ts e, F = -(kp e + ki z), Ts = 10 ms."""
    e, z, kp, ki = sp.symbols("e z kp ki")
    return SymbolicPlant("pi", "discrete PI", inputs=[Input("e", [e])], outputs=[Output("F", [-(kp * e + ki * z)])],
                         parameters=[SymbolicParameter(kp, 3.0), SymbolicParameter(ki, 2.0)],
                         discrete_states=[State(z, 0.1)], updates=[z + 0.01 * e], sample_time=0.01)


class TwoValuedPI(SymbolicBlock):
    """Fused as its equations, but its own Python (what the master calls at a sampled block's hits
    outside the C loop) gives two values for its one output."""

    def compute_outputs(self, t, x, u):
        return ([super().compute_outputs(t, x, u)[0][0], 0.0],)


def test_python_written_late_is_still_checked_at_its_first_evaluation():
    compiled = compile_diagram(loop_diagram(law=TwoValuedPI(discrete_pi())), 1e-3, backend="c")
    assert compiled.native.whole
    simulate(compiled, 0.1, 1e-3)  # the C loop evaluates the equations, not the Python
    with pytest.raises(BlockContractError) as info:
        simulate(compiled, 0.1, 1e-3, solver="RK45")
    assert str(info.value) == "TwoValuedPI 'ctrl': compute_outputs() output port 'F': expected size 1, got size 2"
