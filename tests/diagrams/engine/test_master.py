"""The master against python-control, hand-derived multi-rate results, solvers and failures."""

import math

import control
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from blocks import Block, Clock, Constant, FromArray, Gain, Integrator, Port, StateSpace, Sum, ZeroOrderHold
from diagrams import Diagram, SimulationError, simulate

DT = 1e-3


def _random_lti(seed, dt=0, strictly_proper=False):
    np.random.seed(seed)
    n = 1 + seed % 3
    sys = control.rss(n, 1, 1, strictly_proper=strictly_proper) if dt == 0 else \
        control.drss(n, 1, 1, strictly_proper=strictly_proper, dt=dt)
    return sys


def _interconnection(kind, g1, g2):
    """The diagram and python-control's interconnect of the same structure."""
    d = Diagram()
    d.add("g1", StateSpace(g1))
    d.add("g2", StateSpace(g2))
    s1 = control.ss(g1.A, g1.B, g1.C, g1.D, g1.dt, inputs="u1", outputs="y1", name="g1")
    s2 = control.ss(g2.A, g2.B, g2.C, g2.D, g2.dt, inputs="u2", outputs="y2", name="g2")
    if kind == "series":
        d.connect("g1.y", "g2.u")
        ref = control.interconnect([s1, s2], connections=[["g2.u2", "g1.y1"]], inplist=["g1.u1"], outlist=["g2.y2"])
        return d, "g1.u", "g2.y", ref
    d.add("s", Sum("++" if kind == "parallel" else "+-"))
    if kind == "parallel":
        d.connect("g1.y", "s.u1"); d.connect("g2.y", "s.u2")
        ref = control.interconnect([s1, s2], inplist=[["g1.u1", "g2.u2"]], outlist=[["g1.y1", "g2.y2"]])
        return d, ("g1.u", "g2.u"), "s.y", ref
    # negative feedback: e = r - g2(y), y = g1(e)
    d.connect("g2.y", "s.u2"); d.connect("s.y", "g1.u"); d.connect("g1.y", "g2.u")
    sum_blk = control.summing_junction(inputs=["r", "-y2"], output="e", name="sum")
    ref = control.interconnect([s1, s2, sum_blk], connections=[["g1.u1", "sum.e"], ["g2.u2", "g1.y1"], ["sum.y2", "g2.y2"]],
                               inplist=["sum.r"], outlist=["g1.y1"])
    return d, "s.u1", "g1.y", ref


def _drive(d, targets, t, u, hold):
    d.add("src", FromArray(t, u, interpolation="hold" if hold else "linear"))
    for tgt in (targets if isinstance(targets, tuple) else (targets,)):
        d.connect("src.y", tgt)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed1=st.integers(0, 10_000), seed2=st.integers(0, 10_000), kind=st.sampled_from(["series", "parallel", "feedback"]))
def test_continuous_interconnections_match_python_control(seed1, seed2, kind):
    g1 = _random_lti(seed1)
    g2 = _random_lti(seed2, strictly_proper=(kind == "feedback"))
    d, inp, out, ref = _interconnection(kind, g1, g2)
    if not np.all(np.real(ref.poles()) < -1e-3):
        return  # an unstable closed loop proves nothing about accuracy
    t = np.arange(0.0, 2.0 + DT / 2, DT)
    u = np.sin(2 * t) + 0.5 * np.cos(5 * t)
    _drive(d, inp, t, u[:, None], hold=False)
    res = simulate(d, t_end=2.0, dt=DT)
    expected = control.forced_response(ref, t, u).outputs
    np.testing.assert_allclose(res[out][:, 0], expected, atol=1e-6 * max(1.0, np.abs(expected).max()))


@settings(max_examples=25, deadline=None)
@given(seed1=st.integers(0, 10_000), seed2=st.integers(0, 10_000), kind=st.sampled_from(["series", "parallel", "feedback"]))
def test_discrete_interconnections_match_python_control(seed1, seed2, kind):
    ts = 0.05
    g1 = _random_lti(seed1, dt=ts)
    g2 = _random_lti(seed2, dt=ts, strictly_proper=(kind == "feedback"))
    d, inp, out, ref = _interconnection(kind, g1, g2)
    t = np.arange(0, 60) * ts
    u = np.random.default_rng(seed1).normal(size=t.size)
    _drive(d, inp, t, u[:, None], hold=True)
    res = simulate(d, t_end=t[-1], dt=ts)
    expected = control.forced_response(ref, t, u).outputs
    np.testing.assert_allclose(res[out][:, 0], expected, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(expected).max()))


def _staircase_integral(T, ts, offset=0.0):
    """Integral over [0, T] of the signal that samples t at t_k = offset + k ts and holds it (0 before)."""
    total, k = 0.0, 0
    while offset + k * ts < T:
        a = offset + k * ts
        total += a * (min(a + ts, T) - a)
        k += 1
    return total


def test_multi_rate_by_hand():
    """Two ZOH at 0.1 s and 0.25 s (offset 0.05 s) sample the clock; an integrator sums them."""
    d = Diagram()
    d.add("clock", Clock())
    d.add("fast", ZeroOrderHold(0.1))
    d.add("slow", ZeroOrderHold(0.25, offset=0.05))
    d.add("sum", Sum("++"))
    d.add("int", Integrator(0.0))
    d.connect("clock.y", "fast.u"); d.connect("clock.y", "slow.u")
    d.connect("fast.y", "sum.u1"); d.connect("slow.y", "sum.u2"); d.connect("sum.y", "int.u")
    res = simulate(d, t_end=1.0, dt=0.01)
    for T in (0.33, 0.5, 1.0):
        i = int(round(T / 0.01))
        expected = _staircase_integral(T, 0.1) + _staircase_integral(T, 0.25, 0.05)
        assert res["int.y"][i, 0] == pytest.approx(expected, abs=1e-12)
    # held outputs: the slow one is 0 before 0.05, then 0.05 until 0.30
    slow = res["slow.y"][:, 0]
    assert slow[4] == 0.0 and slow[5] == pytest.approx(0.05) and slow[29] == pytest.approx(0.05)
    assert slow[30] == pytest.approx(0.30)


def test_discrete_controller_on_continuous_plant():
    """x' = u, u_k = -K x(t_k) at Ts: exact closed form x_{k+1} = (1 - K Ts) x_k."""
    d = Diagram()
    d.add("plant", Integrator(1.0))
    d.add("ctrl", StateSpace(control.ss([], [], [], [[-2.0]], 0.1)))
    d.connect("plant.y", "ctrl.u"); d.connect("ctrl.y", "plant.u")
    res = simulate(d, t_end=1.0, dt=0.01)
    x = res["plant.y"][::10, 0]
    np.testing.assert_allclose(x, 0.8 ** np.arange(11), rtol=1e-12)


def test_rk4_is_fourth_order_and_euler_first():
    def run(dt, solver):
        d = Diagram()
        d.add("x", Integrator(1.0))
        d.add("g", Gain(-1.0))
        d.connect("x.y", "g.u"); d.connect("g.y", "x.u")
        return simulate(d, 1.0, dt, solver=solver)["x.y"][-1, 0] - math.exp(-1)
    assert abs(run(0.1, "rk4") / run(0.05, "rk4")) == pytest.approx(16, rel=0.05)
    assert abs(run(0.01, "euler") / run(0.005, "euler")) == pytest.approx(2, rel=0.02)


@pytest.mark.parametrize("method", ["RK45", "DOP853", "LSODA"])
def test_scipy_solvers_with_discrete_blocks(method):
    # x' = -x + z, z the 0.1 s ZOH of sin t: compare with RK4 at a fine step
    def build():
        d = Diagram()
        d.add("x", Integrator(1.0))
        d.add("c", Clock())
        d.add("z", ZeroOrderHold(0.1))
        d.add("s", Sum("-+"))
        d.connect("c.y", "z.u"); d.connect("x.y", "s.u1"); d.connect("z.y", "s.u2"); d.connect("s.y", "x.u")
        return d
    fine = simulate(build(), 2.0, 1e-3)
    res = simulate(build(), 2.0, 1e-2, solver=method, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(res["x.y"][:, 0], fine["x.y"][::10, 0], atol=1e-7)
    assert res.time.tolist() == pytest.approx(np.arange(0, 2.0001, 0.01).tolist())


class Blowup(Block):
    inputs = (Port("u"),)
    outputs = (Port("y"),)

    def compute_outputs(self, t, x, u):
        return ([1.0 / (1.0 - t) if t < 0.5 else math.nan],)


def test_non_finite_signal_names_block_port_time_and_keeps_result():
    d = Diagram()
    d.add("c", Constant(1.0))
    d.add("b", Blowup())
    d.add("x", Integrator(0.0))
    d.connect("c.y", "b.u"); d.connect("b.y", "x.u")
    with pytest.raises(SimulationError, match="non-finite value in signal 'b.y' at t = 0.5 s \\(block 'b', port 'y'\\)") as e:
        simulate(d, 1.0, 0.01)
    part = e.value.result
    assert part.time[-1] == pytest.approx(0.49) and np.all(np.isfinite(part["x.y"]))


def test_non_finite_state_names_the_block():
    d = Diagram()
    d.add("x", Integrator(1.0))
    d.add("sq", type("Square", (Block,), {"inputs": (Port("u"),), "outputs": (Port("y"),),
                                          "compute_outputs": lambda self, t, x, u: ([u[0][0] * u[0][0]],)})())
    d.connect("x.y", "sq.u"); d.connect("sq.y", "x.u")  # x' = x^2 blows up at t = 1
    with pytest.raises(SimulationError, match="at t = 1.0[0-9]* s") as e:
        simulate(d, 2.0, 0.01, signals=["x.y"])
    assert "'x.y'" in str(e.value) or "block x" in str(e.value)
    assert e.value.result.time[-1] < 1.1


def test_logging_interval_and_selection():
    d = Diagram()
    d.add("c", Clock())
    d.add("g", Gain(2.0))
    d.connect("c.y", "g.u")
    res = simulate(d, 1.0, 0.01, log_interval=0.1, signals=["g.y"])
    assert res.names == ["g.y"] and res["g.y"].shape == (11, 1)
    np.testing.assert_allclose(res["g.y"][:, 0], 2 * np.arange(11) * 0.1, atol=1e-12)


def test_clock_does_not_drift():
    d = Diagram()
    d.add("c", Clock())
    d.add("g", Gain(1.0))
    d.connect("c.y", "g.u")
    res = simulate(d, 100.0, 0.001, log_interval=1.0)
    assert res["c.y"][-1, 0] == 100.0  # t = t0 + k dt, not an accumulated sum


def test_csv_round_trip(tmp_path):
    d = Diagram()
    d.add("c", Constant([1.0, 2.0]))
    d.add("g", Gain(3.0, size=2))
    d.connect("c.y", "g.u")
    res = simulate(d, 0.3, 0.1)
    path = res.to_csv(tmp_path / "r.csv")
    assert path.read_text().splitlines()[0] == "time,c.y[1],c.y[2],g.y[1],g.y[2]"
    back = type(res).read_csv(path)
    np.testing.assert_array_equal(back["g.y"], res["g.y"])
    import fmpy
    table = fmpy.read_csv(str(path))
    assert list(table.dtype.names) == ["time", "c.y[1]", "c.y[2]", "g.y[1]", "g.y[2]"]


def test_co_simulation_block_steps_at_communication_points():
    class Accumulate(Block):
        """A CS block that integrates its held input over each of its own steps."""
        inputs = (Port("u"),)
        outputs = (Port("y", depends_on=()),)
        cosim, sample_time = True, 0.1

        def start(self, t0):
            self.y, self.calls = 0.0, []

        def compute_outputs(self, t, x, u):
            return ([self.y],)

        def do_step(self, t, h, u):
            self.calls.append(round(t, 12))
            self.y += h * u[0][0]

    d = Diagram()
    d.add("c", Clock())
    blk = d.add("a", Accumulate())
    d.connect("c.y", "a.u")
    res = simulate(d, 0.5, 0.05)
    assert blk.calls == [0.0, 0.1, 0.2, 0.3, 0.4]
    # y(t_k) = sum over past steps of h * t_j (inputs held at each step's start)
    np.testing.assert_allclose(res["a.y"][::2, 0], [0, 0, 0.01, 0.03, 0.06, 0.1], atol=1e-15)


def test_a_block_that_raises_is_named():
    class Picky(Block):
        inputs = (Port("u"),)
        outputs = (Port("y"),)

        def compute_outputs(self, t, x, u):
            if t > 0.3:
                raise ValueError("input out of range")
            return (u[0],)

    d = Diagram()
    d.add("c", Constant(1.0))
    d.add("p", Picky())
    d.add("x", Integrator(0.0))
    d.connect("c.y", "p.u"); d.connect("p.y", "x.u")
    with pytest.raises(SimulationError, match="block 'p' \\(Picky\\) raised ValueError: input out of range in the step from t = 0.2 s") as e:
        simulate(d, 1.0, 0.1)  # the step from 0.2 evaluates p at 0.25 and 0.3 (> 0.3 in floating point)
    assert e.value.result.time[-1] == pytest.approx(0.2)
