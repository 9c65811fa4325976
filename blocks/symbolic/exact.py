"""Three sympy functions that keep a Python block's floating-point arithmetic in its equations.

sympy flattens and sorts sums and products (``(a*b)*c`` may print as ``a*c*b``), its common
subexpressions turn divisions by one denominator into products by its reciprocal (``a/q, b/q`` into
``x0 = 1/q; a*x0, b*x0``) and it takes numbers out of square roots (``sqrt(-2.0*x)`` becomes
``1.414...*sqrt(-x)``): each changes the rounding. ``grouped(e)`` is ``e`` evaluated as one operand,
printed ``(e)`` in Python, numpy and C, so ``grouped(grouped(a + b) + c)`` is Python's ``a + b + c`` to
the bit; ``quotient(a, b)`` is one division ``a / b``; ``sqrt_call(e)`` is one ``sqrt`` call. They are
printed in place (no function call), differentiate and evaluate numerically (``evalf``) as what they
stand for.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["grouped", "quotient", "sqrt_call"]


class grouped(sp.Function):
    """``grouped(e) = e``, evaluated as one operand: sympy neither flattens nor reorders through it."""

    nargs = 1

    @classmethod
    def eval(cls, e):
        if e.is_Number or e.is_Symbol or isinstance(e, grouped):
            return e
        return None

    def fdiff(self, argindex=1):
        return sp.S.One

    def _eval_is_extended_real(self):
        return self.args[0].is_extended_real

    def _eval_evalf(self, prec):
        return self.args[0]._eval_evalf(prec)

    def _print(self, printer):
        return f"({printer._print(self.args[0])})"

    _ccode = _pythoncode = _numpycode = _print


class quotient(sp.Function):
    """``quotient(a, b) = a / b`` as one division, printed ``((a)/(b))``."""

    nargs = 2

    @classmethod
    def eval(cls, a, b):
        if (a.is_Number and b.is_Number) or b == 1:
            return a / b
        return None

    def fdiff(self, argindex=1):
        a, b = self.args
        return 1 / b if argindex == 1 else -a / b ** 2

    def _eval_is_extended_real(self):
        return self.args[0].is_extended_real and self.args[1].is_extended_real

    def _eval_evalf(self, prec):
        return (self.args[0] / self.args[1])._eval_evalf(prec)

    def _print(self, printer):
        a, b = (printer._print(e) for e in self.args)
        return f"(({a})/({b}))"

    _ccode = _pythoncode = _numpycode = _print


class sqrt_call(sp.Function):
    """``sqrt_call(e) = sqrt(e)`` as one call (sympy's ``sqrt`` splits numeric factors out of ``e``)."""

    nargs = 1

    def fdiff(self, argindex=1):
        return 1 / (2 * sqrt_call(self.args[0]))

    def _eval_evalf(self, prec):
        return sp.sqrt(self.args[0])._eval_evalf(prec)

    def _ccode(self, printer):
        return f"sqrt({printer._print(self.args[0])})"

    def _pythoncode(self, printer):
        return f"{printer._module_format('math.sqrt')}({printer._print(self.args[0])})"

    def _numpycode(self, printer):
        return f"{printer._module_format(printer._module + '.sqrt')}({printer._print(self.args[0])})"
