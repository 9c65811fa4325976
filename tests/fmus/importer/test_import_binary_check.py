"""An FMU's binary checked before anything ``dlopen``-s it: a damaged library, or one built for another machine,
refused by ``FmuBlock()`` in one line naming the FMU and the file, never a crash of the interpreter (a
truncated library passed ``FmuBlock()`` and killed ``simulate`` with SIGBUS; one for another machine was
"No such file or directory"). The cases that crashed run in a subprocess."""

import shutil
import zipfile

import pytest

fmpy = pytest.importorskip("fmpy")

from fmus import FmuBlock, FmuError  # noqa: E402
from tests.fmus import fmu_zoo  # noqa: E402
from tests.hostile import DAMAGES, damaged, run_python  # noqa: E402

pytestmark = pytest.mark.slow  # builds zoo FMUs, runs subprocesses


@pytest.fixture(scope="module")
def integrators(tmp_path_factory):
    folder = tmp_path_factory.mktemp("integrators")
    return {version: fmu_zoo.build("Integrator", version, folder) for version in ("2.0", "3.0")}


def _binary_entry(fmu) -> str:
    with zipfile.ZipFile(fmu) as z:
        (entry,) = [n for n in z.namelist() if n.startswith("binaries/") and n.endswith(".so")]
    return entry


def with_binary(fmu, out, data: bytes):
    """A copy of ``fmu`` whose binary for this platform holds ``data``."""
    entry = _binary_entry(fmu)
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            dst.writestr(info, data if info.filename == entry else src.read(info.filename))
    return out


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("case", DAMAGES)
def test_a_damaged_binary_is_refused_naming_the_fmu_and_the_file(integrators, tmp_path, version, case):
    fmu = integrators[version]
    entry = _binary_entry(fmu)
    with zipfile.ZipFile(fmu) as z:
        data = damaged(z.read(entry), case)
    bad = with_binary(fmu, tmp_path / f"Bad-{version}.fmu", data)
    with pytest.raises(FmuError) as info:
        FmuBlock(bad)
    message = str(info.value)
    assert message.startswith(f"'Bad-{version}.fmu': its binary {entry} cannot be loaded: "), message
    assert DAMAGES[case] in message and "\n" not in message, message


def test_the_good_binaries_pass(integrators):
    for fmu in integrators.values():
        FmuBlock(fmu)


def test_a_truncated_binary_never_reaches_dlopen(integrators, tmp_path):
    """In a process of its own: ``simulate`` died in ctypes with SIGBUS."""
    fmu = integrators["2.0"]
    with zipfile.ZipFile(fmu) as z:
        data = z.read(_binary_entry(fmu))[:4096]
    bad = with_binary(fmu, tmp_path / "Truncated.fmu", data)
    run = run_python(f"""
        from blocks import Constant
        from diagrams import Diagram, simulate
        from fmus import FmuBlock, FmuError
        try:
            block = FmuBlock({str(bad)!r}, interface="cs", step_size=0.1)
        except FmuError as exc:
            print("refused:", exc)
        else:
            d = Diagram()
            d.add("one", Constant(1.0))
            d.add("fmu", block)
            d.connect("one.y", "fmu.u", check_units=False)
            simulate(d, 1.0, 0.1)
            print("ran")
    """)
    assert run.returncode == 0, (run.returncode, run.stderr)
    assert run.stdout.startswith("refused: 'Truncated.fmu': its binary"), run.stdout


def test_a_binary_damaged_after_the_block_was_made_is_refused_when_it_starts(integrators, tmp_path):
    """The FMU file is read once, at ``FmuBlock()``: replacing it afterwards changes nothing the block runs;
    the library unpacked then is checked again before each ``dlopen``, so one damaged in the unpacked folder
    since is refused at ``start``."""
    path = tmp_path / "Changing.fmu"
    shutil.copyfile(integrators["2.0"], path)
    run = run_python(f"""
        import os, zipfile
        from fmus import FmuBlock, FmuError
        block = FmuBlock({str(path)!r}, interface="cs", step_size=0.1)
        entry = [n for n in zipfile.ZipFile({str(path)!r}).namelist() if n.endswith(".so")][0]
        data = zipfile.ZipFile({str(path)!r}).read(entry)
        with zipfile.ZipFile({str(path)!r}) as src, zipfile.ZipFile({str(tmp_path / 'x.fmu')!r}, "w") as dst:
            for info in src.infolist():
                dst.writestr(info, data[:4096] if info.filename == entry else src.read(info.filename))
        os.replace({str(tmp_path / 'x.fmu')!r}, {str(path)!r})
        block.start(0.0)  # what was unpacked at FmuBlock(): the file replaced since is not read
        block.stop()
        print("ran")
        library = block.folder / entry
        library.write_bytes(library.read_bytes()[:4096])
        try:
            block.start(0.0)
        except FmuError as exc:
            print("refused:", exc)
    """)
    assert run.returncode == 0, (run.returncode, run.stderr)
    lines = run.stdout.strip().splitlines()
    assert lines[0] == "ran" and lines[1].startswith("refused: FMU 'Integrator': its binary "), run.stdout
    assert "past the end" in lines[1] and len(lines) == 2
