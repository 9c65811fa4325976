"""Unbounded work from a small FMU is refused before it starts (#27), and the FMU is unpacked once.

Reproduced first: a 2 MB FMU expanding to 2 GiB passed ``FmuBlock()`` and was unpacked again at every
``start()`` (20 s each); a 2 GiB modelDescription.xml took 4.2 GB of memory; 10^4 structured variable names
took 70 s to validate (10^6: hours); every start unpacked the whole FMU again.
"""

import time

import pytest

from fmus import FmuBlock, FmuError
from tests.hostile_archives import entries_of, model_description, rewritten, stored, tree, write_zip, zeros


def test_a_zip_bomb_fmu_is_refused_before_anything_is_written(fmu, tmp_path, tmp):
    bomb = rewritten(fmu, tmp_path / "bomb.fmu", extra=[zeros("resources/table.bin", 2 << 30, exact=False)])
    assert bomb.stat().st_size < 3 << 20
    t = time.perf_counter()
    with pytest.raises(FmuError, match=r"'bomb.fmu': entry 'resources/table.bin' would unpack to 2 GiB from "
                                       r"2.0\d* MiB, more than 200 times its compressed size") as err:
        FmuBlock(bomb)
    assert time.perf_counter() - t < 2 and "\n" not in str(err.value)
    assert tree(tmp) == set()  # nothing written, nothing left
    with pytest.raises(FmuError, match=r"it would unpack to 2 GiB, more than the 1 GiB left of the limit of 1 GiB "
                                       r"\(limits=\{'unpacked': \.\.\.\} or DIAGRAMS_MAX_UNPACKED raises it\)"):
        FmuBlock(bomb, limits={"ratio": 1e6})
    assert tree(tmp) == set()


def test_limits_change_per_call_and_by_environment(fmu, tmp_path, tmp, monkeypatch):
    noise = stored("resources/noise.bin", bytes(range(256)) * 8192)  # 2 MiB, stored
    path = rewritten(fmu, tmp_path / "noise.fmu", extra=[noise])
    assert FmuBlock(path).inputs[0].name == "u"
    with pytest.raises(FmuError, match=r"more than the 1 MiB left of the limit of 1 MiB"):
        FmuBlock(path, limits={"unpacked": 1 << 20})
    monkeypatch.setenv("DIAGRAMS_MAX_UNPACKED", str(1 << 20))
    with pytest.raises(FmuError, match=r"limit of 1 MiB"):
        FmuBlock(path)
    assert FmuBlock(path, limits={"unpacked": 8 << 20}).outputs[0].name == "x"
    monkeypatch.setenv("DIAGRAMS_MAX_ENTRIES", "2")
    with pytest.raises(FmuError, match=r"it declares 3 entries, more than the 2 left of the limit of 2"):
        FmuBlock(path, limits={"unpacked": 8 << 20})
    assert tree(tmp) == set()


def test_an_oversized_model_description_is_refused_from_the_directory(fmu, tmp_path, tmp):
    entries = [e for e in entries_of(fmu) if e.name != "modelDescription.xml"]
    path = write_zip(tmp_path / "big.fmu", entries + [zeros("modelDescription.xml", 100 << 20, exact=False)])
    t = time.perf_counter()
    with pytest.raises(FmuError, match=r"'big.fmu': its modelDescription.xml is 100 MiB, more than the 64 MiB an XML "
                                       r"document may have \(limits=\{'xml': \.\.\.\} or DIAGRAMS_MAX_XML"):
        FmuBlock(path, limits={"ratio": 1e6})
    assert time.perf_counter() - t < 2 and tree(tmp) == set()


def _many(fmu, n: int, named=lambda i: f"p{i}") -> str:
    extra = "".join(f'<ScalarVariable name="{named(i)}" valueReference="{100 + i}" causality="parameter" '
                    f'variability="fixed"><Real start="1"/></ScalarVariable>\n' for i in range(n))
    return model_description(fmu).replace("</ModelVariables>", extra + "</ModelVariables>")


def test_more_variables_than_the_limit_are_refused_before_parsing(fmu, tmp_path, tmp):
    path = rewritten(fmu, tmp_path / "many.fmu", _many(fmu, 200_000))
    t = time.perf_counter()
    with pytest.raises(FmuError, match=r"'many.fmu' declares 200004 variables, more than the limit of 100000 "
                                       r"\(limits=\{'variables': \.\.\.\} or DIAGRAMS_MAX_VARIABLES"):
        FmuBlock(path)
    assert time.perf_counter() - t < 5 and tree(tmp) == set()


def test_validating_structured_names_costs_little(fmu, tmp_path, tmp):
    md = _many(fmu, 3000, named=lambda i: f"body.p{i}[{i % 7 + 1}]")
    t = time.perf_counter()
    blk = FmuBlock(rewritten(fmu, tmp_path / "names.fmu", md))  # FMPy's parser alone: some 20 s
    assert time.perf_counter() - t < 10 and len(blk.md.modelVariables) == 3004
    bad = md.replace('name="body.p5[6]"', 'name="body.5p"')
    with pytest.raises(FmuError, match=r"breaks a rule of the FMI standard: \"body.5p\" .* is not a legal variable "
                                       r"name for naming convention \"structured\""):
        FmuBlock(rewritten(fmu, tmp_path / "bad.fmu", bad))


def test_array_sizes_and_event_indicators_are_bounded(tmp_path_factory, tmp_path, tmp, fmu):
    from tests.fmus import fmu_zoo

    space = fmu_zoo.build("StateSpace", "3.0", tmp_path_factory.mktemp("statespace"))
    with pytest.raises(FmuError, match=r"its variables hold \d+ values \(their arrays' sizes\), more than the limit "
                                       r"of 100000"):
        FmuBlock(space, parameters={"n": 10 ** 6})
    md = model_description(space).replace('name="n" valueReference="2" causality="structuralParameter"',
                            'name="n" valueReference="2" causality="structuralParameter"', 1)
    huge = md.replace('start="2"', 'start="1000000000"', 1)
    with pytest.raises(FmuError, match=r"variable 'n': an array size \(a dimension's value reference\) of start "
                                       r"'1000000000', not a whole number from 0 to the limit of 100000 values"):
        FmuBlock(rewritten(space, tmp_path / "huge.fmu", huge), validate=False)
    events = model_description(fmu).replace('numberOfEventIndicators="0"', 'numberOfEventIndicators="1000000000000"')
    with pytest.raises(FmuError, match=r"numberOfEventIndicators=1000000000000 is not a whole number from 0 to the "
                                       r"limit of 100000"):
        FmuBlock(rewritten(fmu, tmp_path / "events.fmu", events), validate=False)
    assert tree(tmp) == set()


@pytest.mark.parametrize("old, new, why", [
    ('<Real start="0"/></ScalarVariable>\n    <!-- index 3', '<Real start="abc"/></ScalarVariable>\n    <!-- index 3',
     r"variable 'u': start='abc' is not a finite Real value"),
    ('<Real start="0"/></ScalarVariable>\n    <!-- index 3', '<Real start="INF"/></ScalarVariable>\n    <!-- index 3',
     r"variable 'u': start='INF' is not a finite Real value"),
    ('stepSize="0.01"', 'stepSize="0"', r"DefaultExperiment stepSize='0' must be > 0"),
    ('stepSize="0.01"', 'stepSize="1e999"', r"DefaultExperiment stepSize='1e999' is not a finite number"),
    ('stopTime="2"', 'stopTime="soon"', r"DefaultExperiment stopTime='soon' is not a finite number"),
    ('name="u" valueReference="1"', 'name="u" valueReference="99999999999"',
     r"variable 'u': valueReference 99999999999 is not a 32-bit unsigned integer"),
    ('<CoSimulation modelIdentifier="Integrator"', '<CoSimulation modelIdentifier="../../tmp/x"',
     r"modelIdentifier '../../tmp/x' is not a C identifier"),
    ('<BaseUnit s="1"/>', '<BaseUnit s="1" factor="0"/>', r"unit 's': BaseUnit factor=0.0 offset=0.0 must be finite"),
])
def test_the_values_the_importer_uses_are_checked_naming_the_attribute(fmu, tmp_path, tmp, old, new, why):
    md = model_description(fmu)
    assert old in md
    with pytest.raises(FmuError, match=rf"'bad.fmu': {why}") as err:
        FmuBlock(rewritten(fmu, tmp_path / "bad.fmu", md.replace(old, new, 1)), validate=False)
    assert "\n" not in str(err.value)
    assert tree(tmp) == set()


def test_the_fmu_is_unpacked_once_and_reused_across_starts(fmu, tmp, monkeypatch):
    from blocks.untrusted.archive import Archive

    calls = []
    unpack = Archive.unpack
    monkeypatch.setattr(Archive, "unpack", lambda self, folder: calls.append(folder) or unpack(self, folder))
    blk = FmuBlock(fmu)
    folder = blk.folder
    for _ in range(5):
        blk.start(0.0)
        blk.do_step(0.0, 0.1, ([1.0],))
        assert blk.compute_outputs(0.1, None, None) == ([pytest.approx(0.1)],)
        blk.stop()
        assert blk.folder == folder and folder.is_dir()
    assert len(calls) == 1
    blk.close()
    assert not folder.exists() and tree(tmp) == set()
    with pytest.raises(FmuError, match=r"its unpacked files are gone \(close\(\) was called"):
        blk.start(0.0)
