"""``read_srepr``: an ``srepr`` text read back as the expressions it was printed from, by sympy constructors
of an allow-list with literal arguments; anything else refused, nothing run."""

import os

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from blocks.untrusted.srepr import SreprError, read_srepr

x, y = sp.Symbol("x", real=True), sp.Symbol("y", positive=True)

_leaves = st.sampled_from([x, y, sp.Symbol("z"), sp.Integer(-3), sp.Rational(2, 7), sp.Float(0.1), sp.Float("1e-300"),
                           sp.pi, sp.E, sp.Dummy("d")])
def _max(a, b):
    """``Max(a, b)``, or of their absolute values where sympy refuses to compare them (a complex power such as
    ``(-3)**(2/7)``: sympy raises while the strategy draws, which failed the test's draw, not the reader)."""
    try:
        return sp.Max(a, b)
    except (ValueError, TypeError):
        return sp.Max(sp.Abs(a), sp.Abs(b))


_trees = st.recursive(_leaves, lambda kids: st.one_of(
    st.tuples(kids, kids).map(lambda p: p[0] + p[1]), st.tuples(kids, kids).map(lambda p: p[0] * p[1]),
    st.tuples(kids, kids).map(lambda p: p[0] ** p[1]), kids.map(sp.sin), kids.map(sp.exp), kids.map(sp.Abs),
    kids.map(sp.sign), st.tuples(kids, kids).map(lambda p: _max(*p)),
    st.tuples(kids, kids).map(lambda p: sp.atan2(p[0], p[1])),
    st.tuples(kids, kids).map(lambda p: sp.Piecewise((p[0], x > 0), (p[1], True)))), max_leaves=10)


def _evaluated(text):
    """The oracle: what ``eval`` with sympy's names made of an honest text (the reader it replaced)."""
    from sympy.functions.elementary.piecewise import ExprCondPair
    return eval(text, {"__builtins__": {}}, {**vars(sp), "ExprCondPair": ExprCondPair})  # noqa: S307


@settings(max_examples=150, deadline=None)
@given(st.lists(_trees, min_size=1, max_size=3))
def test_an_srepr_reads_back_as_eval_read_it(exprs):
    text = sp.srepr(tuple(exprs))
    try:
        want = _evaluated(text)
    except Exception as exc:  # noqa: BLE001 - sympy's own refusal of a tree it built (Max(I, x))
        with pytest.raises(SreprError, match=type(exc).__name__):
            read_srepr(text)
        return
    back = read_srepr(text)
    assert back == want and sp.srepr(back) == sp.srepr(want)
    if want == tuple(exprs):  # where it reads back as itself (what the cache stores), so does this
        assert back == tuple(exprs)


def test_what_models_are_made_of_reads_back():
    f = sp.Function("f")
    t = sp.Symbol("t")
    cases = (sp.Matrix([[x, 1], [y, 2]]), sp.ImmutableMatrix([x]), sp.Derivative(f(t), t), sp.IndexedBase("p")[3] * x,
             sp.And(x > 0, sp.Or(y < 1, sp.Eq(x, y))), sp.Not(x >= 2), sp.Mod(x, 3), sp.floor(x) + sp.ceiling(y),
             sp.Heaviside(x), sp.Min(x, y, 1), sp.true, sp.false, sp.nan, sp.zoo, sp.Symbol("a'b"),
             sp.Float(1.5, 30), sp.Tuple(1, x), sp.oo * x, -sp.oo, sp.I * x)
    for e in cases:
        assert read_srepr(sp.srepr(e)) == e, e


@pytest.mark.parametrize("text, says", [
    ("__import__('os').system('id')", "a call of attribute"),
    ("(sympify(\"__import__('os').getpid()\"),)", "a call of 'sympify'"),
    ("sin(\"__import__('os').getpid()\")", "the string"),  # sympy evaluates a string argument
    ("Max('x', 1)", "the string"),
    ("Symbol('x', real='yes')", "not a literal"),
    ("Symbol.__init__.__globals__", "attribute"),
    ("Integer(2) ** Integer(3)", "binop"),
    ("[c for c in ()]", "listcomp"),
    ("(lambda: 1)()", "a call of lambda"),
    ("Integer(*[1])", "unpacked"),
    ("Symbol('x', **{'real': True})", "unpacked"),
    ("eval", "the name 'eval'"),
    ("open('/etc/passwd')", "a call of 'open'"),
    ("Add(Symbol('x'", "not a Python expression"),
    ("-Symbol('x')", "a minus before call"),
    ("Integer(1)[0]", "subscript"),
    ("Function(Symbol('f'))(x)", "a call of call"),
    ("f'{1}'", "joinedstr"),
    ("Integer(1) if True else Integer(2)", "ifexp"),
    ("Rational(1, 0.5j)", "constant"),
    ("Integer('9' * 2)", "binop"),
    ("Rational(1, 2, 3, 4)", "refused its arguments"),
    ("(" * 300 + ")" * 300, "not a Python expression"),
    ("-" * 100000 + "1", "not a Python expression"),
])
def test_anything_else_is_refused_naming_it(text, says, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SreprError) as info:
        read_srepr(text)
    assert says in str(info.value) and "\n" not in str(info.value), str(info.value)
    assert os.listdir(tmp_path) == []


def test_a_text_too_long_is_refused():
    from blocks.untrusted import srepr
    with pytest.raises(SreprError, match="characters, more than"):
        read_srepr(" " * (srepr.MAX_LENGTH + 1))


def test_the_strategy_draws_a_max_of_a_complex_power():
    """The draw that failed the property once (sympy refused ``Max((-3)**(2/7), ...)`` while drawing)."""
    m = _max(sp.Integer(-3) ** sp.Rational(2, 7), x)
    assert read_srepr(sp.srepr(m)) == m
