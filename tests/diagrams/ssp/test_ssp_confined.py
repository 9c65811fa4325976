"""An SSP reaches nothing outside its archive (#27): a component's ``source``, a ParameterBinding's and a
ParameterMapping's ``source`` resolve inside the archive after normalisation, or are refused naming the
reference, with the same words whether the file outside exists or not; ``allow_outside=True`` reads the
user's own files. The zip's entries cannot leave the extraction folder, links are refused, and XML with a
document type (external entities, entity expansion) is refused before any parser sees it.

Reproduced first: ``source="/abs/x.fmu"`` and ``"../../x.fmu"`` loaded and ran that FMU, a ParameterBinding
``source`` outside set the parameter from the file, and the messages told whether a path existed.
"""

import time
import zipfile

import pytest

from diagrams import simulate
from diagrams.ssp import SspError, load_ssp
from tests.hostile_archives import deflated, ssd, ssv, stored, symlink, tree, write_zip


def _ssp(path, fmu, *, source="resources/integrator.fmu", binding=None, mapping=None, extra=()):
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", ssd(source, binding, mapping))
        z.write(fmu, "resources/integrator.fmu")
        for name, data in extra:
            z.writestr(name, data)
    return path


def _outside_fmu(tmp_path, fmu):
    """A copy of the FMU outside the archive, at tmp_path/outside/x.fmu (what the references aim at)."""
    target = tmp_path / "outside" / "x.fmu"
    target.parent.mkdir(exist_ok=True)
    target.write_bytes(fmu.read_bytes())
    return target


@pytest.mark.parametrize("kind", ["absolute", "dotdot", "file-uri"])
def test_a_component_source_outside_the_archive_is_refused_naming_it(tmp_path, tmp, fmu, kind):
    target = _outside_fmu(tmp_path, fmu)
    source = {"absolute": str(target), "dotdot": "../../outside/x.fmu", "file-uri": target.as_uri()}[kind]
    path = _ssp(tmp_path / "reach.ssp", fmu, source=source)
    with pytest.raises(SspError) as err:
        load_ssp(path)
    text = str(err.value)
    assert f"component 'a': its FMU {source!r} points outside the archive" in text, text
    assert "allow_outside=True" in text and "\n" not in text


@pytest.mark.parametrize("kind", ["absolute", "dotdot"])
def test_a_parameter_file_outside_the_archive_is_refused_naming_it(tmp_path, tmp, fmu, kind):
    values = tmp_path / "outside" / "p.ssv"
    values.parent.mkdir()
    values.write_bytes(ssv(7.0))
    source = str(values) if kind == "absolute" else "../../outside/p.ssv"
    path = _ssp(tmp_path / "param.ssp", fmu, binding=source)
    with pytest.raises(SspError, match=rf"component 'a': its file {source!r} points outside the archive"):
        load_ssp(path)
    mapped = _ssp(tmp_path / "mapped.ssp", fmu, binding="resources/p.ssv", mapping=source,
                  extra=[("resources/p.ssv", ssv(7.0))])
    with pytest.raises(SspError, match=rf"its file {source!r} points outside the archive"):
        load_ssp(mapped)


def test_the_refusal_does_not_tell_whether_the_path_outside_exists(tmp_path, tmp, fmu):
    there = _outside_fmu(tmp_path, fmu)
    missing = there.with_name("y.fmu")
    messages = []
    for target in (there, missing):
        with pytest.raises(SspError) as err:
            load_ssp(_ssp(tmp_path / f"{target.stem}.ssp", fmu, source=str(target)))
        messages.append(str(err.value).replace(target.name, "NAME").replace(f"{target.stem}.ssp", "SSP"))
    assert messages[0] == messages[1]
    for ref in ("../../outside/x.fmu", "../../outside/y.fmu"):
        with pytest.raises(SspError, match="points outside the archive"):
            load_ssp(_ssp(tmp_path / "rel.ssp", fmu, source=ref))


def test_allow_outside_reads_the_users_own_files(tmp_path, tmp, fmu):
    target = _outside_fmu(tmp_path, fmu)
    d = load_ssp(_ssp(tmp_path / "uri.ssp", fmu, source=target.as_uri()), allow_outside=True)
    assert d.blocks["a"].path == target
    res = simulate(d, 0.1, 0.01)
    assert res.time[-1] == pytest.approx(0.1)


@pytest.mark.parametrize("source", ["resources/../resources/integrator.fmu", "./resources/integrator.fmu",
                                    "file:resources/integrator.fmu", "resources//integrator.fmu"])
def test_a_reference_inside_the_archive_after_normalisation_loads(tmp_path, tmp, fmu, source):
    d = load_ssp(_ssp(tmp_path / "inside.ssp", fmu, source=source))
    assert d.blocks["a"].path.name == "integrator.fmu"


@pytest.mark.parametrize("name", ["../evil.txt", "/tmp/evil.txt", "a/../../evil.txt", "..\\evil.txt",
                                  "C:/evil.txt"])
def test_no_zip_entry_is_written_outside_the_extraction_folder(tmp_path, tmp, fmu, name):
    path = tmp_path / "evil.ssp"
    entries = [stored("SystemStructure.ssd", ssd()), stored("resources/integrator.fmu", fmu.read_bytes()),
               stored(name, b"escaped")]
    write_zip(path, entries)
    before = tree(tmp_path)
    with pytest.raises(SspError) as err:
        load_ssp(path)
    assert repr(name) in str(err.value) and "\n" not in str(err.value)
    assert tree(tmp_path) == before  # nothing written anywhere, nothing left in the temporary folder
    assert not (tmp_path / "evil.txt").exists() and not (tmp_path.parent / "evil.txt").exists()


def test_a_symbolic_link_in_the_archive_is_refused(tmp_path, tmp, fmu):
    path = write_zip(tmp_path / "link.ssp", [stored("SystemStructure.ssd", ssd()),
                                             symlink("resources/integrator.fmu", str(fmu))])
    with pytest.raises(SspError, match=r"entry 'resources/integrator.fmu' is a symbolic link"):
        load_ssp(path)
    assert list(tmp.iterdir()) == []


def test_an_ssd_beside_its_files_is_confined_to_its_folder(tmp_path, tmp, fmu):
    folder = tmp_path / "plain"
    (folder / "resources").mkdir(parents=True)
    (folder / "resources" / "integrator.fmu").write_bytes(fmu.read_bytes())
    (folder / "SystemStructure.ssd").write_bytes(ssd())
    assert load_ssp(folder / "SystemStructure.ssd").blocks["a"].path.name == "integrator.fmu"
    target = _outside_fmu(tmp_path, fmu)
    (folder / "resources" / "link.fmu").symlink_to(target)  # a link out of the folder
    (folder / "SystemStructure.ssd").write_bytes(ssd("resources/link.fmu"))
    with pytest.raises(SspError, match=r"its FMU 'resources/link.fmu' points outside the archive"):
        load_ssp(folder / "SystemStructure.ssd")
    assert load_ssp(folder / "SystemStructure.ssd", allow_outside=True).blocks["a"].path.name == "link.fmu"


XXE = b"""<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE ssd:SystemStructureDescription [<!ENTITY secret SYSTEM "file://{secret}">]>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="&secret;"
    version="1.0"><ssd:System name="root"/></ssd:SystemStructureDescription>
"""
LAUGHS = b"""<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
<!ENTITY lol4 "&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;">
<!ENTITY lol5 "&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;&lol4;">
<!ENTITY lol6 "&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;&lol5;">
<!ENTITY lol7 "&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;&lol6;">
<!ENTITY lol8 "&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;&lol7;">
<!ENTITY lol9 "&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;&lol8;">]>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="&lol9;"
    version="1.0"><ssd:System name="root"/></ssd:SystemStructureDescription>
"""


@pytest.mark.parametrize("validate", [True, False])
def test_external_entities_and_entity_expansion_are_refused(tmp_path, tmp, fmu, validate):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET")
    for name, data in (("xxe", XXE.replace(b"{secret}", str(secret).encode())), ("laughs", LAUGHS)):
        path = write_zip(tmp_path / f"{name}.ssp", [deflated("SystemStructure.ssd", data)])
        t = time.perf_counter()
        with pytest.raises(SspError, match="document type declaration") as err:
            load_ssp(path, validate=validate)
        assert time.perf_counter() - t < 5 and "TOP-SECRET" not in str(err.value)
    values = tmp_path / "in.ssp"
    write_zip(values, [stored("SystemStructure.ssd", ssd(binding="resources/p.ssv")),
                       stored("resources/integrator.fmu", fmu.read_bytes()),
                       stored("resources/p.ssv", LAUGHS)])
    with pytest.raises(SspError, match=r"component 'a': 'resources/p.ssv': it has a document type declaration"):
        load_ssp(values, validate=validate)
    assert list(tmp.iterdir()) == []
