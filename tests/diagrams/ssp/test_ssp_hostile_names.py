"""Block names from outside in an SSP archive (issue #27, finding 6): the files it holds get safe, unique
entry names (ASCII letters, digits, ``_``, ``-``, ``.``; no Windows device name; no separator but the
folders of nested systems; no two that differ only in case), while the SSD keeps the blocks' own names as
component names; the archive loads back (``load_ssp``) and runs in libcosim and Ecos as the diagram does.
A name XML 1.0 cannot hold is refused naming the block."""

import re
import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest

from blocks import Gain
from blocks.symbolic import PlantBlock
from diagrams import Diagram, simulate
from diagrams.ssp import SspError, export_ssp, load_ssp
from diagrams.ssp.entries import entry_stems
from fmus import FmuBlock
from tests.example_plants import mass
from tests.real_masters import ecos, libcosim, real_samples

T_END, DT, N = 0.5, 0.01, 50
#: integrators (the zoo's CS FMU) in a chain, named as a user might: a backslash, Windows device names in
#: either case, names that clash once made safe, a space, letters beyond ASCII, the characters Windows
#: forbids in file names
CHAIN = ["a\\b", "CON", "con", "a_b", "LPT1", "my block", "\u00e9t\u00e9", 'x:y*?<>|"']
PLANT = "AUX"  # an exported plant: also a device name, and its FMU is built under a temporary name
RESERVED = re.compile(r"(CON|PRN|AUX|NUL|COM[0-9]|LPT[0-9])(\..*)?\Z", re.IGNORECASE)


def _diagram(fmus) -> Diagram:
    d = Diagram("hostile")
    d.add(PLANT, PlantBlock(mass(), x0=[0.5, -0.2], m=3.0))
    previous = f"{PLANT}.x"
    for name in CHAIN:
        d.add(name, FmuBlock(fmus["integrator"], interface="cs", step_size=DT))
        d.connect(previous, f"{name}.u", check_units=False)
        previous = f"{name}.x"
    d.connect(previous, f"{PLANT}.F", check_units=False)
    return d


@pytest.fixture(scope="module")
def archive(ssp_fmus, tmp_path_factory):
    folder = tmp_path_factory.mktemp("hostile")
    path = export_ssp(_diagram(ssp_fmus), folder / "hostile.ssp", dt=DT, t_end=T_END, work_dir=folder)
    ours = simulate(_diagram(ssp_fmus), T_END, DT, coupling="jacobi")
    return path, ours


def test_the_entries_are_safe_unique_file_names(archive):
    path, _ = archive
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
    assert len({n.lower() for n in names}) == len(names) == 1 + len(CHAIN) + 2  # + the plant's FMU and SSV
    for name in names:
        parts = name.split("/")
        assert name.isascii() and "\\" not in name, name
        for part in parts:
            assert re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", part) and not part.endswith("."), name
            assert not RESERVED.match(part), name


def test_nested_systems_entries_are_unique_folder_by_folder():
    paths = [("a b", "x"), ("a_b", "x"), ("a_b", "X"), ("pend",), ("ctrl", "int"), ("NUL",), ("nul.x",)]
    assert entry_stems(paths) == {("a b", "x"): "a_b/x", ("a_b", "x"): "a_b-2/x", ("a_b", "X"): "a_b-2/X-2",
                                  ("pend",): "pend", ("ctrl", "int"): "ctrl/int", ("NUL",): "NUL_",
                                  ("nul.x",): "nul_.x"}


def test_the_ssd_keeps_the_blocks_own_names(archive):
    path, _ = archive
    with zipfile.ZipFile(path) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
        names = set(z.namelist())
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    components = {c.get("name"): c.get("source") for c in ssd.iterfind(".//ssd:Component", ns)}
    assert set(components) == {PLANT, *CHAIN}
    assert all(source in names for source in components.values())
    ends = {(c.get("startElement"), c.get("endElement")) for c in ssd.iterfind(".//ssd:Connection", ns)}
    chain = [PLANT, *CHAIN, PLANT]
    assert set(zip(chain[:-1], chain[1:])) <= ends


def test_load_ssp_runs_it_as_the_diagram(archive):
    path, ours = archive
    back = load_ssp(path)
    assert set(back.blocks) == {PLANT, *CHAIN}
    res = simulate(back, T_END, DT, coupling="jacobi")
    for name in CHAIN:
        assert np.max(np.abs(res[f"{name}.x"] - ours[f"{name}.x"])) <= 1e-9, name
    assert np.max(np.abs(res[f"{PLANT}.x"][:, 0] - ours[f"{PLANT}.x"][:, 0])) <= 1e-9


def test_libcosim_runs_it_as_this_master(archive):
    lc = libcosim()
    path, ours = archive
    ex = lc.CosimExecution.from_ssp_file(str(path))
    obs = lc.CosimObserver.create_time_series(buffer_size=N + 10)
    ex.add_observer(obs)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert set(index) == {PLANT, *CHAIN}
    refs = {name: next(v.reference for v in ex.slave_variables(index[name]) if v.name.decode() == "x")
            for name in CHAIN}
    for name, vr in refs.items():
        obs.start_time_series(index[name], vr, lc.CosimVariableType.REAL)
    assert ex.simulate_until(int(round(T_END * 1e9)))
    for name, vr in refs.items():
        _, _, values = real_samples(lc, obs, index[name], vr, N + 1)
        assert np.max(np.abs(values - ours[f"{name}.x"][:, 0])) < 1e-9, name


def test_ecos_runs_it_as_this_master(archive):
    path, ours = archive
    sim = ecos().EcosSimulation(ssp_path=str(path), step_size=DT)
    try:
        sim.init(parameter_set="parameters")
        last = CHAIN[-1]
        got = [sim.get_real(f"{last}::x")]
        for _ in range(N):
            sim.step()
            got.append(sim.get_real(f"{last}::x"))
        sim.terminate()
    finally:
        sim.free()
    assert np.max(np.abs(np.asarray(got) - ours[f"{last}.x"][:, 0])) < 1e-9


@pytest.mark.parametrize("name", ["c\x01", "esc\x1b", "end\ufffe"])
def test_a_block_name_xml_cannot_hold_is_refused_naming_it(ssp_fmus, tmp_path, name):
    d = Diagram("bad")
    d.add(name, FmuBlock(ssp_fmus["integrator"], interface="cs"))
    d.add("k", Gain(2.0))
    d.connect(f"{name}.x", "k.u")
    with pytest.raises(SspError) as error:
        export_ssp(d, tmp_path / "bad.ssp", dt=DT, t_end=T_END, work_dir=tmp_path)
    message = str(error.value)
    assert "\n" not in message and repr(name) in message and "XML 1.0" in message
    assert not (tmp_path / "bad.ssp").exists()


def test_a_system_name_xml_cannot_hold_is_refused(ssp_fmus, tmp_path):
    d = Diagram("bad\x07name")
    d.add("i", FmuBlock(ssp_fmus["integrator"], interface="cs"))
    with pytest.raises(SspError, match=r"XML 1\.0"):
        export_ssp(d, tmp_path / "bad.ssp", dt=DT, t_end=T_END, work_dir=tmp_path)
    with pytest.raises(SspError, match=r"XML 1\.0"):
        export_ssp(d, tmp_path / "bad.ssp", dt=DT, t_end=T_END, name="ok", parameter_set_name="p\x02")
