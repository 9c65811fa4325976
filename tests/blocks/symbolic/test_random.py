"""``pcg64_uniform``: numpy's PCG64 draws by index, the same bits in Python and in C."""

import ctypes
import re
from importlib.resources import files

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from blocks.symbolic.ccode import c_expression, c_support, needed_support
from blocks.symbolic.random import MULTIPLIER, jump_table, pcg64_uniform, uniform_draw
from diagrams.engine.native.compiler import build_library, find_compiler

seed, n = sp.symbols("seed n")


def test_the_reference_is_numpys_stream():
    rng = np.random.default_rng(42)
    assert [uniform_draw(42, k) for k in range(6)] == rng.random(6).tolist()


def test_derivative_zero_and_real():
    e = 3 * seed * pcg64_uniform(seed, sp.floor(n / 2))
    assert e.diff(n) == 0 and pcg64_uniform(seed, n).is_real
    assert sp.diff(pcg64_uniform(seed, n), seed) == 0


def test_lambdify_uses_numpys_stream():
    f = sp.lambdify([seed, n], 0.5 + pcg64_uniform(seed, 2 * n + 1), modules="math")
    assert f(7, 3) == 0.5 + np.random.default_rng(7).random(8)[7]
    g = sp.lambdify([seed, n], pcg64_uniform(seed, n), modules="numpy")
    assert g(np.array([1, 2]), np.array([0, 5])).tolist() == [uniform_draw(1, 0), uniform_draw(2, 5)]


def test_support_is_given_only_where_called():
    assert needed_support([seed + n, sp.sin(n)]) == ()
    assert needed_support([sp.sin(n), 1 + pcg64_uniform(seed, n)]) == ("pcg64.c",)
    assert c_support(()) == "" and "static double pcg64_uniform(double seed, double n)" in c_support(["pcg64.c"])
    assert c_expression(pcg64_uniform(seed, 3 * n)) == "pcg64_uniform(seed, 3*n)"


@pytest.fixture(scope="module", params=["native", "portable"])
def c_draw(request):
    """The C function with the compiler's 128-bit integers (where it has them) and with two 64-bit halves."""
    try:
        find_compiler()
    except Exception as e:  # noqa: BLE001 - the reason is the message
        pytest.skip(f"no C compiler: {e}")
    source = (("#define PCG64_PORTABLE\n" if request.param == "portable" else "") + c_support(["pcg64.c"])
              + "double draw(double s, double n) { return pcg64_uniform(s, n); }\n")
    lib = build_library(source)[0]
    lib.draw.restype, lib.draw.argtypes = ctypes.c_double, [ctypes.c_double, ctypes.c_double]
    return lib.draw


@pytest.mark.parametrize("s", [0, 1, 12345, 2**32 - 1, 2**32, 2**40 + 7, 2**53 - 1])
@pytest.mark.parametrize("k", [0, 1, 2, 1000, 2**20 + 3, 10**12, 2**52 + 1])
def test_c_has_numpys_bits_at_the_edges(c_draw, s, k):
    """Seeds of one and two 32-bit words, indices with high bits set (the jump-ahead's carries)."""
    assert c_draw(float(s), float(k)) == uniform_draw(s, k)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**53 - 1), st.integers(0, 2**53 - 1))
def test_c_has_numpys_bits(c_draw, s, k):
    assert c_draw(float(s), float(k)) == uniform_draw(s, k)


def test_c_takes_integer_parts_and_negative_as_zero(c_draw):
    assert c_draw(3.7, 5.9) == uniform_draw(3, 5)
    assert c_draw(-2.0, -4.0) == uniform_draw(0, 0) == uniform_draw(-2, -4)


def test_the_c_jump_table_is_the_powers_of_the_multiplier():
    text = (files("blocks.symbolic") / "templates" / "pcg64.c").read_text()
    table = text[text.index("PCG64_JUMP[64][2] = {"):text.index("};", text.index("PCG64_JUMP[64][2]"))]
    words = [int(w) for w in re.findall(r"(\d+)u", table)]
    entries = [((words[i] << 64) + words[i + 1], (words[i + 2] << 64) + words[i + 3]) for i in range(0, len(words), 4)]
    assert entries == jump_table(64)
    mask, m, c = (1 << 128) - 1, MULTIPLIER, 0  # C_i is the sum of the first 2^i powers: check a few by summing
    for k in range(1, 2 ** 6 + 1):
        c = (c + pow(MULTIPLIER, k - 1, 1 << 128)) & mask
        if k & (k - 1) == 0:
            i = k.bit_length() - 1
            assert entries[i] == (pow(m, k, 1 << 128), c)
