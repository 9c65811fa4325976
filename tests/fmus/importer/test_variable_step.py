"""FmuBlock declares ``can_vary_step`` from the model description (canHandleVariableCommunicationStepSize)."""

import pytest

fmpy = pytest.importorskip("fmpy")

from diagrams import Diagram, simulate  # noqa: E402
from fmus import FmuBlock  # noqa: E402


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_cs_fmu_that_can_vary_its_step_ends_a_run_off_the_grid_with_a_short_step(zoo, version):
    blk = FmuBlock(zoo[("Stair", version)], interface="cs", step_size=0.1)
    assert blk.can_vary_step is True  # the zoo's model descriptions say canHandleVariableCommunicationStepSize
    assert FmuBlock(zoo[("Stair", version)], interface="me").can_vary_step is False
    d = Diagram()
    d.add("fmu", blk)
    res = simulate(d, 1.05, 0.1)
    assert res.time[-1] == 1.05 and len(res.time) == 12
