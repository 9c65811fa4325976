"""An SSP cannot make unbounded work out of a small file (#27), and leaves no folder behind on any error.

Reproduced first: ``stopTime="1e300"`` and ``baseStepSize="1e-300"`` loaded as a run of 10^302 steps,
``stopTime="abc"`` raised a bare ``ValueError``; an SSP holding a zip bomb was unpacked at load; one FMU
named by many components was unpacked as many times, without a bound; the "no step size" error left the
unpacked folder in the temporary folder.
"""

import time
import zipfile

import pytest

from diagrams.errors import RunRequestError
from diagrams.ssp import SspError, load_ssp
from tests.fmus import fmu_zoo
from tests.hostile_archives import ssd, stored, tree, write_zip, zeros


def _ssp(path, fmu, ssd_bytes, extra=()):
    return write_zip(path, [stored("SystemStructure.ssd", ssd_bytes), stored("resources/integrator.fmu",
                                                                            fmu.read_bytes()), *extra])


@pytest.mark.parametrize("edit, error, why", [
    (dict(stop="1e300"), RunRequestError, r"its experiment \(t0 = 0 s, t_end = 1e\+300 s, dt = 0.01 s\): the run would "
                                          r"log 1e\+302 points"),
    (dict(step="1e-300"), RunRequestError, r"dt = 1e-300 s\): the run would log 1e\+300 points"),
    (dict(stop="INF"), SspError, r"ssd:DefaultExperiment stopTime='INF' is not a finite number"),
    (dict(stop="1e999"), SspError, r"ssd:DefaultExperiment stopTime='1e999' is not a finite number"),
    (dict(start="NaN"), SspError, r"ssd:DefaultExperiment startTime='NaN' is not a finite number"),
    (dict(stop="-1"), RunRequestError, r"t_end = -1.0 must be after t0 = 0.0"),
    (dict(step="0"), SspError, r"FixedStepMaster stepSize='0' must be > 0"),
    (dict(step="INF"), SspError, r"FixedStepMaster stepSize='INF' is not a finite number"),
    (dict(step="2"), RunRequestError, r"the master step dt = 2 s is longer than the run"),
])
def test_the_experiment_is_finite_and_its_run_checked_as_simulate_checks_it(fmu, tmp_path, tmp, edit, error, why):
    path = _ssp(tmp_path / "exp.ssp", fmu, ssd(**edit))
    t = time.perf_counter()
    with pytest.raises(error, match=why) as err:
        load_ssp(path, validate=False)
    assert time.perf_counter() - t < 10 and "\n" not in str(err.value)
    assert tree(tmp) == set()


@pytest.mark.parametrize("validate", [True, False])
def test_a_value_that_is_not_a_number_is_named(fmu, tmp_path, tmp, validate):
    with pytest.raises(SspError, match="stopTime" if not validate else "not valid against the SSP 1.0 schema"):
        load_ssp(_ssp(tmp_path / "abc.ssp", fmu, ssd(stop="abc")), validate=validate)
    factor = ssd().replace(b'<ssc:Real/></ssd:Connector>\n          <ssd:Connector name="x"',
                           b'<ssc:Real unit="deg"/></ssd:Connector>\n          <ssd:Connector name="x"')
    units = factor.replace(b"<ssd:DefaultExperiment", b'<ssd:Units><ssc:Unit name="deg"><ssc:BaseUnit rad="one" '
                           b'factor="0"/></ssc:Unit></ssd:Units>\n  <ssd:DefaultExperiment')
    with pytest.raises(SspError, match=r"unit 'deg': ssc:BaseUnit (factor=0|rad='one')|not valid against"):
        load_ssp(_ssp(tmp_path / "unit.ssp", fmu, units), validate=validate)
    assert tree(tmp) == set()


def test_a_zip_bomb_in_an_ssp_is_refused_before_anything_is_written(fmu, tmp_path, tmp):
    path = _ssp(tmp_path / "bomb.ssp", fmu, ssd(), extra=[zeros("resources/big.bin", 2 << 30, exact=False)])
    t = time.perf_counter()
    with pytest.raises(SspError, match=r"'bomb.ssp': entry 'resources/big.bin' would unpack to 2 GiB"):
        load_ssp(path)
    assert time.perf_counter() - t < 2 and tree(tmp) == set()


def test_one_budget_covers_the_ssp_and_every_fmu_it_unpacks(fmu, tmp_path, tmp):
    one = ssd().decode()
    start = one.index("      <ssd:Component")
    end = one.index("</ssd:Component>") + len("</ssd:Component>")
    component = one[start:end]
    many = one[:start] + "\n".join(component.replace('name="a"', f'name="c{i}"') for i in range(60)) + one[end:]
    path = _ssp(tmp_path / "many.ssp", fmu, many.encode())
    size = sum(i.file_size for i in zipfile.ZipFile(fmu).infolist())
    with pytest.raises(SspError, match=r"component 'c\d+': 'integrator.fmu': .*left of the limit of"):
        load_ssp(path, limits={"unpacked": 20 * size})  # 60 copies of the FMU do not fit
    assert tree(tmp) == set()  # every FMU unpacked so far removed, and the SSP's folder
    d = load_ssp(path, limits={"unpacked": 80 * size})
    assert len({b.folder for b in d.blocks.values() if hasattr(b, "folder")}) == 60


def test_an_oversized_ssd_is_refused_from_the_directory(fmu, tmp_path, tmp):
    path = write_zip(tmp_path / "big.ssp", [zeros("SystemStructure.ssd", 100 << 20, exact=False)])
    with pytest.raises(SspError, match=r"its SystemStructure.ssd is 100 MiB, more than the 64 MiB"):
        load_ssp(path, limits={"ratio": 1e6})
    assert tree(tmp) == set()


def test_the_no_step_size_error_leaves_no_folder(fmu, tmp_path, tmp):
    nostep = fmu_zoo.fmu_without_step_size(fmu, tmp_path / "nostep")
    path = tmp_path / "nostep.ssp"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", ssd())
        z.write(nostep, "resources/integrator.fmu")
    with pytest.raises(SspError, match=r"no step size in the SSP or its FMUs; pass load_ssp\(..., dt=...\)"):
        load_ssp(path)
    assert tree(tmp) == set()
    d = load_ssp(path, dt=0.01)
    assert d.experiment["dt"] == 0.01
    blk = d.blocks["a"]
    folder, ssp_folder = blk.folder, blk.path.parent.parent
    assert folder.is_dir() and ssp_folder.is_dir()  # the SSP's files live as long as its FMUs (an export reads them)
    del d, blk
    import gc

    gc.collect()
    assert not folder.exists() and not ssp_folder.exists() and tree(tmp) == set()


def test_many_steps_that_log_little_are_refused_too(fmu, tmp_path, tmp, monkeypatch):
    from diagrams.engine import limits

    monkeypatch.setattr(limits, "MAX_STEPS", 1000)
    with pytest.raises(RunRequestError, match=r"the run would take 1e\+04 master steps of dt = 0.0001 s, more than "
                                              r"the limit"):
        load_ssp(_ssp(tmp_path / "steps.ssp", fmu, ssd(step="1e-4")))
    assert tree(tmp) == set()


def test_run_ssp_refuses_a_hostile_archive_in_one_line(fmu, tmp_path, tmp, capsys):
    from diagrams.__main__ import main

    outside = _ssp(tmp_path / "out.ssp", fmu, ssd(source=str(fmu)))
    assert main(["run-ssp", str(outside), "--out", str(tmp_path / "o1")]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: component 'a': its FMU") and "points outside the archive" in err
    assert "\n" not in err
    forever = _ssp(tmp_path / "forever.ssp", fmu, ssd(stop="1e300"))
    assert main(["run-ssp", str(forever), "--out", str(tmp_path / "o2")]) == 2  # a run that cannot be done
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: forever.ssp: its experiment") and "\n" not in err
    assert tree(tmp) == set() and not (tmp_path / "o1").exists()
