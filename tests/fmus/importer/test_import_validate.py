"""``FmuBlock(..., validate=...)``: an FMU whose model description breaks a rule of the standard is refused by
default with the rule named (FMPy's ``validate_fmu``, as ``fmpy.simulate_fmu`` checks), and runs with
``validate=False`` as ``fmpy.simulate_fmu(validate=False)`` runs it."""

import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu

from blocks import Constant
from diagrams import Diagram, simulate
from fmus import FmuBlock, FmuError
from tests.fmus import fmu_zoo


def _rewrite(src, dst, old: bytes, new: bytes):
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(dst, "w") as zo:
        for name in zi.namelist():
            data = zi.read(name)
            if name == "modelDescription.xml":
                assert old in data
                data = data.replace(old, new)
            zo.writestr(name, data)
    return dst


@pytest.fixture(scope="module")
def integrator(tmp_path_factory):
    folder = tmp_path_factory.mktemp("validate")
    return fmu_zoo.build("Integrator", "2.0", folder), folder


@pytest.fixture(scope="module")
def broken(integrator):
    """The zoo's Integrator (FMI 2.0) with its output left out of ModelStructure/Outputs."""
    src, folder = integrator
    return _rewrite(src, folder / "NoOutputs.fmu", b'<Outputs>\n      <Unknown index="3" dependencies="3"/>\n    </Outputs>',
                    b"")


def test_a_rule_broken_is_refused_naming_the_rule_and_the_option(broken):
    with pytest.raises(FmuError, match=r"'NoOutputs.fmu' breaks a rule of the FMI standard: ModelStructure/Outputs "
                                       r"must have exactly one entry for each variable with causality=\"output\"\..*"
                                       r"FmuBlock\(\.\.\., validate=False\) runs it anyway"):
        FmuBlock(broken)


def test_a_schema_rule_is_refused_by_both_and_run_by_both_without_validation(integrator):
    src, folder = integrator
    bad = _rewrite(src, folder / "Schema.fmu", b'name="u" valueReference="1"', b'name="u" valueReference="1" unknownAttribute="1"')
    with pytest.raises(FmuError, match=r"'Schema.fmu' breaks a rule of the FMI standard: .*unknownAttribute.*"
                                       r"validate=False"):
        FmuBlock(bad)
    with pytest.raises(Exception, match="unknownAttribute"):  # FMPy refuses it by default as well
        simulate_fmu(str(bad))
    block = FmuBlock(bad, validate=False)
    assert [p.name for p in block.inputs] == ["u"]
    assert simulate_fmu(str(bad), validate=False, stop_time=0.1)["x"][-1] == 0.0


def test_validate_false_runs_it_as_fmpy_does(broken):
    d = Diagram()
    d.add("u", Constant(2.0))
    d.add("i", FmuBlock(broken, interface="cs", validate=False))
    d.connect("u.y", "i.u")
    res = simulate(d, t_end=1.0, dt=0.01)
    ref = simulate_fmu(str(broken), validate=False, fmi_type="CoSimulation", stop_time=1.0, output_interval=0.01,
                       start_values={"u": 2.0})
    assert np.allclose(res["i.x"][:, 0], 2.0 * res.time, atol=1e-12)  # x' = u = 2 from x(0) = 0
    assert np.allclose(np.interp(ref["time"], res.time, res["i.x"][:, 0]), ref["x"], atol=1e-12)
