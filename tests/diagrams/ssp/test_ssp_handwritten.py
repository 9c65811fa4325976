"""An SSP written by hand here (not by ``export_ssp``), as OMSimulator writes them: a linear transformation
and a deg -> rad unit conversion on one connection, a parameter set in an .ssv file with an .ssm mapping
(a linear transformation of its own), an inline set at the system level that wins over the component's,
``implementation="ModelExchange"``, the master step only in OMSimulator's annotation; against the closed
form.

Three zoo integrators (x' = u, ME): ``src`` with u = 2 (the system's value; its own mapping says 5)
gives x = 2t, in deg; ``j`` takes u = 3 (x pi/180) + 1 and gives 3 pi/180 t^2 + t; ``k`` takes u from its
mapping alone, 2 * 1.5 - 1 = 2, and gives 2t. RK4 integrates these polynomials exactly."""

import math
import zipfile

import numpy as np
import pytest

from diagrams import simulate
from diagrams.ssp import load_ssp

SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
    name="handmade" version="1.0">
  <ssd:System name="root">
    <ssd:ParameterBindings>
      <ssd:ParameterBinding>
        <ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="top">
            <ssv:Parameters>
              <ssv:Parameter name="src.u"><ssv:Real value="2.0"/></ssv:Parameter>
              <ssv:Parameter name="nobody.p"><ssv:Real value="1.0"/></ssv:Parameter>
            </ssv:Parameters>
          </ssv:ParameterSet>
        </ssd:ParameterValues>
      </ssd:ParameterBinding>
    </ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="src" type="application/x-fmu-sharedlibrary" source="resources/integrator.fmu"
          implementation="ModelExchange">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real unit="deg"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="resources/speeds.ssv">
            <ssd:ParameterMapping source="resources/speeds.ssm"/>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="j" source="resources/integrator.fmu" implementation="ModelExchange">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real unit="rad"/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="k" source="resources/integrator.fmu" implementation="ModelExchange">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="resources/k.ssv" prefix="k_">
            <ssd:ParameterMapping source="resources/speeds.ssm"/>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="src" startConnector="x" endElement="j" endConnector="u">
        <ssc:LinearTransformation factor="3.0" offset="1.0"/>
      </ssd:Connection>
    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations>
          <oms:SimulationInformation>
            <oms:FixedStepMaster description="oms-ma" stepSize="0.01"/>
          </oms:SimulationInformation>
        </oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="deg"><ssc:BaseUnit rad="1" factor="0.017453292519943295"/></ssc:Unit>
    <ssc:Unit name="rad"><ssc:BaseUnit rad="1"/></ssc:Unit>
  </ssd:Units>
  <ssd:DefaultExperiment startTime="0.0" stopTime="1.5"/>
</ssd:SystemStructureDescription>
"""

SSV = """<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{name}">
  <ssv:Parameters>
    <ssv:Parameter name="{prefix}speed"><ssv:Real value="{value}"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"""

SSM = """<?xml version="1.0" encoding="UTF-8"?>
<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0">
  <ssm:MappingEntry source="speed" target="u"><ssc:LinearTransformation factor="2.0" offset="-1.0"/></ssm:MappingEntry>
</ssm:ParameterMapping>
"""


@pytest.fixture(scope="module")
def handmade(ssp_fmus, tmp_path_factory):
    path = tmp_path_factory.mktemp("handmade") / "handmade.ssp"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", SSD)
        z.write(ssp_fmus["integrator"], "resources/integrator.fmu")
        z.writestr("resources/speeds.ssv", SSV.format(name="speeds", prefix="", value=3.0))
        z.writestr("resources/k.ssv", SSV.format(name="k", prefix="k_", value=1.5))
        z.writestr("resources/speeds.ssm", SSM)
    return path


def test_a_hand_written_ssp_runs_against_its_closed_form(handmade):
    with pytest.warns(UserWarning, match=r"matching no variable, ignored as the SSP standard says: nobody.p"):
        d = load_ssp(handmade)  # validated against the SSP 1.0 schemas (the default)
    assert d.experiment == {"t0": 0.0, "t_end": 1.5, "dt": 0.01}  # the step from OMSimulator's annotation
    assert {n: b.interface for n, b in d.blocks.items() if hasattr(b, "interface")} == \
        {"src": "me", "j": "me", "k": "me"}
    assert d.blocks["src"].start_values == {"u": 2.0}  # the system's value wins over the component's 5
    assert d.blocks["k"].start_values == {"u": 2.0}  # 2 * 1.5 - 1 through the mapping, after the prefix
    gain, offset = d.blocks["ssp_j_u_gain"], d.blocks["ssp_j_u_offset"]
    assert gain.k == pytest.approx(3.0 * math.pi / 180, rel=1e-15) and offset.b == [1.0]
    res = simulate(d, **{k: v for k, v in d.experiment.items() if k != "t0"})
    t = res.time
    assert len(t) == 151
    assert np.max(np.abs(res["src.x"][:, 0] - 2.0 * t)) < 1e-9
    assert np.max(np.abs(res["j.x"][:, 0] - (3.0 * math.pi / 180 * t ** 2 + t))) < 1e-9
    assert np.max(np.abs(res["k.x"][:, 0] - 2.0 * t)) < 1e-9


def test_the_callers_dt_serves_where_the_ssp_gives_no_step(handmade, tmp_path):
    plain = tmp_path / "plain.ssp"
    with zipfile.ZipFile(handmade) as zi, zipfile.ZipFile(plain, "w") as zo:
        for name in zi.namelist():
            data = zi.read(name)
            if name == "SystemStructure.ssd":
                data = data.replace(b'stepSize="0.01"', b'tolerance="1e-6"')
            zo.writestr(name, data)
    with pytest.warns(UserWarning):
        assert load_ssp(plain, dt=0.002).experiment["dt"] == 0.002
    with pytest.warns(UserWarning):
        assert load_ssp(plain).experiment["dt"] == 0.01  # else the FMUs' own default step
