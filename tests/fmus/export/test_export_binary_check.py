"""An exported FMU never leaves with a binary the importer would refuse: what the build puts in
``binaries/`` is checked as a library this interpreter can load (``blocks.untrusted.elf``)."""

import pytest

from blocks import Gain
from fmus.export import FMUBuildError, build, export_fmu
from tests.hostile import compile_library


@pytest.mark.parametrize("case, says", [("empty", "it is empty"), ("cut", "it is cut short"),
                                        ("none", "gave no file in binaries/")])
def test_a_build_that_writes_no_loadable_library_is_refused(monkeypatch, tmp_path, case, says):
    payload = {"empty": b"", "cut": None, "none": None}[case]
    if case == "cut":
        payload = compile_library(tmp_path).read_bytes()[:40]
    def fake_run(command, what, plant):  # a tool chain that "succeeds" and writes a damaged binary
        if what == "compilation" and payload is not None:
            stage = next(tmp_path.glob("fmu-*/fmu"))
            (stage / "binaries" / "linux64").mkdir(parents=True, exist_ok=True)
            (stage / "binaries" / "linux64" / "gain.so").write_bytes(payload)

    monkeypatch.setattr(build, "_run", fake_run)
    monkeypatch.setattr(build, "_find_cmake", lambda: "cmake")
    monkeypatch.setattr(build, "_check_compiler", lambda: None)
    with pytest.raises(FMUBuildError) as info:
        export_fmu(Gain(2.0), tmp_path / "gain.fmu", name="gain", work_dir=tmp_path)
    message = str(info.value)
    assert message.startswith("building the FMU binary of model 'gain' gave ") and says in message, message
    assert not (tmp_path / "gain.fmu").exists()
