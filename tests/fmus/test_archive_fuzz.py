"""Fuzz of the FMU reader (#27 finding 5): random zip entries (names with '..', absolute, backslashes, NUL,
very long, duplicates, huge declared sizes, bad CRCs, lying headers, links, nested zips) and random attribute
values in modelDescription.xml: ``FmuBlock(...)`` either works or raises FmuError (BlockError for a port it
cannot declare) in one line; never another exception, never a file outside the extraction folder, nothing
left in the temporary folder. Bounded: 200 examples, derandomized, no example database written."""

import tempfile
import zipfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from blocks import BlockError
from fmus import FmuBlock, FmuError
from tests.fuzz_archives import check_outcome, entries, mutated_xml
from tests.hostile_archives import entries_of, integrator_fmu, stored, write_zip

MD_ATTRIBUTES = ["valueReference", "start", "min", "max", "nominal", "causality", "variability", "initial", "name",
                 "stepSize", "startTime", "stopTime", "tolerance", "numberOfEventIndicators", "dependencies", "index",
                 "modelIdentifier", "fmiVersion", "derivative", "factor", "offset", "s", "unit",
                 "variableNamingConvention", "maxOutputDerivativeOrder", "canHandleVariableCommunicationStepSize"]


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    fmu = integrator_fmu(tmp_path_factory)
    with zipfile.ZipFile(fmu) as z:
        md = z.read("modelDescription.xml")
    return fmu, md, entries_of(fmu)


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data())
def test_fmu_block_works_or_refuses_in_one_line(base, tmp_path, monkeypatch, data):
    fmu, md, real = base
    tmp = tmp_path / "tmp"
    tmp.mkdir(exist_ok=True)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    md_only = data.draw(st.booleans(), label="only the model description")
    keep = real if md_only else [e for e in real if data.draw(st.integers(0, 5), label="keep") > 0]
    if md_only or data.draw(st.booleans(), label="mutate md"):
        text = data.draw(mutated_xml(md, MD_ATTRIBUTES), label="md")
        keep = [stored("modelDescription.xml", text) if e.name == "modelDescription.xml" else e for e in keep]
    extra = [] if md_only else data.draw(entries([e.name for e in real], nested=fmu.read_bytes()), label="entries")
    order = keep + extra if md_only else data.draw(st.permutations(keep + extra), label="order")
    (tmp_path / "in").mkdir(exist_ok=True)
    path = write_zip(tmp_path / "in" / "fuzz.fmu", order)
    validate = data.draw(st.integers(0, 3), label="validate") == 0  # mostly not: more reaches the importer's checks
    check_outcome(lambda: FmuBlock(path, validate=validate, limits={"unpacked": 16 << 20}), (FmuError, BlockError),
                  tmp_path, tmp)
