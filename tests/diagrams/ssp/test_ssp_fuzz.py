"""Fuzz of the SSP reader (#27 finding 5): random zip entries (names with '..', absolute, backslashes, NUL,
long, duplicates, huge declared sizes, bad CRCs, links, nested zips) and random attribute values in the
.ssd (sources inside and outside the archive, connections, transformations, units, parameter values, the
experiment): ``load_ssp(...)`` either works or raises SspError / RunRequestError in one line; never another
exception, never a file outside the extraction folder, nothing left in the temporary folder once the diagram
is dropped. Bounded: 200 examples, derandomized, no example database written."""

import tempfile
import zipfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from diagrams.errors import RunRequestError
from diagrams.graph import flatten
from diagrams.ssp import SspError, load_ssp
from tests.fuzz_archives import check_outcome, entries, mutated_xml
from tests.hostile_archives import entries_of, integrator_fmu, ssv, stored, write_zip

SSD = b"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
    xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd" name="fz" version="1.0">
  <ssd:System name="root">
    <ssd:Connectors>
      <ssd:Connector name="gain" kind="parameter"><ssc:Real/></ssd:Connector>
      <ssd:Connector name="out" kind="output"><ssc:Real unit="deg"/></ssd:Connector>
    </ssd:Connectors>
    <ssd:ParameterBindings>
      <ssd:ParameterBinding>
        <ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="top">
            <ssv:Parameters>
              <ssv:Parameter name="a.u"><ssv:Real value="2.0"/></ssv:Parameter>
              <ssv:Parameter name="gain"><ssv:Real value="1.5"/></ssv:Parameter>
            </ssv:Parameters>
          </ssv:ParameterSet>
        </ssd:ParameterValues>
      </ssd:ParameterBinding>
    </ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="resources/integrator.fmu"
          implementation="CoSimulation">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real unit="rad"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="resources/p.ssv" prefix="">
            <ssd:ParameterMapping source="resources/p.ssm"/>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="resources/integrator.fmu" implementation="ModelExchange">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint
          xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" value="0.01"/></ssc:Annotation>
        </ssd:Annotations>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="x" endElement="b" endConnector="u">
        <ssc:LinearTransformation factor="2.0" offset="0.5"/>
      </ssd:Connection>
      <ssd:Connection startElement="b" startConnector="x" endConnector="out"/>
    </ssd:Connections>
    <ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations><oms:SimulationInformation>
      <oms:FixedStepMaster description="oms-ma" stepSize="0.01"/></oms:SimulationInformation></oms:Annotations>
    </ssc:Annotation></ssd:Annotations>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="deg"><ssc:BaseUnit rad="1" factor="0.017453292519943295"/></ssc:Unit>
    <ssc:Unit name="rad"><ssc:BaseUnit rad="1"/></ssc:Unit>
  </ssd:Units>
  <ssd:DefaultExperiment startTime="0.0" stopTime="0.2"/>
</ssd:SystemStructureDescription>
"""
SSM = b"""<?xml version="1.0" encoding="UTF-8"?>
<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0">
  <ssm:MappingEntry source="u" target="u"><ssc:LinearTransformation factor="2.0" offset="-1.0"/></ssm:MappingEntry>
</ssm:ParameterMapping>
"""
SSD_ATTRIBUTES = ["source", "name", "startElement", "startConnector", "endElement", "endConnector", "factor",
                  "offset", "startTime", "stopTime", "stepSize", "value", "kind", "unit", "implementation", "type",
                  "prefix", "sourceBase", "suppressUnitConversion", "rad", "s", "version"]


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    return integrator_fmu(tmp_path_factory)


def test_the_base_archive_loads_and_runs(fmu, tmp_path):
    from diagrams import simulate

    path = write_zip(tmp_path / "base.ssp", [stored("SystemStructure.ssd", SSD), stored("resources/integrator.fmu",
                     fmu.read_bytes()), stored("resources/p.ssv", ssv(3.0)), stored("resources/p.ssm", SSM)])
    d = load_ssp(path)
    res = simulate(d, d.experiment["t_end"], d.experiment["dt"])
    assert res.time[-1] == pytest.approx(0.2)


@pytest.mark.filterwarnings("ignore:.*parameter values matching no variable")
@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data())
def test_load_ssp_works_or_refuses_in_one_line(fmu, tmp_path, monkeypatch, data):
    tmp = tmp_path / "tmp"
    tmp.mkdir(exist_ok=True)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    ssd = data.draw(mutated_xml(SSD, SSD_ATTRIBUTES), label="ssd") if data.draw(st.integers(0, 4)) else SSD
    inner = fmu.read_bytes()
    if data.draw(st.integers(0, 4), label="fuzz the FMU inside") == 0:
        (tmp_path / "in").mkdir(exist_ok=True)
        with zipfile.ZipFile(fmu) as z:
            md = z.read("modelDescription.xml")
        fmu_entries = [stored("modelDescription.xml", data.draw(mutated_xml(md, ["valueReference", "start",
                                                                                 "causality", "name"]), label="md"))]
        fmu_entries += [e for e in entries_of(fmu) if e.name != "modelDescription.xml"]
        fmu_entries += data.draw(entries([e.name for e in fmu_entries], max_size=3), label="fmu entries")
        inner = write_zip(tmp_path / "in" / "inner.fmu", fmu_entries).read_bytes()
    real = [stored("SystemStructure.ssd", ssd), stored("resources/integrator.fmu", inner),
            stored("resources/p.ssv", data.draw(mutated_xml(ssv(3.0), ["value", "name"]), label="ssv")
                   if data.draw(st.integers(0, 3)) == 0 else ssv(3.0)),
            stored("resources/p.ssm", SSM)]
    zip_level = data.draw(st.booleans(), label="zip level")
    keep = [e for e in real if not zip_level or data.draw(st.integers(0, 5), label="keep") > 0]
    extra = data.draw(entries([e.name for e in real], nested=fmu.read_bytes()), label="entries") if zip_level else []
    (tmp_path / "in").mkdir(exist_ok=True)
    path = write_zip(tmp_path / "in" / "fuzz.ssp", keep + extra)
    validate = data.draw(st.integers(0, 3), label="validate") == 0
    outside = data.draw(st.integers(0, 5), label="allow outside") == 0
    check_outcome(lambda: load_ssp(path, validate=validate, allow_outside=outside, limits={"unpacked": 16 << 20}),
                  (SspError, RunRequestError), tmp_path, tmp, close=_close)


def _close(diagram) -> None:
    """Every FMU of the diagram closed (the diagram and its blocks form reference cycles: garbage collection
    would remove the folders too, later)."""
    for block in flatten(diagram).blocks.values():
        if hasattr(block, "close"):
            block.close()
