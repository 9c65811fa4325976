"""blocks.symbolic.exact: grouped, quotient and sqrt_call keep Python's order of operations in the lambdified
functions and in C, and differentiate and evaluate as what they stand for."""

import inspect
import math

import numpy as np
import sympy as sp

from blocks.symbolic.ccode import c_expression, c_statements
from blocks.symbolic.exact import grouped, quotient, sqrt_call
from blocks.symbolic.plant import exact_jacobian

a, b, c, q = sp.symbols("a b c q")


def source(expr, backend="math"):
    return inspect.getsource(sp.lambdify([a, b, c, q], expr, modules=backend, cse=True)).splitlines()[-1].strip()


def test_grouped_keeps_the_association_that_sympy_would_flatten_and_sort():
    assert str(sp.sympify("(c*a)*b")) == "a*b*c"
    expr = grouped(grouped(c * a) * b) + grouped(grouped(c + a) + b)
    assert c_expression(expr) == "(b*(a*c)) + (b + (a + c))"
    assert source(expr) == source(expr, "numpy") == "return (b*(a*c)) + (b + (a + c))"
    assert (grouped(a), grouped(2.5), grouped(grouped(a + b))) == (a, sp.Float(2.5), grouped(a + b))
    x, y, z = 0.1, 0.7, 0.3  # (x + y) + z != x + (y + z) in doubles: the grouping decides
    f = sp.lambdify([a, b, c], grouped(grouped(a + b) + c), modules="math")
    assert f(x, y, z) == (x + y) + z != x + (y + z)


def test_quotient_stays_a_division_where_common_subexpressions_would_take_the_reciprocal():
    plain = c_statements([a / q, b / q], "y")
    assert plain[0].strip() == "const double t0 = 1.0/q;"  # sympy's way: a product by 1/q
    assert c_statements([quotient(a, q), quotient(b, q)], "y") == ["    y[0] = ((a)/(q));", "    y[1] = ((b)/(q));"]
    f = sp.lambdify([a, q], [quotient(a, q)], modules="math", cse=True)
    assert f(0.3, 0.7) == [0.3 / 0.7] and 0.3 / 0.7 != 0.3 * (1 / 0.7)
    assert (quotient(3, 2), quotient(a, 1)) == (sp.Rational(3, 2), a)


def test_sqrt_call_is_one_sqrt_call_and_the_three_differentiate():
    assert str(sp.sqrt(-2.0 * a)) == "1.4142135623731*sqrt(-a)"  # sympy takes the factor out
    assert c_expression(sqrt_call(-2.0 * a)) == "sqrt(-2.0*a)"
    assert source(sqrt_call(-2.0 * a)) == "return sqrt(-2.0*a)"
    assert sp.lambdify([a, b, c, q], sqrt_call(-2.0 * a), modules="numpy")(-0.3, 0, 0, 0) == math.sqrt(0.6)
    jac = exact_jacobian(sp.Matrix([grouped(a * b) ** 2, quotient(a, b), sqrt_call(a * b)]), [a, b])
    want = sp.Matrix([[2 * b * a * b, 2 * a * a * b], [1 / b, -a / b ** 2],
                      [b / (2 * sp.sqrt(a * b)), a / (2 * sp.sqrt(a * b))]])
    point = {a: 0.7, b: 1.9}
    got = np.array(jac.subs(point).evalf(), dtype=float)
    np.testing.assert_allclose(got, np.array(want.subs(point).evalf(), dtype=float), rtol=1e-14)
