"""The C backend's libraries in the disk cache, under attack: a planted library never loaded, a damaged one
never ``dlopen``-ed (rebuilt instead, said once), a library that cannot be built or loaded a fallback to
Python under ``auto`` and an error naming the cause under ``c``. The cases that killed the interpreter
(SIGBUS) run in a subprocess."""

import json
import logging
import os
import stat
import sys

import numpy as np
import pytest

from diagrams import DiagramError, compile_diagram, simulate
from diagrams.engine import backend as backend_module
from diagrams.engine.backend import NativeBackendWarning
from diagrams.engine.native import compiler, find_compiler
from tests.example_diagrams import loop_diagram
from tests.hostile import DAMAGES, compile_library, damaged, foreign, planting_library, run_python

try:
    find_compiler()
except Exception as exc:  # noqa: BLE001
    pytest.skip(f"no C compiler: {exc}", allow_module_level=True)

pytestmark = pytest.mark.slow  # builds C libraries and runs subprocesses


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A cache of this test's own (made as the code makes it), nothing loaded in this process yet."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("DIAGRAMS_CACHE", str(folder))
    monkeypatch.setattr(compiler, "_LOADED", {})
    monkeypatch.setattr(backend_module, "_warned", False)
    return folder


def _library(cache):
    (so,) = cache.glob("*.so")
    return so


def _run_loop():
    return simulate(loop_diagram(), 0.2, 1e-3, backend="c")


def test_a_library_is_stored_with_its_manifest(cache):
    _run_loop()
    so = _library(cache)
    manifest = json.loads(so.with_suffix(".json").read_text())
    import hashlib
    assert manifest == {"size": so.stat().st_size, "sha256": hashlib.sha256(so.read_bytes()).hexdigest()}
    assert stat.S_IMODE(cache.stat().st_mode) == 0o700


def test_a_planted_library_under_the_predictable_key_is_not_loaded(cache, tmp_path, caplog):
    reference = _run_loop()
    so = _library(cache)
    marker = tmp_path / "ran"
    so.write_bytes(planting_library(tmp_path, marker).read_bytes())  # the key: anyone can compute it
    compiler._LOADED.clear()
    with caplog.at_level(logging.WARNING):
        again = _run_loop()
    assert not marker.exists()
    np.testing.assert_array_equal(again["m.pos"], reference["m.pos"])
    (said,) = [r.getMessage() for r in caplog.records]
    assert said.startswith(f"the cached library {so} is damaged (") and said.endswith("): building it again")
    _, seconds, built = compiler.build_library(compile_diagram(loop_diagram(), 1e-3, backend="c").native.source.text)
    assert not built  # repaired


@pytest.mark.parametrize("how", ["writable by all", "another user's"])
def test_a_cache_others_can_write_is_bypassed(cache, tmp_path, how, caplog):
    """Even with a manifest that matches the planted library: nothing is read from a folder another user
    can write, and nothing written to it."""
    _run_loop()
    so = _library(cache)
    marker = tmp_path / "ran"
    planted = planting_library(tmp_path, marker).read_bytes()
    so.write_bytes(planted)
    import hashlib
    so.with_suffix(".json").write_text(json.dumps({"size": len(planted), "sha256": hashlib.sha256(planted).hexdigest()}))
    if how == "writable by all":
        cache.chmod(0o777)
    else:
        foreign(cache)
    compiler._LOADED.clear()
    before = sorted(p.name for p in cache.iterdir())
    with caplog.at_level(logging.WARNING):
        r = _run_loop()
        _run_loop()
    assert not marker.exists() and r.time[-1] == pytest.approx(0.2)
    assert sorted(p.name for p in cache.iterdir()) == before  # nothing written
    what = "writable by group and others (mode 777)" if how == "writable by all" else "owned by uid 65534, not by you"
    assert len(caplog.records) == 1  # said once
    message = caplog.records[0].getMessage()
    assert message.startswith(f"the cache folder {cache} is not safe") and what in message, message
    assert "\n" not in message


@pytest.mark.parametrize("case", ["truncated", "empty", "garbage"])
def test_a_damaged_cached_library_is_rebuilt_and_the_interpreter_lives(cache, case):
    """A library cut to 4096 bytes killed every later run with SIGBUS (exit 135) and the cache never
    repaired itself; an empty or garbage one raised OSError. Each run in a process of its own."""
    code = """
        from diagrams import simulate
        from tests.example_diagrams import loop_diagram
        r = simulate(loop_diagram(), 0.2, 1e-3, backend="c")
        print("pos", r["m.pos"][-1].tolist())
    """
    env = {"DIAGRAMS_CACHE": str(cache)}
    first = run_python(code, env)
    assert first.returncode == 0, first.stderr
    so = _library(cache)
    so.write_bytes(damaged(so.read_bytes(), case))
    later = run_python(code, env)
    assert later.returncode == 0, (later.returncode, later.stderr)
    assert later.stdout == first.stdout
    (line,) = later.stderr.strip().splitlines()  # said once, in one line
    assert line.startswith(f"the cached library {so} is damaged (") and line.endswith("): building it again")
    assert {"truncated": "is 4096 bytes, its manifest says", "empty": "is 0 bytes, its manifest says",
            "garbage": "its sha256 is not the one its manifest names"}[case] in line, line
    repaired = run_python(code, env)
    assert repaired.returncode == 0 and repaired.stdout == first.stdout and repaired.stderr == ""


def _fake_compiler(tmp_path, payload: bytes):
    """A "compiler" that exits 0 and writes ``payload`` as the library."""
    (tmp_path / "payload.bin").write_bytes(payload)
    script = tmp_path / "fakecc"
    script.write_text(f"#!{sys.executable}\nimport sys, shutil\n"
                      "out = sys.argv[sys.argv.index('-o') + 1]\n"
                      f"shutil.copyfile({str(tmp_path / 'payload.bin')!r}, out)\n")
    script.chmod(0o755)
    return str(script)


@pytest.mark.parametrize("case", ["garbage", "other machine", "truncated"])
def test_a_library_that_cannot_be_loaded_falls_back_under_auto_and_is_named_under_c(cache, tmp_path, monkeypatch,
                                                                                    case):
    good = compile_library(tmp_path).read_bytes()
    payload, word = damaged(good, case), DAMAGES[case]
    monkeypatch.setenv("DIAGRAMS_CC", _fake_compiler(tmp_path, payload))
    with pytest.warns(NativeBackendWarning, match=r"C backend unavailable \(.*is not a loadable library.*\): "
                                                  "running the diagram in Python"):
        r = simulate(loop_diagram(), 0.2, 1e-3, backend="auto")
    assert r.time[-1] == pytest.approx(0.2)
    with pytest.raises(DiagramError) as info:
        compile_diagram(loop_diagram(), 1e-3, backend="c")
    message = str(info.value)
    assert message.startswith("backend 'c': the C compiler") and word in message and "\n" not in message, message
    assert not list(cache.glob("*.so"))  # nothing stored


def test_a_library_that_dlopen_refuses_falls_back_under_auto(cache, tmp_path, monkeypatch):
    """A well-formed library that needs a symbol nothing defines: dlopen's OSError, named."""
    needy = compile_library(tmp_path, "extern double nowhere(double);\ndouble f(double x) { return nowhere(x); }\n",
                            "needy.so")
    import subprocess
    subprocess.run(["cc", "-shared", "-fPIC", "-Wl,-z,now", "-o", str(needy), str(tmp_path / "needy.so.c")],
                   check=True)
    monkeypatch.setenv("DIAGRAMS_CC", _fake_compiler(tmp_path, needy.read_bytes()))
    with pytest.warns(NativeBackendWarning, match=r"could not be loaded.*nowhere"):
        simulate(loop_diagram(), 0.2, 1e-3, backend="auto")
    with pytest.raises(DiagramError, match=r"^backend 'c': the fused library .* could not be loaded: .*nowhere"):
        compile_diagram(loop_diagram(), 1e-3, backend="c")


def test_a_bypassed_cache_builds_in_a_private_place_and_leaves_nothing(cache, tmp_path, monkeypatch):
    cache.mkdir(mode=0o777)
    cache.chmod(0o777)
    private = tmp_path / "tmp"
    private.mkdir()
    monkeypatch.setenv("TMPDIR", str(private))
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", None)
    r = _run_loop()
    assert r.time[-1] == pytest.approx(0.2)
    assert list(cache.iterdir()) == [] and list(private.iterdir()) == []
    assert os.stat(cache).st_mode & 0o777 == 0o777  # left as it was: the user's to repair
