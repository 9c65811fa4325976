"""``lines_problem``: the C statements the printer writes pass the check; a line that could be more than an
assignment of an arithmetic expression over the entry's names is refused, naming the line and why."""

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from blocks.symbolic import ccode
from blocks.symbolic.ccode import _statements
from blocks.symbolic.random import pcg64_uniform
from blocks.untrusted.c_lines import line_problem, lines_problem

a, b = sp.symbols("a b", positive=True)
c = sp.Symbol("int", positive=True)  # a C keyword: printed int_
u = sp.IndexedBase("u", shape=(3,))

_leaves = st.sampled_from([a, b, c, sp.Integer(3), sp.Rational(1, 3), sp.Float(2.5e-7), sp.pi, sp.E, sp.sqrt(2)])
_trees = st.recursive(_leaves, lambda kids: st.one_of(
    st.tuples(kids, kids).map(lambda p: p[0] + p[1]), st.tuples(kids, kids).map(lambda p: p[0] * p[1]),
    st.tuples(kids, kids).map(lambda p: p[0] / p[1]), st.tuples(kids, kids).map(lambda p: p[0] ** p[1]),
    kids.map(sp.sin), kids.map(sp.exp), kids.map(sp.Abs), kids.map(sp.sign), kids.map(sp.floor), kids.map(sp.atan),
    st.tuples(kids, kids).map(lambda p: sp.Max(p[0], p[1])), st.tuples(kids, kids).map(lambda p: sp.Mod(p[0], p[1])),
    st.tuples(kids, kids).map(lambda p: sp.atan2(p[0], p[1])),
    st.tuples(kids, kids).map(lambda p: sp.Piecewise((p[0], sp.And(a > 0, b <= 1)), (p[1], True))),
    kids.map(lambda e: pcg64_uniform(a, e))), max_leaves=12)


def _check(lines, places, prefix="t", indent="    ", names=("a", "b", "int", "int_", "u[0]", "u[1]", "u[2]", "t")):
    return lines_problem(lines, indent=indent, places=set(places), prefix=prefix, names=set(names),
                         functions=ccode._FUNCTIONS, constants=ccode._CONSTANTS)


@settings(max_examples=60, deadline=None)
@given(st.lists(_trees, min_size=1, max_size=4))
def test_what_the_printer_writes_passes(exprs):
    places = [f"y[{k}]" for k in range(len(exprs))]
    rename = {a: u[0], b: u[2]}
    lines = _statements(exprs, places, False, "t", "    ", rename)
    assert _check(lines, places) is None, lines
    plain = _statements(exprs, [f"ZT{k}" for k in range(len(exprs))], True, "x", "        ", None)
    assert _check(plain, [f"ZT{k}" for k in range(len(exprs))], "x", "        ") is None, plain


def test_constants_casts_and_ternaries_pass():
    exprs = [sp.sign(a) * sp.oo, sp.Piecewise((1, sp.Or(sp.Eq(a, 1), sp.Ne(b, 2))), (sp.nan, True)),
             sp.Heaviside(a) + sp.Min(a, b, 1) + sp.erf(b) + sp.loggamma(a) + sp.cbrt(b) + sp.pi / 2, sp.Symbol("X[0]")]
    lines = _statements(exprs, ["A", "B", "C", "D"], False, "t", "  ", None)
    assert _check(lines, ["A", "B", "C", "D"], indent="  ", names=("a", "b", "X[0]")) is None, lines


GOOD = "    y[0] = t0*u[1] + sin(a);"


@pytest.mark.parametrize("line, says", [
    ("    y[0] = a; } int evil(void) { return 12345;", "';'"),
    ("    y[0] = a /* */;", "'/*'"),
    ("    y[0] = a //;", "'//'"),
    ("    y[0] = a;\n#include <stdlib.h>", "';'"),
    ("    y[0] = a\n#define X;", "'#'"),
    ('    y[0] = system("id");', "'\"'"),
    ("    y[0] = 'a';", '"\'"'),
    ("    y[0] = a \\\n;", "'\\\\'"),
    ("    y[0] = a ??= 1;", "'??'"),
    ("    y[0] = u<:1000000:>;", "'<:'"),
    ("    y[0] = u[1000000];", "it reads 'u[1000000]'"),
    ("    y[0] = a**(u + 1000000);", "it reads 'u'"),  # the array's address, unary '*': out of bounds
    ("    y[0] = u [1];", "it reads 'u'"),
    ("    y[0] = a[1];", "it reads 'a[1]'"),
    ("    y[0] = (a)[1];", "it holds '[1]'"),
    ("    y[0] = exit(0);", "it calls 'exit'"),
    ("    y[0] = (a = 5);", "'='"),
    ("    y[0] = a & 1;", "'&'"),
    ("    y[0] = a | 1;", "'|'"),
    ("    y[0] = a ^ 1;", "'^'"),
    ("    y[0] = a.b;", "'.'"),
    ("    y[0] = P[0];", "it reads 'P[0]'"),
    ("    y[0] = environ;", "it reads 'environ'"),
    ("    y[0] = sin;", "it reads 'sin'"),
    ("    y[0] = (double)a + double;", "'double' where it is no cast"),
    ("    y[0] = (a;", "parentheses do not pair"),
    ("    y[0] = ;", "assigns nothing"),
    ("    y[0] = a", "does not end with ';'"),
    ("    jac[0] = a;", "not one of the entry's destinations"),
    ("    const double z = a;", "not a local t<n>"),
    ("  y[0] = a;", "indent"),
    ("    y[0] == a;", "no assignment"),
    ("    y[0] = a\u037e b;", "which the printer never writes"),  # a Greek question mark, not ';'
])
def test_anything_else_is_refused_naming_the_line(line, says):
    why = _check([GOOD, line], ["y[0]"])
    assert why is not None and why.startswith("line 2: ") and says in why, why
    assert line_problem(GOOD, indent="    ", places={"y[0]"}, prefix="t", names={"a", "u[1]"},
                        functions=ccode._FUNCTIONS, constants=ccode._CONSTANTS) is None


@pytest.mark.parametrize("line", ["    y[0] = a + exit (0);", "    y[0] = a + exit\n(0);", "    y[0] = a + exit  \t (0);"])
def test_a_call_after_whitespace_is_a_call(line):
    why = _check([line], ["y[0]"])
    assert why == "line 1: it calls 'exit', not a function the printer writes", why
