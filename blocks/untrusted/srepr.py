"""sympy expressions read back from their ``srepr`` text, parsed and never evaluated.

``eval`` of an ``srepr`` text with sympy's names in scope runs whatever the text says (``sympify`` of a
string, a class's ``__init__.__globals__``...), so a planted cache file ran code as the user. Here the
text is parsed (``ast.parse(text, mode="eval")``) and only this is built from it:

* calls of the sympy constructors named in :data:`CONSTRUCTORS` (an explicit list: the classes and
  functions ``srepr`` writes for the expressions models are made of), and ``Function('f')`` as the
  callee of an undefined function's call;
* with literal arguments: numbers (``-`` in front of one allowed), ``True``/``False``/``None``, tuples
  and lists of allowed things, keywords with such values; a string only where it is a name or digits
  (the first argument of ``Symbol``, ``Dummy``, ``Float``, ``Function``): sympy *evaluates* a string
  given to most constructors (``sin("__import__('os')...")`` runs it);
* the constants named in :data:`CONSTANTS` (``pi``, ``oo``, ``true``...), and ``-oo``.

Anything else (an attribute, a subscript, an operator, a name not listed, a comprehension, a lambda) is
refused with :class:`SreprError` naming it. The constructors evaluate as they do when the expression
is built (so that an ``srepr`` reads back as the expression it was printed from): a text can make sympy
compute (``Pow(Integer(10), Integer(10**9))``), not run anything else; that no one but the user writes
the text is the cache's ownership check. The text is bounded in length (:data:`MAX_LENGTH`) and
Python's parser bounds its nesting; a text over either is refused.
"""

from __future__ import annotations

import ast
from functools import cache

import sympy as sp

__all__ = ["SreprError", "CONSTRUCTORS", "NAMED", "CONSTANTS", "MAX_LENGTH", "read_srepr"]

#: The sympy names a text may call, each looked up in ``sympy`` (``ExprCondPair`` where sympy keeps it).
CONSTRUCTORS = (
    # atoms and containers
    "Symbol", "Dummy", "Integer", "Rational", "Float", "Tuple", "Indexed", "IndexedBase", "Idx",
    "ImmutableDenseMatrix", "MutableDenseMatrix",
    # arithmetic, relations, logic, cases
    "Add", "Mul", "Pow", "Mod", "Equality", "Unequality", "StrictGreaterThan", "StrictLessThan", "GreaterThan",
    "LessThan", "And", "Or", "Not", "Xor", "ITE", "Piecewise", "ExprCondPair", "Heaviside", "DiracDelta",
    "KroneckerDelta", "Derivative",
    # elementary and special functions
    "sin", "cos", "tan", "cot", "sec", "csc", "asin", "acos", "atan", "acot", "asec", "acsc", "atan2", "sinh", "cosh",
    "tanh", "coth", "sech", "csch", "asinh", "acosh", "atanh", "acoth", "exp", "log", "LambertW", "Abs", "sign",
    "floor", "ceiling", "frac", "Min", "Max", "re", "im", "arg", "conjugate", "erf", "erfc", "gamma", "loggamma",
    "factorial", "binomial",
)
#: The constructors whose first argument may be a string (a name, a float's digits).
NAMED = ("Symbol", "Dummy", "Float")
#: The sympy constants a text may name.
CONSTANTS = ("pi", "E", "I", "oo", "zoo", "nan", "true", "false", "EulerGamma", "GoldenRatio", "Catalan")
#: The longest text read (characters).
MAX_LENGTH = 64 << 20


class SreprError(ValueError):
    """A text that is not an ``srepr`` of sympy constructors with literal arguments; says what is not."""


@cache
def _names() -> tuple[dict, dict]:
    from sympy.functions.elementary.piecewise import ExprCondPair

    calls = {name: ExprCondPair if name == "ExprCondPair" else getattr(sp, name) for name in CONSTRUCTORS
             if name == "ExprCondPair" or hasattr(sp, name)}
    return calls, {name: getattr(sp, name) for name in CONSTANTS}


def read_srepr(text: str):
    """What ``text`` (an ``srepr``, of one expression or a tuple of them) writes; :class:`SreprError` if it
    holds anything but what the module docstring lists."""
    if len(text) > MAX_LENGTH:
        raise SreprError(f"the text is {len(text)} characters, more than {MAX_LENGTH}")
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, ValueError, MemoryError, RecursionError) as exc:
        raise SreprError(f"not a Python expression ({type(exc).__name__}: {exc})") from None
    calls, constants = _names()
    try:
        return _build(tree.body, calls, constants)
    except SreprError:
        raise
    except RecursionError:
        raise SreprError("nested too deeply") from None
    except Exception as exc:  # noqa: BLE001 - a constructor refusing its (literal) arguments
        raise SreprError(f"a constructor refused its arguments ({type(exc).__name__}: {exc})") from None


def _literal(node) -> bool:
    """A number, True, False or None (no string: sympy evaluates one)."""
    return isinstance(node, ast.Constant) and (node.value is None or type(node.value) in (bool, int, float))


def _build(node, calls, constants):
    if _literal(node):
        return node.value
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        raise SreprError(f"the string {_what(node)} where no name is (sympy would evaluate it)")
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        operand = node.operand
        if isinstance(operand, ast.Constant) and type(operand.value) in (int, float):
            return -operand.value
        if isinstance(operand, ast.Name) and operand.id == "oo":
            return -constants["oo"]
        raise SreprError(f"a minus before {_what(operand)}")
    if isinstance(node, ast.Name):
        if node.id in constants:
            return constants[node.id]
        raise SreprError(f"the name {node.id!r}, not a sympy constant of the allow-list")
    if isinstance(node, (ast.Tuple, ast.List)):
        items = [_build(e, calls, constants) for e in node.elts]
        return tuple(items) if isinstance(node, ast.Tuple) else items
    if isinstance(node, ast.Call):
        func = _callee(node.func, calls)
        if any(isinstance(a, ast.Starred) for a in node.args) or any(k.arg is None for k in node.keywords):
            raise SreprError(f"unpacked arguments in a call of {_what(node.func)}")
        for k in node.keywords:
            if not _literal(k.value):
                raise SreprError(f"the keyword {k.arg}= of {_what(node.func)} is {_what(k.value)}, not a literal")
        named = bool(isinstance(node.func, ast.Name) and node.func.id in NAMED and node.args
                     and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str))
        args = ([node.args[0].value] if named else []) + [_build(a, calls, constants) for a in node.args[named:]]
        return func(*args, **{k.arg: k.value.value for k in node.keywords})
    raise SreprError(_what(node))


def _callee(func, calls):
    """The constructor a call names: an allowed name, or ``Function('<name>')``."""
    if isinstance(func, ast.Name):
        if func.id in calls:
            return calls[func.id]
        raise SreprError(f"a call of {func.id!r}, not a sympy constructor of the allow-list")
    if (isinstance(func, ast.Call) and isinstance(func.func, ast.Name) and func.func.id == "Function"
            and len(func.args) == 1 and not func.keywords and isinstance(func.args[0], ast.Constant)
            and isinstance(func.args[0].value, str)):
        return sp.Function(func.args[0].value)
    raise SreprError(f"a call of {_what(func)}")


def _what(node) -> str:
    """A node, named for a message (its source, cut short)."""
    try:
        source = ast.unparse(node)
    except Exception:  # noqa: BLE001
        source = type(node).__name__
    source = source if len(source) <= 60 else source[:57] + "..."
    return f"{type(node).__name__.lower()} {source!r}"
