"""``kept``: a slow derivation's expressions stored as their ``srepr`` and read back by a later call."""

import pytest
import sympy as sp

from blocks.symbolic import derivation_cache
from blocks.symbolic.derivation_cache import kept

x = sp.Symbol("x", real=True)
m = sp.Symbol("m", positive=True)


@pytest.fixture(autouse=True)
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("DIAGRAMS_CACHE", str(tmp_path))
    return tmp_path / "derivations"


def never():
    raise AssertionError("derived again")


def test_a_second_call_reads_what_the_first_derived():
    exprs = (sp.trigsimp(sp.sin(x) ** 2 + sp.cos(x) ** 2) * m + sp.Piecewise((x, x > 0), (-x, True)), sp.cos(x) / m)
    assert kept("t.a", lambda: exprs) == exprs
    back = kept("t.a", never)
    assert back == exprs and sp.srepr(back) == sp.srepr(exprs)  # assumptions kept
    assert kept("t.b", lambda: (x,)) == (x,)  # another name, another entry


def test_a_damaged_file_is_derived_again(cache):
    kept("t.a", lambda: (x + 1,))
    (file,) = cache.iterdir()
    file.write_text("Add(Symbol('x'", encoding="utf-8")
    assert kept("t.a", lambda: (x + 2,)) == (x + 2,)
    assert kept("t.a", never) == (x + 2,)  # and stored anew


def test_a_changed_source_is_a_new_key(monkeypatch):
    kept("t.a", lambda: (x,))
    monkeypatch.setattr(derivation_cache, "_code_version", lambda: "another source")
    assert kept("t.a", lambda: (2 * x,)) == (2 * x,)


def test_what_does_not_read_back_as_itself_is_not_stored(cache):
    unevaluated = (sp.Add(x, x, evaluate=False),)  # reads back as 2*x
    assert kept("t.a", lambda: unevaluated) == unevaluated
    unknown = (sp.besselj(0, x),)  # a class the reader does not build
    assert kept("t.b", lambda: unknown) == unknown
    assert not cache.exists() or not any(cache.iterdir())


@pytest.mark.parametrize("planted", [
    "(sympify(\"__import__('pathlib').Path({marker!r}).touch() or x\"),)",  # sympify evaluates its string
    "(Symbol('x', real=True) if Basic.__subclasses__()[0].__init__.__globals__ else x,)",
    "(Add(Symbol('x', real=True), Integer(1)), __import__('os').system('touch ' + {marker!r}))",
])
def test_a_planted_derivation_is_parsed_never_evaluated(cache, tmp_path, planted, caplog):
    """A derivation file is read back by building sympy constructors only: a planted text that ran code
    (``eval`` with sympy's names ran ``id``) is refused and the entry derived again."""
    marker = tmp_path / "ran"
    kept("t.a", lambda: (x + 1,))
    (file,) = cache.iterdir()
    file.write_text(planted.format(marker=str(marker)), encoding="utf-8")
    with caplog.at_level("WARNING"):
        assert kept("t.a", lambda: (x + 2,)) == (x + 2,)
    assert not marker.exists()
    (said,) = [r.getMessage() for r in caplog.records]
    assert said.startswith(f"the cache entry {file} is refused (") and said.endswith("): derived again"), said
    assert kept("t.a", never) == (x + 2,)  # stored anew
