"""Fixtures of the SSP tests: ``ssp_fmus``, the FMUs they share: the zoo's Integrator (FMI 2.0; x' = u,
ME and CS) built by gcc, and the test pendulum exported once per session (``exported_fmus``)."""

import pytest

from tests.example_plants import pendulum
from tests.fmus import fmu_zoo


@pytest.fixture(scope="session")
def ssp_fmus(tmp_path_factory, exported_fmus):
    folder = tmp_path_factory.mktemp("ssp_fmus")
    out = exported_fmus.get({"pendulum": dict(plant=pendulum(), name="pendulum", fmi_version="2.0",
                                              interfaces=("cs", "me"), step_size=0.01, stop_time=2.0)})
    out["integrator"] = fmu_zoo.build("Integrator", "2.0", folder)
    return out
