"""The C backend: symbolic blocks fused into generated C, against the Python backend."""

import math
import warnings

import numpy as np
import pytest
import sympy as sp

from blocks import Block, Constant, Gain, Port, Sum
from blocks.symbolic import Input, Output, State, SymbolicBlock, SymbolicParameter, SymbolicPlant
from diagrams import Diagram, DiagramError, SimulationError, compile_diagram, simulate
from diagrams.engine import backend as backend_module
from diagrams.engine.backend import NativeBackendWarning
from diagrams.engine.native import find_compiler
from tests.example_diagrams import loop_diagram, tracking_diagram
from tests.example_plants import oscillator, saturated_law
from tests.same_results import same

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)

x, u = sp.symbols("x u")


@pytest.mark.parametrize("solver", ["rk4", "euler"])
def test_a_wholly_fused_diagram_runs_in_c_to_the_bit(solver):
    d = loop_diagram()
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.backend == "c" and compiled.native.whole
    assert sorted(compiled.native.fused) == ["ctrl", "err", "m", "ref"]
    same(simulate(d, 3.0, 1e-3, solver=solver), simulate(compiled, 3.0, 1e-3, solver=solver))


def test_log_interval_and_a_shortened_last_step_as_in_python():
    d = loop_diagram()
    r_py = simulate(d, 2.0005, 1e-3, log_interval=0.01)
    r_c = simulate(d, 2.0005, 1e-3, log_interval=0.01, backend="c")
    assert r_c.time[-1] == 2.0005 and r_c.time[-2] == pytest.approx(2.0)
    same(r_py, r_c)


class PyGain(Block):
    """A Python block (no equations) between fused ones."""
    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        return ([0.5 * u[0][0] + 0.01 * math.cos(t)],)


def test_mixed_diagram_calls_the_fused_runs_around_a_python_block():
    d2 = Diagram("mixed")
    d2.add("m", SymbolicBlock(oscillator()))
    d2.add("ctrl", SymbolicBlock(saturated_law()))
    d2.add("py", PyGain())
    d2.add("g", Gain(2.0))
    d2.connect("m.pos", "g.u")
    d2.connect("g.y", "ctrl.e")
    d2.connect("ctrl.F", "py.u")
    d2.connect("py.y", "m.F")
    compiled = compile_diagram(d2, 1e-3, backend="c")
    assert compiled.backend == "c" and not compiled.native.whole
    assert len(compiled.native.source.runs) == 1 and "py" not in compiled.native.fused
    for solver in ("rk4", "RK45"):
        same(simulate(d2, 2.0, 1e-3, solver=solver), simulate(compiled, 2.0, 1e-3, solver=solver),
             rel=0.0 if solver == "rk4" else 1e-12)


def test_a_parameter_change_reuses_the_library_and_changes_the_result(tmp_path, monkeypatch):
    monkeypatch.setenv("DIAGRAMS_CACHE", str(tmp_path))
    from diagrams.engine.native import compiler
    monkeypatch.setattr(compiler, "_LOADED", {})
    first = compile_diagram(loop_diagram(4.0), 1e-3, backend="c")
    second = compile_diagram(loop_diagram(9.0), 1e-3, backend="c")
    assert first.native.built and not second.native.built
    assert len(list(tmp_path.glob("*.so"))) == 1
    r4, r9 = simulate(first, 1.0, 1e-3), simulate(second, 1.0, 1e-3)
    same(r9, simulate(loop_diagram(9.0), 1.0, 1e-3))
    assert not np.allclose(r4["m.pos"], r9["m.pos"])
    changed = Diagram("changed")
    changed.add("m", SymbolicBlock(SymbolicPlant("osc", "stiffer", states=[State(x, 1.0)], outputs=[Output("pos", [x])],
                                                 derivatives=[-2 * x])))
    assert compile_diagram(changed, 1e-3, backend="c").native.built  # another equation: another library


def test_a_non_finite_state_is_named_with_the_result_kept():
    blow = SymbolicPlant("blow", "dx/dt = x^2", states=[State(x, 1.0)], outputs=[Output("y", [x])],
                         derivatives=[x ** 2])
    d = Diagram("blow")
    d.add("b", SymbolicBlock(blow))
    errors = {}
    for be in ("python", "c"):
        with pytest.raises(SimulationError) as info:
            simulate(d, 2.0, 1e-2, backend=be)
        errors[be] = info.value
    # x^2 is the product x*x on both backends (Python's x**2, libm's pow, raised OverflowError where C
    # gave inf): both name the signal and the port and keep the result before it
    for be in ("python", "c"):
        assert str(errors[be]) == ("non-finite value in signal 'b.y' at t = 1.03 s (block 'b', port 'y'); "
                                   "result kept up to t = 1.02 s")
    r_py, r_c = errors["python"].result, errors["c"].result
    n = len(r_py.time)
    assert np.array_equal(r_py["b.y"], r_c["b.y"][:n]) and r_c.time[-1] == pytest.approx(1.02)


def test_no_compiler_auto_falls_back_with_one_notice_and_c_refuses(monkeypatch):
    monkeypatch.setenv("DIAGRAMS_CC", "no-such-compiler")
    monkeypatch.setattr(backend_module, "_warned", False)
    with pytest.warns(NativeBackendWarning, match=r"C backend unavailable \(\$DIAGRAMS_CC = 'no-such-compiler' is "
                                                  r"not a program on the PATH\): running the diagram in Python"):
        r = simulate(loop_diagram(), 1.0, 1e-3, backend="auto")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert compile_diagram(loop_diagram(), 1e-3, backend="auto").backend == "python"  # said once
    monkeypatch.delenv("DIAGRAMS_CC")
    same(r, simulate(loop_diagram(), 1.0, 1e-3, backend="c"))
    monkeypatch.setenv("DIAGRAMS_CC", "no-such-compiler")
    with pytest.raises(DiagramError, match="backend 'c': \\$DIAGRAMS_CC = 'no-such-compiler' is not a program"):
        compile_diagram(loop_diagram(), 1e-3, backend="c")


def test_unknown_backend_is_refused():
    with pytest.raises(DiagramError, match="unknown backend 'fortran'; choose one of auto, c, python"):
        simulate(loop_diagram(), 1.0, 1e-3, backend="fortran")


def test_sampled_and_python_blocks_stay_in_python():
    acc = SymbolicPlant("acc", "x[k+1] = x[k] + u", inputs=[Input("u", [u])], outputs=[Output("y", [x])],
                        discrete_states=[State(x, 0.0)], updates=[x + u], sample_time=0.01)
    d = Diagram("sampled")
    d.add("one", Constant(1.0))
    d.add("acc", SymbolicBlock(acc))
    d.add("py", PyGain())
    d.connect("one.y", "acc.u")
    d.connect("acc.y", "py.u")
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.native.fused == ["one"]
    same(simulate(d, 0.5, 1e-3), simulate(compiled, 0.5, 1e-3))


def discrete_pi(ts=0.01, offset=0.0):
    """A discrete PI on the error: z[k+1] = z[k] + Ts e, F = -(kp e + ki z)."""
    e, z, kp, ki = sp.symbols("e z kp ki")
    return SymbolicPlant("pi", "discrete PI", inputs=[Input("e", [e])], outputs=[Output("F", [-(kp * e + ki * z)])],
                         parameters=[SymbolicParameter(kp, 3.0), SymbolicParameter(ki, 2.0)],
                         discrete_states=[State(z, 0.1)], updates=[z + ts * e], sample_time=ts, offset=offset)


def sampled_loop(offset=0.0):
    return loop_diagram(law=SymbolicBlock(discrete_pi(0.01, offset)))


@pytest.mark.parametrize("t_end, offset", [(2.0, 0.0), (2.0037, 0.005)])
def test_discrete_blocks_in_the_c_loop_hit_hold_and_update_as_in_python(t_end, offset):
    d = sampled_loop(offset)
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.native.whole and "ctrl" in compiled.native.fused
    same(simulate(d, t_end, 1e-3, backend="python"), simulate(compiled, t_end, 1e-3))
    same(simulate(d, t_end, 1e-3, backend="python", log_interval=0.005),
         simulate(compiled, t_end, 1e-3, log_interval=0.005))


def test_a_wholly_fused_diagram_with_sampled_blocks_under_scipy_runs_the_fused_runs_around_them():
    d = sampled_loop()
    compiled = compile_diagram(d, 1e-3, backend="c")
    source = compiled.native.source  # the sampled PI evaluated in Python after the run, read by the derivatives
    assert len(source.runs) == 1 and "ctrl" not in source.runs[0].blocks and not source.folded
    assert source.derivative_ext == [("ctrl", "F")]
    same(simulate(d, 1.0, 1e-3, solver="RK45", backend="python"), simulate(compiled, 1.0, 1e-3, solver="RK45"),
         rel=1e-12)


def test_auto_keeps_python_where_only_single_blocks_would_fuse_between_python_ones():
    d = Diagram("one fused block")
    d.add("m", SymbolicBlock(oscillator()))
    d.add("py", PyGain())
    d.connect("m.pos", "py.u")
    d.connect("py.y", "m.F")
    assert compile_diagram(d, 1e-3, backend="auto").backend == "python"
    assert compile_diagram(d, 1e-3, backend="c").backend == "c"
    assert compile_diagram(loop_diagram(), 1e-3, backend="auto").backend == "c"


@pytest.mark.parametrize("period, offset", [(0.01, 0.0), (0.003, 0.002)])
def test_uniform_noise_fuses_into_the_c_loop_with_numpys_draws(period, offset):
    """The oscillator driven by seeded noise (UniformNoise's equations: PCG64 in C) under the sampled PI:
    the whole loop in C, the noise's draws and so the whole run equal to the Python backend's bits."""
    from blocks import UniformNoise
    d = Diagram("noisy loop")
    d.add("m", SymbolicBlock(oscillator()))
    d.add("ctrl", SymbolicBlock(discrete_pi(0.01)))
    d.add("noise", UniformNoise(-0.5, 0.5, seed=2**33 + 5, sample_time=period, offset=offset))
    d.add("sum", Sum("++"))
    d.connect("m.pos", "ctrl.e")
    d.connect("ctrl.F", "sum.u1")
    d.connect("noise.y", "sum.u2")
    d.connect("sum.y", "m.F")
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.native.whole and "noise" in compiled.native.fused
    assert "pcg64_uniform" in compiled.native.source.text
    ref = simulate(d, 0.5, 1e-3, backend="python")
    same(ref, simulate(compiled, 0.5, 1e-3))
    assert len(np.unique(ref["noise.y"])) > 0.5 / max(period, 0.01)  # a new draw every hit



def test_time_only_blocks_are_computed_once_per_distinct_time_to_the_same_bits():
    from blocks.robots.trajectories import Circle
    """The reference depends on t alone: the C loop skips it where RK4 repeats a time (the second and
    third stages, the last stage and the next point). Every run starts afresh: two runs of one library
    with other radii, a run of several C calls (a progress callback) and a shortened last step give
    the Python backend's bits."""
    compiled = {r: compile_diagram(tracking_diagram(Circle(radius=r, omega=1.0)), 1e-3, backend="c") for r in (1.0, 2.0)}
    text = compiled[1.0].native.source.text
    hoisted = text[text.index("if (t != *t_sources)"):text.index("*t_sources = t;")]
    assert "ref: Circle" in hoisted and "law: TrackingLaw" not in hoisted and "robot" not in hoisted
    for r in (2.0, 1.0, 2.0):
        same(simulate(tracking_diagram(Circle(radius=r, omega=1.0)), 1.5, 1e-3, backend="python"), simulate(compiled[r], 1.5, 1e-3))
    seen = []
    same(simulate(tracking_diagram(Circle(radius=1.0, omega=1.0)), 1.2345, 1e-3, backend="python", progress=lambda t, t_end: seen.append(t)),
         simulate(compiled[1.0], 1.2345, 1e-3, progress=lambda t, t_end: None))
    assert len(seen) > 1


class PyHeading(Block):
    """A sampled Python law (no equations) steering a unicycle to a reference pose: it reads its inputs
    at its hits only, its command is held in between."""
    inputs = (Port("q_ref", 3), Port("q", 3))
    outputs = (Port("U", 2),)
    sample_time = 0.01

    def compute_outputs(self, t, xd, u):
        (xr, yr, _), (x_, y_, th) = u
        return ([0.5 * math.hypot(xr - x_, yr - y_), 2.0 * math.sin(math.atan2(yr - y_, xr - x_) - th)],)


def held_command_loop():
    """Chapter 4's shape: ref (fused, t only) -> sampled Python law -> (+) dist (fused, t only) -> unicycle."""
    from blocks.robots.trajectories import Circle
    from blocks.robots.unicycle import Unicycle
    from blocks.thesis.ch4 import KinematicDisturbance
    d = Diagram("held command")
    d.add("ref", Circle(radius=1.0, omega=0.5))
    d.add("law", PyHeading())
    d.add("dist", KinematicDisturbance(0.05, 2.0))
    d.add("sum", Sum("++", size=2))
    d.add("robot", Unicycle((0.5, -0.2, 0.3), d=0.0))
    d.connect("ref.q", "law.q_ref")
    d.connect("robot.q", "law.q")
    d.connect("law.U", "sum.u1")
    d.connect("dist.Delta", "sum.u2")
    d.connect("sum.y", "robot.U")
    return d


def _function(source, name):
    """The text of the generated function ``name`` in ``source``."""
    text = source[source.index(f"def {name}("):]
    return text[:text.index("\ndef ", 1)] if "\ndef " in text[1:] else text


def test_a_run_feeding_only_a_sampled_python_block_is_not_called_in_the_solver_stages():
    """The reference feeds only the sampled law (read at its hits): its run comes first and only the
    major pass calls it; the stages call one run (disturbance, sum and the robot's derivatives). The
    robot's output is its state, read by Python only: ``s = x`` in Python, outside the runs."""
    d = held_command_loop()
    compiled = compile_diagram(d, 1e-3, backend="c")
    source = compiled.native.source
    assert not source.whole and [run.blocks for run in source.runs] == [{"ref"}, {"dist", "sum"}]
    assert source.fold_run is source.runs[1] and "robot" in compiled.native.fused
    stage = _function(compiled.source, "stage")
    assert "RUN1(" in stage and "RUN0(" not in stage and "DERIVATIVES_" not in stage
    assert "RUN0(" in _function(compiled.source, "major")
    for solver in ("rk4", "RK45"):
        same(simulate(d, 1.5, 1e-3, solver=solver, backend="python"), simulate(compiled, 1.5, 1e-3, solver=solver),
             rel=0.0 if solver == "rk4" else 1e-12)


def test_rk4_stages_that_need_no_python_run_in_one_c_call_to_the_same_bits():
    """The stages of the held-command loop read fused blocks and the held command only: a fixed RK4
    step's three stages are one C call (``call_rk4_step``), a shortened last step too, the same bits
    as the Python backend (and as the generated Python ``rk4_step`` calling the runs)."""
    d = held_command_loop()
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.native.source.stage_nodes == ["dist", "sum"]
    assert compiled.rk4_step == compiled.native.rk4_step and compiled.rk4_step != compiled.ns["rk4_step"]
    reference = simulate(d, 1.2345, 1e-3, backend="python", log_interval=0.005)
    same(reference, simulate(compiled, 1.2345, 1e-3, log_interval=0.005))
    compiled.rk4_step = compiled.ns["rk4_step"]  # the stages through the runs, from Python
    same(reference, simulate(compiled, 1.2345, 1e-3, log_interval=0.005))
    x, k1 = [0.5, -0.2, 0.3], [0.1, -0.4, 0.7]
    compiled.reset(0.0)
    compiled.major(0.0, 0, x, True)  # the held command into S, as in a run
    assert compiled.native.rk4_step(0.0, 1e-3, 3, x, k1) == compiled.ns["rk4_step"](0.0, 1e-3, 3, x, k1)
    assert compiled.stage == compiled.native.stage and compiled.stage(0.7, x) == compiled.ns["stage"](0.7, x)


def test_a_stage_that_needs_no_python_is_one_c_call_in_array_mode_too(monkeypatch):
    from diagrams.engine import compile as compile_module
    monkeypatch.setattr(compile_module, "ARRAY_MODE_STATES", 0)  # the states as a numpy array
    d = held_command_loop()
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.array_mode and compiled.stage == compiled.native.stage
    same(simulate(d, 0.5, 1e-3, backend="python"), simulate(compiled, 0.5, 1e-3))


def test_rk4_stages_with_a_python_block_in_them_stay_in_the_generated_python():
    d = Diagram("mixed")
    d.add("m", SymbolicBlock(oscillator()))
    d.add("py", PyGain())
    d.add("g", Gain(-3.0))
    d.connect("m.pos", "py.u")
    d.connect("py.y", "g.u")
    d.connect("g.y", "m.F")
    compiled = compile_diagram(d, 1e-3, backend="c")
    assert compiled.native.source.stage_nodes is None and compiled.native.rk4_step is None
    assert compiled.rk4_step is compiled.ns["rk4_step"]


class PyHold(Block):
    """A sampled Python block: its input held (no equations)."""
    inputs = (Port("u"),)
    outputs = (Port("y"),)
    sample_time = 0.01

    def compute_outputs(self, t, xd, u):
        return ([u[0][0]],)


def test_the_derivatives_are_folded_into_the_last_run_the_stages_call():
    """The last run (g2, behind a sampled Python block) is called at major passes only: the fused
    derivatives go into the run before it, which the stages call (folded into the last run they were
    stale in the stages: 1e-2 off the Python backend at 2 s)."""
    d = Diagram("a trailing run")
    d.add("m", SymbolicBlock(oscillator()))
    d.add("py", PyGain())
    d.add("g1", Gain(-3.0))
    d.add("zoh", PyHold())
    d.add("g2", Gain(2.0))
    d.connect("m.pos", "py.u")
    d.connect("py.y", "g1.u")
    d.connect("g1.y", "m.F")
    d.connect("g1.y", "zoh.u")
    d.connect("zoh.y", "g2.u")
    compiled = compile_diagram(d, 1e-3, backend="c")
    source = compiled.native.source
    assert [run.blocks for run in source.runs] == [{"m"}, {"g1"}, {"g2"}] and source.fold_run is source.runs[1]
    assert "RUN2(" not in _function(compiled.source, "stage")
    for solver in ("rk4", "RK45"):
        same(simulate(d, 2.0, 1e-3, solver=solver, backend="python"), simulate(compiled, 2.0, 1e-3, solver=solver),
             rel=0.0 if solver == "rk4" else 1e-12)
