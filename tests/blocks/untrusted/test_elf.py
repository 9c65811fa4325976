"""``check_library``: a shared library refused before ``dlopen`` in one line naming the file and the cause,
where loading it would crash the interpreter (SIGBUS) or fail with a message that names neither; every real
library passes."""

import glob
import io
import os
import sys
import sysconfig

import pytest

from blocks.untrusted.elf import ElfError, check_library, host, library_problem
from tests.hostile import DAMAGES, compile_library, damaged, run_python

if host() is None:
    pytest.skip("this machine's libraries are no ELF", allow_module_level=True)


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    return compile_library(tmp_path_factory.mktemp("elf"))


def test_real_libraries_pass(good):
    """Ours, and every extension module and library of this interpreter (no false alarm)."""
    check_library(good)
    found = sorted(glob.glob(os.path.join(sysconfig.get_paths()["platstdlib"], "lib-dynload", "*.so")))
    found += sorted(glob.glob(os.path.join(sysconfig.get_paths()["purelib"], "numpy*", "**", "*.so"), recursive=True))
    found += sorted(glob.glob(os.path.join(sysconfig.get_config_var("LIBDIR") or "/usr/lib", "*.so*")))[:50]
    found = [p for p in found if os.path.isfile(p)]
    assert len(found) > 10
    for path in found:
        check_library(path)


@pytest.mark.parametrize("case", DAMAGES)
def test_a_damaged_library_is_refused_in_one_line(good, tmp_path, case):
    path = tmp_path / "bad.so"
    path.write_bytes(damaged(good.read_bytes(), case))
    with pytest.raises(ElfError) as info:
        check_library(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and DAMAGES[case] in message and "\n" not in message, message


def test_another_machine_is_named_as_such(good, tmp_path):
    path = tmp_path / "other.so"
    path.write_bytes(damaged(good.read_bytes(), "other machine"))
    with pytest.raises(ElfError, match=r"it is built for (AArch64 \(e_machine 183\)|x86-64 \(e_machine 62\)); "
                                       r"this interpreter runs on "):
        check_library(path)


def test_what_is_no_file_is_refused_without_blocking(tmp_path):
    with pytest.raises(ElfError, match="cannot be opened"):
        check_library(tmp_path / "missing.so")
    with pytest.raises(ElfError, match="is not a regular file"):
        check_library(tmp_path)
    fifo = tmp_path / "fifo.so"
    os.mkfifo(fifo)
    with pytest.raises(ElfError, match="is not a regular file"):
        check_library(fifo)  # no writer: a blocking open would wait forever


def test_every_cut_of_a_real_library_is_refused_or_loads(good):
    """Each prefix of a real library at a 256-byte stride: the check says no, except for a whole file."""
    data = good.read_bytes()
    for n in range(0, len(data), 256):
        assert library_problem(io.BytesIO(data[:n]), n) is not None, n
    assert library_problem(io.BytesIO(data), len(data)) is None


@pytest.mark.slow
def test_dlopen_of_what_passes_never_crashes(good, tmp_path):
    """In a process of its own: every damaged library the check lets through loads (none does), and what
    it refuses is never handed to dlopen; the process ends normally."""
    cases = {}
    for case in DAMAGES:
        path = tmp_path / f"{case.replace(' ', '_')}.so"
        path.write_bytes(damaged(good.read_bytes(), case))
        cases[case] = str(path)
    run = run_python(f"""
        import ctypes
        from blocks.untrusted.elf import ElfError, check_library
        for case, path in {cases!r}.items():
            try:
                check_library(path)
            except ElfError as exc:
                print("refused", case)
                continue
            ctypes.CDLL(path)
            print("loaded", case)
    """)
    assert run.returncode == 0, (run.returncode, run.stderr)
    assert run.stdout.split("\n")[:-1] == [f"refused {case}" for case in DAMAGES]
    assert sys.executable
