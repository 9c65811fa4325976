"""``export_ssp`` then ``load_ssp``: the same results as the diagram itself at every communication point
(fixed step, 1e-9); the written files valid against the SSP 1.0 schemas and readable by FMPy's own SSP
reader; the refusals, each with its message."""

import zipfile

import numpy as np
import pytest
from lxml import etree

from blocks import TransportDelay
from blocks.symbolic import PlantBlock
from diagrams import Diagram, simulate
from diagrams.ssp import SspError, export_ssp, load_ssp
from diagrams.ssp.schema import schema_folder
from fmus import FmuBlock
from tests.example_plants import mass

T_END, DT = 1.0, 0.01


def _diagram(fmus, with_plant: bool):
    """A pendulum (CS FMU, parameters through the SSV) driven by an integrator inside a subsystem (CS FMU)
    of its angle; with ``with_plant`` a native mass plant driven by the pendulum's power too."""
    d = Diagram("loop")
    d.add("pend", FmuBlock(fmus["pendulum"], interface="cs", parameters={"m": 2.0, "c": 0.3},
                           start={"theta": 0.4}))
    sub = Diagram("ctrl")
    sub.add("int", FmuBlock(fmus["integrator"], interface="cs", step_size=DT))
    sub.expose_input("e", "int.u")
    sub.expose_output("tau", "int.x")
    d.add("ctrl", sub)
    d.connect("pend.angle", "ctrl.e", check_units=False)
    d.connect("ctrl.tau", "pend.tau", check_units=False)
    if with_plant:
        d.add("cart", PlantBlock(mass(), x0=[0.5, -0.2], m=3.0))
        d.connect("pend.power", "cart.F", check_units=False)
    return d


@pytest.fixture(scope="module")
def exported(ssp_fmus, tmp_path_factory):
    folder = tmp_path_factory.mktemp("roundtrip")
    d = _diagram(ssp_fmus, with_plant=True)
    return d, export_ssp(d, folder / "loop.ssp", dt=DT, t_end=T_END, plants="me", work_dir=folder)


def test_round_trip_gives_the_same_results_at_every_point(exported, ssp_fmus):
    d, path = exported
    back = load_ssp(path)
    assert back.experiment == {"t0": 0.0, "t_end": T_END, "dt": DT}
    assert isinstance(back.blocks["ctrl"], Diagram) and sorted(back.blocks) == ["cart", "ctrl", "pend"]
    assert back.blocks["cart"].interface == "me" and back.blocks["pend"].interface == "cs"
    assert back.blocks["pend"].parameter_values == {"m": 2.0, "c": 0.3}
    ref = simulate(_diagram(ssp_fmus, with_plant=True), T_END, DT)
    res = simulate(back, T_END, DT)
    assert np.array_equal(ref.time, res.time) and len(res.time) == 101
    for sig in ("pend.angle", "pend.power", "ctrl/int.x"):
        assert np.max(np.abs(res[sig] - ref[sig])) <= 1e-9, sig
    # the native plant (x, v ports) against the exported ME FMU's scalar ports
    assert np.max(np.abs(res["cart.x"][:, 0] - ref["cart.x"][:, 0])) <= 1e-9
    assert np.max(np.abs(res["cart.v"][:, 0] - ref["cart.v"][:, 0])) <= 1e-9
    assert abs(res["cart.x"][0, 0] - 0.5) < 1e-15  # the block's x0 is the exported FMU's start


def test_the_written_files_are_valid_against_the_ssp_schemas_and_fmpy_reads_them(exported):
    _, path = exported
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        assert {"SystemStructure.ssd", "resources/pend.fmu", "resources/ctrl/int.fmu", "resources/cart.fmu",
                "resources/pend.ssv", "resources/cart.ssv"} <= names
        for name, xsd in (("SystemStructure.ssd", "SystemStructureDescription.xsd"),
                          ("resources/pend.ssv", "SystemStructureParameterValues.xsd"),
                          ("resources/cart.ssv", "SystemStructureParameterValues.xsd")):
            schema = etree.XMLSchema(file=str(schema_folder() / xsd))
            assert schema.validate(etree.fromstring(z.read(name))), (name, schema.error_log)
        ssd = z.read("SystemStructure.ssd").decode()
    for literal in ('<ssd:SystemStructureDescription', 'version="1.0"', '<ssc:Real unit="rad"',
                    'baseStepSize="0.01"', 'implementation="CoSimulation"', 'implementation="ModelExchange"',
                    'suppressUnitConversion="true"'):  # the prefixes libcosim and Ecos match literally
        assert literal in ssd, literal
    from fmpy.ssp.ssd import read_ssd

    ssd_fmpy = read_ssd(str(path))  # FMPy's own reader, validating against the schema
    assert sorted(e.name for e in ssd_fmpy.system.elements) == ["cart", "ctrl", "pend"]
    pend = next(e for e in ssd_fmpy.system.elements if e.name == "pend")
    assert {c.name: c.kind for c in pend.connectors} == {"tau": "input", "angle": "output", "power": "output"}


def test_a_block_that_cannot_be_exported_is_refused_by_name(ssp_fmus, tmp_path):
    d = _diagram(ssp_fmus, with_plant=False)
    d.add("ref", TransportDelay(0.1))
    with pytest.raises(SspError, match=r"block 'ref' \(TransportDelay 'ref'.*\) cannot go into an SSP: only FmuBlocks "
                                       r"and blocks with equations .* a TransportDelay has no equations \(it runs in "
                                       r"Python only\)"):
        export_ssp(d, tmp_path / "x.ssp", dt=DT, t_end=T_END)
    assert not (tmp_path / "x.ssp").exists()


def _rewrite(src, dst, drop=(), ssd=None):
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(dst, "w") as zo:
        for name in zi.namelist():
            if name in drop:
                continue
            data = zi.read(name)
            if name == "SystemStructure.ssd" and ssd is not None:
                data = ssd(data)
            zo.writestr(name, data)
    return dst


def test_refusals_of_a_broken_archive_name_the_element(exported, tmp_path):
    _, path = exported
    missing = _rewrite(path, tmp_path / "missing.ssp", drop=("resources/pend.fmu",))
    with pytest.raises(SspError, match=r"component 'pend': its FMU 'resources/pend.fmu' is not in the archive"):
        load_ssp(missing)
    unknown = _rewrite(path, tmp_path / "unknown.ssp",
                       ssd=lambda b: b.replace(b'startConnector="angle"', b'startConnector="angel"')
                       .replace(b'name="angle" kind="output"', b'name="angel" kind="output"'))
    with pytest.raises(SspError, match=r"component 'pend': unknown connector 'angel': the FMU 'resources/pend.fmu' "
                                       r"has no variable of that name; near names: angle"):
        load_ssp(unknown)
    malformed = _rewrite(path, tmp_path / "malformed.ssp", ssd=lambda b: b[: len(b) // 2])
    with pytest.raises(SspError, match=r"malformed.ssp: SystemStructure.ssd: malformed XML"):
        load_ssp(malformed)
    invalid = _rewrite(path, tmp_path / "invalid.ssp", ssd=lambda b: b.replace(b' version="1.0"', b""))
    with pytest.raises(SspError, match=r"not valid against the SSP 1.0 schema SystemStructureDescription.xsd.*version"):
        load_ssp(invalid)
    dictionary = _rewrite(path, tmp_path / "dict.ssp", ssd=lambda b: b.replace(
        b"</ssd:Connections>", b'</ssd:Connections><ssd:SignalDictionaries><ssd:SignalDictionary name="s">'
        b'</ssd:SignalDictionary></ssd:SignalDictionaries>', 1))
    with pytest.raises(SspError, match=r"ssd:SignalDictionaries is not supported"):
        load_ssp(dictionary, validate=False)
    with pytest.raises(SspError, match=r"no SSP file at"):
        load_ssp(tmp_path / "absent.ssp")
