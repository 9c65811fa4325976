"""The C statements kept on disk: keyed by the expressions' trees and the call's options, read back by a
later call instead of derived, derived again when the file is damaged."""

import json

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from blocks.symbolic import statement_cache
from blocks.symbolic.ccode import _statements, c_statements
from blocks.symbolic.disk_cache import write_atomically
from blocks.symbolic.statement_cache import cached, fingerprint

x, y = sp.symbols("x y")


def anything(lines, names):
    """A check that takes any lines (these tests are about the keys and the files)."""
    return None


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("DIAGRAMS_CACHE", str(tmp_path))
    return tmp_path / "statements"


def test_fingerprint_is_the_tree_not_the_object():
    a = sp.sin(x) * sp.exp(-y) + x ** sp.Rational(7, 9)
    b = sp.exp(-sp.Symbol("y")) * sp.sin(sp.Symbol("x")) + sp.Symbol("x") ** sp.Rational(7, 9)
    assert fingerprint([a]) == fingerprint([b])
    assert len(set(fingerprint([x - y, y - x, x + y, sp.Symbol("x", real=True) - y, sp.Float(0.1) * x,
                                sp.Float("0.10000000000000002") * x]))) == 6


_leaves = st.sampled_from([x, y, sp.Symbol("x", positive=True), sp.Integer(2), sp.Rational(1, 3), sp.Float(0.5)])
_trees = st.recursive(_leaves, lambda kids: st.one_of(
    st.tuples(kids, kids).map(lambda p: p[0] + p[1]), st.tuples(kids, kids).map(lambda p: p[0] * p[1]),
    kids.map(sp.sin), kids.map(lambda e: sp.Abs(e, evaluate=False)),
    st.tuples(kids, kids).map(lambda p: sp.Max(p[0], p[1], evaluate=False))), max_leaves=8)


@settings(max_examples=60, deadline=None)
@given(_trees, _trees)
def test_fingerprints_are_equal_exactly_where_the_trees_are(a, b):
    assert (fingerprint([a]) == fingerprint([b])) == (sp.srepr(a) == sp.srepr(b))


def test_a_second_call_reads_the_file(cache):
    calls = []

    def derive():
        calls.append(1)
        return ["    y[0] = x;"]

    assert cached([x], ("o",), derive, anything) == ["    y[0] = x;"]
    assert cached([sp.Symbol("x")], ("o",), derive, anything) == ["    y[0] = x;"] and len(calls) == 1
    cached([x], ("other options",), derive, anything)
    cached([y], ("o",), derive, anything)
    assert len(calls) == 3 and len(list(cache.glob("*.json"))) == 3


def test_a_damaged_file_is_derived_again(cache):
    cached([x], (), lambda: ["a"], anything)
    (path,) = cache.glob("*.json")
    for damage in (b"[\"a\", ", b"{\"a\": 1}", b"[1, 2]"):
        path.write_bytes(damage)
        assert cached([x], (), lambda: ["b"], anything) == ["b"]
        assert json.loads(path.read_bytes()) == ["b"]


def test_c_statements_from_the_cache_are_the_derived_ones(cache):
    exprs = [sp.sin(x) ** 2 + sp.cos(x) * y, sp.sin(x) ** 2 - y, sp.Integer(0)]
    fresh = _statements(exprs, ["a", "b", "c"], True, "t", "  ", {x: sp.Symbol("X[0]")})
    for _ in range(2):
        assert c_statements(exprs, ["a", "b", "c"], True, indent="  ", rename={x: sp.Symbol("X[0]")}) == fresh
    assert len(list(cache.glob("*.json"))) == 1
    assert c_statements(exprs, ["a", "b", "c"], True, indent="  ", rename={x: sp.Symbol("X[1]")}) != fresh


def test_a_changed_printer_is_another_key(cache, monkeypatch):
    cached([x], (), lambda: ["old"], anything)
    monkeypatch.setattr(statement_cache, "_code_version", lambda: "another printer")
    assert cached([x], (), lambda: ["new"], anything) == ["new"]


def test_write_atomically_leaves_no_partial_file(tmp_path):
    target = tmp_path / "f.bin"
    write_atomically(target, b"one")
    write_atomically(target, b"two")
    assert target.read_bytes() == b"two" and [p.name for p in tmp_path.iterdir()] == ["f.bin"]


def test_write_atomically_from_threads_at_once(tmp_path):
    """Threads writing one file at once (FMUs exported in parallel derive the same statements)."""
    from concurrent.futures import ThreadPoolExecutor

    target = tmp_path / "f.bin"
    with ThreadPoolExecutor(8) as pool:
        list(pool.map(lambda k: write_atomically(target, bytes([k % 7]) * 100000), range(64)))
    assert len(set(target.read_bytes())) == 1 and [p.name for p in tmp_path.iterdir()] == ["f.bin"]


def test_the_names_a_line_may_read_are_the_symbols_and_elements_not_the_arrays():
    p = sp.IndexedBase("p")
    names = set()
    fingerprint([x * p[3] + sp.Symbol("X[0]")], names)
    assert names == {"x", "p[3]", "X[0]"}
