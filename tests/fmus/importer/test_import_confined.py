"""An FMU's entries cannot leave its folder and its model description cannot reach out (#27, kept tested):
names with '..', absolute names, links are refused naming the entry, nothing is written outside; a
modelDescription.xml with a document type (an external entity, entity expansion) is refused before FMPy
parses it, without quoting what the entity would read."""

import time

import pytest

from fmus import FmuBlock, FmuError
from tests.hostile_archives import entries_of, model_description, stored, symlink, tree, write_zip


@pytest.mark.parametrize("name", ["../../evil.so", "/tmp/evil.so", "binaries/../../evil.so", "binaries\\..\\..\\e"])
def test_an_entry_that_would_leave_the_folder_is_refused(fmu, tmp_path, tmp, name):
    path = write_zip(tmp_path / "slip.fmu", entries_of(fmu) + [stored(name, b"\x7fELF")])
    before = tree(tmp_path)
    with pytest.raises(FmuError, match=rf"'slip.fmu': entry {name!r}".replace("\\", "\\\\")):
        FmuBlock(path)
    assert tree(tmp_path) == before and not (tmp_path / "evil.so").exists()


def test_a_library_that_is_a_link_is_refused(fmu, tmp_path, tmp):
    entries = [symlink(e.name, "/usr/lib/x86_64-linux-gnu/libc.so.6") if e.name.endswith(".so") else e
               for e in entries_of(fmu)]
    with pytest.raises(FmuError, match=r"entry 'binaries/.*\.so' is a symbolic link"):
        FmuBlock(write_zip(tmp_path / "link.fmu", entries))
    assert tree(tmp) == set()


@pytest.mark.parametrize("validate", [True, False])
def test_a_model_description_with_entities_is_refused_before_parsing(fmu, tmp_path, tmp, validate):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET")
    md = model_description(fmu)
    xxe = md.replace('<fmiModelDescription', f'<!DOCTYPE x [<!ENTITY s SYSTEM "file://{secret}">]>\n'
                                             '<fmiModelDescription', 1).replace('modelName="Integrator"',
                                                                                'modelName="&s;"')
    laughs = md.replace('<fmiModelDescription', '<!DOCTYPE x [<!ENTITY a "aaaaaaaaaa">' + "".join(
        f'<!ENTITY {chr(98 + i)} "{("&" + chr(97 + i) + ";") * 10}">' for i in range(9)) + ']>\n<fmiModelDescription',
                        1).replace('modelName="Integrator"', 'modelName="&j;"')
    for name, text in (("xxe", xxe), ("laughs", laughs)):
        entries = [stored("modelDescription.xml", text.encode()) if e.name == "modelDescription.xml" else e
                   for e in entries_of(fmu)]
        t = time.perf_counter()
        with pytest.raises(FmuError, match=rf"'{name}.fmu': modelDescription.xml is refused: it has a document type "
                                           r"declaration") as err:
            FmuBlock(write_zip(tmp_path / f"{name}.fmu", entries), validate=validate)
        assert time.perf_counter() - t < 5 and "TOP-SECRET" not in str(err.value)
    assert tree(tmp) == set()
