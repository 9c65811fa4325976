"""A run whose end is off the master's grid ends with one shorter last step, as FMPy and Simulink do."""

import math

import numpy as np
import pytest

from blocks import Block, Constant, Gain, Integrator, Port, Sum
from diagrams import Diagram, DiagramError, simulate

T_END, DT = 1.0005, 1e-3


def _lag():
    """x' = 1 - x, x(0) = 0: x = 1 - exp(-t)."""
    d = Diagram()
    d.add("one", Constant(1.0))
    d.add("e", Sum("+-"))
    d.add("x", Integrator())
    d.connect("one.y", "e.u1")
    d.connect("x.y", "e.u2")
    d.connect("e.y", "x.u")
    return d


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_the_run_ends_exactly_at_t_end_and_matches_the_closed_form(solver):
    res = simulate(_lag(), T_END, DT, solver=solver)
    assert len(res.time) == 1002 and res.time[-1] == T_END
    assert res.time[-2] == pytest.approx(1.0, abs=1e-15) and res.time[1] == DT  # the grid is kept
    assert res["x.y"][:, 0] == pytest.approx(1.0 - np.exp(-res.time), abs=1e-9)
    assert res["x.y"][-1, 0] == pytest.approx(1.0 - math.exp(-T_END), abs=1e-12 if solver == "rk4" else 1e-9)


def test_logging_every_tenth_step_still_logs_t_end():
    res = simulate(_lag(), T_END, DT, log_interval=10 * DT, signals=["x.y"])
    assert res.time[-1] == T_END and res.time[-2] == pytest.approx(1.0, abs=1e-15) and len(res.time) == 102


class Sampler(Block):
    """A discrete counter that records the times of its hits."""

    n_dstates, sample_time = 1, 0.01
    outputs = (Port("n"),)

    def start(self, t0):
        self.hits = []

    def compute_outputs(self, t, x, u):
        return ([x[0]],)

    def update(self, t, xd, u):
        self.hits.append(round(t, 12))
        return [xd[0] + 1.0]


@pytest.mark.parametrize("solver", ["rk4", "RK45"])
def test_discrete_blocks_keep_their_hits_on_the_grid(solver):
    d = _lag()
    blk = d.add("z", Sampler())
    res = simulate(d, T_END, DT, solver=solver)
    assert blk.hits == [round(0.01 * k, 12) for k in range(101)]  # the last at t = 1 s, none at t_end
    assert res["z.n"][-1, 0] == 100.0  # held from the hit at 1 s (counted from 0)


class Stepper(Block):
    """A co-simulation integrator of its input that records each step ``(t, h)``."""

    inputs = (Port("u"),)
    outputs = (Port("y", depends_on=()),)
    cosim, sample_time = True, DT

    def start(self, t0):
        self.y, self.steps = 0.0, []

    def compute_outputs(self, t, x, u):
        return ([self.y],)

    def do_step(self, t, h, u, slopes=None):
        self.steps.append((round(t, 12), h))
        self.y += h * u[0][0]


class Varying(Stepper):
    can_vary_step = True


def _cosim(blk, t_end):
    d = Diagram()
    d.add("one", Constant(1.0))
    d.add("cs", blk)
    d.connect("one.y", "cs.u")
    return simulate(d, t_end, DT)


def test_a_cosim_block_that_can_vary_its_step_gets_the_short_last_step():
    blk = Varying()
    res = _cosim(blk, T_END)
    assert len(blk.steps) == 1001 and blk.steps[-2] == (0.999, DT)
    assert blk.steps[-1][0] == 1.0 and blk.steps[-1][1] == pytest.approx(5e-4, abs=1e-15)
    assert res.time[-1] == T_END and res["cs.y"][-1, 0] == pytest.approx(T_END, abs=1e-12)  # its output at t_end


def test_a_longer_cosim_step_that_would_pass_t_end_is_shortened_to_end_there():
    blk = Varying()
    blk.sample_time = 2 * DT
    _cosim(blk, 1.0015)
    assert blk.steps[-1][0] == 1.0 and blk.steps[-1][1] == pytest.approx(1.5e-3, abs=1e-15)


def test_a_cosim_block_that_cannot_vary_its_step_is_refused_naming_it_and_the_step():
    with pytest.raises(DiagramError, match=(
            r"Stepper 'cs' cannot vary its communication step \(can_vary_step is False\), but the run ends at "
            r"t_end = 1.0005 s, off the grid of dt = 0.001 s: its last step, from t = 1 s, would be shortened "
            r"from 0.001 s to 0.0005 s; choose t_end - t0 a multiple of its step \(t_end = 1 or 1.001 s\)")):
        _cosim(Stepper(), T_END)


def test_on_the_grid_a_cosim_block_that_cannot_vary_its_step_runs_as_before():
    blk = Stepper()
    res = _cosim(blk, 1.0)
    assert len(blk.steps) == 1000 and all(h == DT for _, h in blk.steps) and res.time[-1] == pytest.approx(1.0)


def test_a_cosim_block_with_no_step_size_takes_the_masters_dt():
    blk = Stepper()
    blk.sample_time = None
    res = _cosim(blk, 0.5)
    assert len(blk.steps) == 500 and all(h == DT for _, h in blk.steps)
    assert [t for t, _ in blk.steps[:3]] == [0.0, 0.001, 0.002]
    assert res["cs.y"][-1, 0] == pytest.approx(0.5, abs=1e-12)


def test_the_block_contract_declares_no_variable_step_by_default():
    assert Block.can_vary_step is False and Gain(1.0).can_vary_step is False
