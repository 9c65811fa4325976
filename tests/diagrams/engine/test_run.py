"""The run specification and the generated sample-hit test."""

import dataclasses

import pytest

from blocks import Constant, ZeroOrderHold
from diagrams import Diagram, compile_diagram
from diagrams.engine.codegen import hit_test
from diagrams.engine.run import RunSpec


@pytest.mark.parametrize("period, offset", [(1, 0), (1, 2), (3, 0), (4, 1)])
def test_the_sample_hit_test_is_true_at_the_hits_only(period, offset):
    hits = [k for k in range(-1, 20) if eval(hit_test(period, offset), {"k": k})]
    assert hits == [k for k in range(offset, 20, period)]


def test_a_run_spec_is_frozen_lists_its_hits_and_logs_the_end_point():
    d = Diagram()
    d.add("c", Constant(2.0))
    d.add("z", ZeroOrderHold(0.3, offset=0.1))
    d.connect("c.y", "z.u")
    c = compile_diagram(d, 0.1)
    x = c.reset(0.0)
    run = RunSpec(c, x, 0.0, 0.1, 10, 2, "rk4", 1e-8, 1e-10, [], [])
    assert run.rk4 and run.hit_steps() == [0, 1, 4, 7, 10]
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.n = 3
    run.log_end(x)
    assert run.times == [pytest.approx(1.0)] and len(run.rows) == 1
    dataclasses.replace(run, every=3).log_end(x)  # 10 % 3: no log point at the end
    assert len(run.rows) == 1
