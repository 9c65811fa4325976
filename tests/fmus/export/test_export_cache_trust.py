"""The C statements kept on disk go verbatim into an exported FMU's ``model.c`` and the fused C: an edited
line in a cache others can write is never read (a ``Gain(2.0)`` returned 12345), and a line that is not
the shape the printer writes is refused wherever the cache is (the entry derived again)."""

import json
import logging

import pytest

from blocks import Gain
from fmus.export import fmu_files
from tests.hostile import foreign, run_python


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("DIAGRAMS_CACHE", str(folder))
    return folder


def _model_c() -> str:
    return fmu_files(Gain(2.0))["sources/model.c"].decode()


def _edit(cache, new_line: str) -> None:
    """Every stored line that computes ``y[0]`` replaced by ``new_line``."""
    edited = 0
    for path in (cache / "statements").glob("*.json"):
        lines = json.loads(path.read_bytes())
        if any(line.strip().startswith("y[0] =") for line in lines):
            path.write_text(json.dumps([new_line if line.strip().startswith("y[0] =") else line for line in lines]))
            edited += 1
    assert edited == 1


@pytest.mark.parametrize("how", ["writable by all", "another user's"])
def test_an_edited_line_in_a_cache_others_can_write_never_reaches_model_c(cache, how, caplog):
    assert "    y[0] = p[0]*u[0];" in _model_c()
    _edit(cache, "    y[0] = 12345;")  # the shape of a line: only the ownership tells it from ours
    (cache / "statements").chmod(0o777) if how == "writable by all" else foreign(cache / "statements")
    with caplog.at_level(logging.WARNING):
        text = _model_c()
    assert "12345" not in text and "    y[0] = p[0]*u[0];" in text
    (said,) = [r.getMessage() for r in caplog.records]
    assert said.startswith(f"the cache folder {cache / 'statements'} is not safe"), said


@pytest.mark.parametrize("line", [
    "    y[0] = p[0]*u[0]; } int evil(void) { return 12345;",
    "    y[0] = 12345; /* */",
    "    y[0] = p[0]*u[0];\n#include <stdlib.h>",
    '    y[0] = system("id");',
    "    y[0] = p[0]*u[1000000];",
    "    y[0] = p[0]**(u + 1000000);",  # the array's address: out of bounds with no index
    "    y[0] = exit(0);",
    "    jac[0] = p[0];",  # another destination than the entry's
])
def test_a_line_not_of_the_printers_shape_is_refused_and_derived_again(cache, line, caplog):
    original = _model_c()
    _edit(cache, line)
    with caplog.at_level(logging.WARNING):
        text = _model_c()
    assert text == original
    (said,) = [r.getMessage() for r in caplog.records]
    assert said.startswith("the cache entry ") and said.endswith("): derived again") and "\n" not in said, said
    assert _model_c() == text  # stored anew


def test_the_fused_c_of_an_edited_cache_others_can_write_is_the_gains(cache):
    """A later process fusing a Gain(2.0) on the C backend: the edited line would make it 12345."""
    code = """
        from blocks import Constant, Gain
        from diagrams import Diagram, simulate
        d = Diagram("g")
        d.add("one", Constant(1.5))
        d.add("g", Gain(2.0))
        d.connect("one.y", "g.u")
        print(simulate(d, 0.01, 1e-3, backend="c")["g.y"][-1].tolist())
    """
    env = {"DIAGRAMS_CACHE": str(cache)}
    assert run_python(code, env).stdout.strip() == "[3.0]"
    edited = 0
    for path in (cache / "statements").glob("*.json"):
        lines = json.loads(path.read_bytes())
        if any("*" in line for line in lines):
            path.write_text(json.dumps([line.split("=")[0] + "= 12345;" for line in lines]))
            edited += 1
    assert edited == 1
    (cache / "statements").chmod(0o777)
    run = run_python(code, env)
    assert run.returncode == 0 and run.stdout.strip() == "[3.0]", (run.stdout, run.stderr)
    assert run.stderr.count("is not safe") == 1
