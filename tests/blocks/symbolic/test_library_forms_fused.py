"""Diagrams of the library's blocks with equations run wholly fused on the C backend, to the bits of the
Python backend (their own blocks): a continuous one of sources, routing, static maps, tables, a PID and
linear systems, on RK4 and on SciPy's adaptive RK45 (the steps, the pulse's edges, the saturation and
the quantizer switch without event functions, as in Python: none of these blocks declares events), and
a sampled one (a discrete PID, white noise, a hold, a delay, a sampled table) whose loop runs in C."""

import control
import numpy as np
import pytest

import blocks as b
from diagrams import Diagram, compile_diagram, simulate
from diagrams.engine.native import find_compiler
from tests.same_results import same

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)


def continuous_diagram():
    d = Diagram("library continuous")
    for name, blk in (("clk", b.Clock()), ("sin", b.Sine(0.8, 3.0, 0.2, 0.1)), ("stp", b.Step(0.3705, 0.0, 1.0)),
                      ("rmp", b.Ramp(0.5, 0.2, -0.1)), ("pls", b.Pulse(0.6, 0.3, 0.4, 0.05)),
                      ("chp", b.Chirp(0.5, 0.2, 3.0, 2.0)), ("mux", b.Mux(5)), ("dmx", b.Demux([2, 1, 2])),
                      ("prod", b.Product("**/", size=2)), ("off", b.Offset([2.0, 3.0], size=2)), ("sum", b.Sum("+-", size=2)),
                      ("sat", b.Saturation(-0.3, 0.4, size=2)), ("q", b.Quantizer(0.05, size=2)),
                      ("int", b.Integrator([0.1, -0.1])), ("split", b.Demux(2)),
                      ("lut", b.Lookup1D([-1, 0, 0.5, 2], [0.3, -0.2, 0.8, 1.0])),
                      ("lut2", b.Lookup2D([-1, 0, 1], [-1, 1], [[0, 1], [2, -1], [0.5, 0.3]])),
                      ("ss", b.StateSpace(control.ss([[-1.0]], [[1.0]], [[0.5]], [[0.1]]))),
                      ("pid", b.PID(2.0, 1.5, 0.2, 0.05, u_min=-1, u_max=1, anti_windup="back-calculation")),
                      ("tf", b.TransferFunction(control.tf([2.0], [1.0, 3.0])))):
        d.add(name, blk)
    for i, s in enumerate(("sin", "stp", "rmp", "pls", "chp")):
        d.connect(f"{s}.y", f"mux.u{i + 1}")
    for src, dst in (("mux.y", "dmx.u"), ("dmx.y1", "prod.u1"), ("dmx.y2", "lut2.u1"), ("dmx.y1", "off.u"),
                     ("off.y", "prod.u3"), ("prod.y", "sum.u1"), ("dmx.y1", "sum.u2"), ("sum.y", "sat.u"),
                     ("sat.y", "q.u"), ("q.y", "int.u"), ("int.y", "split.u"), ("split.y1", "lut.u"),
                     ("int.y", "prod.u2"), ("lut.y", "lut2.u2"), ("lut2.y", "ss.u"), ("clk.y", "pid.r"),
                     ("tf.y", "pid.y"), ("pid.u", "tf.u")):
        d.connect(src, dst)
    return d


def sampled_diagram():
    d = Diagram("library sampled")
    d.add("ref", b.FromArray([0.0, 0.3, 0.8, 1.5], [0.0, 1.0, 0.5, -0.5], sample_time=0.01))
    d.add("pid", b.PID(3.0, 2.0, 0.1, 0.02, u_min=-2, u_max=2, anti_windup="clamping", sample_time=0.01,
                       method="tustin"))
    d.add("noise", b.WhiteNoise(1e-4, 0.01, seed=2**35 + 11, offset=0.005))
    d.add("sum", b.Sum("++"))
    d.add("plant", b.TransferFunction(control.tf([1.0], [0.2, 1.0])))
    d.add("zoh", b.ZeroOrderHold(0.02))
    d.add("delay", b.Delay(0.01, n=2))
    for src, dst in (("ref.y", "pid.r"), ("delay.y", "pid.y"), ("pid.u", "sum.u1"), ("noise.y", "sum.u2"),
                     ("sum.y", "plant.u"), ("plant.y", "zoh.u"), ("zoh.y", "delay.u")):
        d.connect(src, dst)
    return d


@pytest.mark.parametrize("build", [continuous_diagram, sampled_diagram])
def test_a_diagram_of_library_blocks_runs_wholly_fused_to_the_bits_of_python(build):
    d = build()
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.native.whole and sorted(compiled.native.fused) == sorted(compiled.blocks)
    for solver in ("rk4", "RK45"):
        ref = simulate(d, 1.0, 1e-3, solver=solver, backend="python")
        same(ref, simulate(compiled, 1.0, 1e-3, solver=solver))
    signal = "pid.u"
    assert np.ptp(ref[signal]) > 0.1  # the loop moves
