"""A co-simulation FMU whose model description gives no step size (and no ``step_size=``): its
``sample_time`` stays None, so the master steps it at its ``dt``."""

import numpy as np
import pytest

pytest.importorskip("fmpy")

from blocks import BlockError, Constant  # noqa: E402
from diagrams import Diagram, simulate  # noqa: E402
from fmus import FmuBlock  # noqa: E402
from tests.fmus import fmu_zoo  # noqa: E402


@pytest.fixture(scope="module")
def no_step(zoo, tmp_path_factory):
    return fmu_zoo.fmu_without_step_size(zoo[("Integrator", "2.0")], tmp_path_factory.mktemp("nostep"))


def test_without_a_step_size_the_sample_time_is_none(no_step):
    assert FmuBlock(no_step, interface="cs").sample_time is None
    assert FmuBlock(no_step, interface="cs", step_size=0.05).sample_time == 0.05


def test_a_step_size_that_is_not_positive_is_refused(no_step):
    with pytest.raises(BlockError, match=r"FmuBlock 'Integrator-2.0-nostep.fmu': step_size = 0 must be > 0"):
        FmuBlock(no_step, interface="cs", step_size=0)


def _integrate(block, dt):
    d = Diagram()
    d.add("u", Constant(2.0))
    d.add("fmu", block)
    d.connect("u.y", "fmu.u", check_units=False)
    return simulate(d, 1.0, dt)


def test_an_fmu_without_a_step_size_steps_at_the_masters_dt(no_step):
    """x = 2 t at every communication point, as with step_size = dt."""
    res = _integrate(FmuBlock(no_step, interface="cs"), 0.1)
    ref = _integrate(FmuBlock(no_step, interface="cs", step_size=0.1), 0.1)
    np.testing.assert_allclose(res["fmu.x"][:, 0], 2 * res.time, atol=1e-12)
    np.testing.assert_array_equal(res["fmu.x"], ref["fmu.x"])
