"""Fractional operators (blocks/fractional.py) against closed forms, orders and each other."""

import math

import control
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import integrate, special

from blocks.operators.fractional import (
    METHODS, FastProductRule, GrunwaldLetnikov, LubichBDF2, OustaloupFilter, ProductRule,
    SOERealization, fractional_operator, harmonic_reference, oustaloup_discrete, oustaloup_ss,
    oustaloup_tf, oustaloup_zpk, power_reference, soe_kernel,
)

GRID_METHODS = ["gl", "cq2", "l1", "soe"]


def run(method, alpha, h, f, definition="rl", **kw):
    return fractional_operator(alpha, h, method, definition, **kw).run(f)


# ----------------------------------------------------------------------------- references

@pytest.mark.parametrize("alpha", [-0.5, -0.2, 0.3, 0.78])
@pytest.mark.parametrize("phase", [0.0, math.pi / 2])
def test_harmonic_reference_matches_weighted_quadrature(alpha, phase):
    """D^a sin(t + phase) against QUADPACK's algebraic-weight rule on the defining integral."""
    nu = -alpha if alpha < 0 else 1 - alpha
    g = (lambda u: math.sin(u + phase)) if alpha < 0 else (lambda u: math.cos(u + phase))
    for t in (0.3, 3.0, 6.5, 31.0):
        q = integrate.quad(g, 0, t, weight="alg", wvar=(0, nu - 1), limit=1000,
                           epsabs=1e-12, epsrel=1e-12)[0] / special.gamma(nu)
        for definition in ("rl", "caputo"):
            expect = q
            if alpha > 0 and definition == "rl":
                expect += math.sin(phase) * t ** -alpha / special.gamma(1 - alpha)
            got = harmonic_reference(alpha, t, definition, phase)
            assert got == pytest.approx(expect, abs=1e-11)


def test_power_reference_special_values():
    t = np.array([0.5, 2.0])
    assert np.allclose(power_reference(0.5, 0, t, "rl"), 1 / np.sqrt(np.pi * t))
    assert np.all(power_reference(0.5, 0, t, "caputo") == 0)
    assert np.allclose(power_reference(-0.5, 1, t), t ** 1.5 / special.gamma(2.5))
    assert np.allclose(power_reference(0.0, 2, t), t ** 2)


# ----------------------------------------------------------------------------- closed forms

CLOSED = [  # (alpha, p, definition): D^alpha t^p
    (-0.5, 1, "rl"), (-0.2, 1, "caputo"), (-0.7, 0, "rl"),
    (0.5, 1, "rl"), (0.78, 1, "caputo"), (0.5, 0, "rl"), (0.78, 0, "rl"), (0.5, 0, "caputo"),
]


@pytest.mark.parametrize("method", GRID_METHODS)
@pytest.mark.parametrize("alpha,p,definition", CLOSED)
def test_closed_forms_on_1_and_t(method, alpha, p, definition):
    """D^-a t = t^(1+a)/G(2+a); RL D^a t = t^(1-a)/G(2-a); RL D^a 1 = t^-a/G(1-a); Caputo D^a 1 = 0.

    CQ2 (starting weights), L1/trapezoid (linear interpolant) are exact on 1 and t, the SOE
    rule to its kernel tolerance, GL to O(h)."""
    h, n = 0.01, 300
    t = np.arange(n + 1) * h
    y = run(method, alpha, h, t ** p, definition)
    ref = power_reference(alpha, p, t[1:], definition)
    err = np.abs(y[1:] - ref)
    if method == "gl":
        late = t[1:] >= 1.0
        assert np.max(err[late]) < 2 * h * max(1.0, np.max(np.abs(ref[late])))
    else:
        assert np.max(err) < 1e-9 * max(1.0, np.max(np.abs(ref)))


@pytest.mark.parametrize("method", GRID_METHODS)
def test_first_sample_convention(method):
    h = 0.01
    assert fractional_operator(-0.4, h, method).step(2.0) == 0.0
    assert fractional_operator(0.4, h, method, "caputo").step(2.0) == 0.0
    assert fractional_operator(0.4, h, method, "rl").step(2.0) == pytest.approx(2.0 * h ** -0.4)
    assert fractional_operator(0.0, h, method).step(2.0) == 2.0


# ----------------------------------------------------------------------------- orders

ORDER_CASES = [  # (alpha, definition, phase): sin t, and cos t where RL and Caputo differ
    (-0.5, "rl", 0.0), (-0.2, "rl", math.pi / 2), (0.5, "rl", 0.0),
    (0.78, "caputo", math.pi / 2), (0.78, "rl", math.pi / 2), (0.3, "rl", math.pi / 2),
]


def expected_order(method, alpha):
    return {"gl": 1.0, "cq2": 2.0}.get(method, 2.0 if alpha < 0 else 2.0 - alpha)


@pytest.mark.parametrize("method", GRID_METHODS)
@pytest.mark.parametrize("alpha,definition,phase", ORDER_CASES)
def test_observed_order_on_sin_and_cos(method, alpha, definition, phase):
    """GL 1, Lubich BDF2 2, trapezoid 2 (integrals) and L1 2 - alpha (derivatives), SOE as L1."""
    errs = []
    for n in (80, 160, 320):
        h = 1.0 / n
        t = np.arange(n + 1) * h
        y = run(method, alpha, h, np.sin(t + phase), definition)[-1]
        errs.append(abs(y - harmonic_reference(alpha, 1.0, definition, phase)))
    order = math.log2(errs[-2] / errs[-1])
    assert order == pytest.approx(expected_order(method, alpha), abs=0.1)


@pytest.mark.parametrize("alpha", [-0.5, 0.5, 0.78])
def test_cq2_second_order_on_t_squared_and_starting_weights(alpha):
    """Second order on t^2 with starting weights; without them f(0) != 0 costs an order."""
    def err(n, starting, shift):
        h = 1.0 / n
        t = np.arange(n + 1) * h
        y = LubichBDF2(alpha, h, "rl", starting=starting).run(t ** 2 + shift)[-1]
        return abs(y - power_reference(alpha, 2, 1.0) - shift * power_reference(alpha, 0, 1.0))

    assert math.log2(err(100, 2, 1.0) / err(200, 2, 1.0)) == pytest.approx(2.0, abs=0.1)
    assert math.log2(err(100, 0, 1.0) / err(200, 0, 1.0)) == pytest.approx(1.0, abs=0.1)


# ----------------------------------------------------------------------------- SOE

@pytest.mark.parametrize("beta", [0.02, 0.22, 0.5, 0.8, 0.98])
def test_soe_kernel_accuracy_and_size(beta):
    k = soe_kernel(beta, 1e-3, 1e2, 1e-10)
    t = np.logspace(-3, 2, 5001)
    assert np.max(np.abs(k(t) / k.exact(t) - 1)) < 1e-10
    assert k.max_rel_error <= 1e-10
    assert np.all(k.poles > 0) and np.all(k.weights > 0)
    assert len(k) <= 52


@pytest.mark.parametrize("alpha,definition", [(-0.2, "rl"), (-0.9, "rl"), (0.78, "caputo"), (0.5, "rl")])
def test_soe_matches_full_memory_product_rule(alpha, definition):
    h, n = 1e-3, 20000
    t = np.arange(n + 1) * h
    f = np.stack([np.sin(t), np.cos(3 * t) + t], axis=1)
    full = ProductRule(alpha, h, definition).run(f)
    fast = FastProductRule(alpha, h, definition, t_max=n * h).run(f)
    scale = max(1.0, np.max(np.abs(full[1:])))
    assert np.max(np.abs(fast[1:] - full[1:])) < 1e-11 * scale


def test_soe_matches_full_memory_rule_to_1e_11_over_1e5_steps():
    """The README's figure: Caputo D^0.78 sin t, h = 1 ms, 1e5 steps, 46 exponentials (measured 4.1e-12).

    The full-memory L1 rule is a causal convolution of its weights with the differences of f: computed
    here by FFT (the step-by-step ProductRule takes minutes at 1e5 steps), tied to ProductRule on 2000 steps."""
    from scipy.signal import fftconvolve
    from blocks.operators.fractional import _l1_weights

    h, n = 1e-3, 100000
    t = np.arange(n + 1) * h
    f = np.sin(t)
    rule = ProductRule(0.78, h, "caputo")
    full = rule._scale * fftconvolve(_l1_weights(1 - 0.78, n)[:n], np.diff(f))[:n]
    assert np.max(np.abs(full[:2000] - rule.run(f[:2001])[1:])) < 1e-14
    fast_op = FastProductRule(0.78, h, "caputo", t_max=n * h)
    fast = fast_op.run(f)[1:]
    assert len(fast_op.kernel) == 46
    assert np.max(np.abs(fast - full)) < 1e-11 * max(1.0, np.max(np.abs(full)))


def modal_response(real, phase, t, definition):
    """Exact output of the SOE realization for u = sin(t + phase) (each mode in closed form)."""
    A, B, C, D = real.abcd()
    s = real.poles
    x0 = real.initial_state(math.sin(phase), definition)
    xp = lambda tt: s / (s ** 2 + 1) * (s * math.sin(tt + phase) - math.cos(tt + phase))
    out = []
    for tk in t:
        x = xp(tk) + (x0 - xp(0.0)) * np.exp(-s * tk)
        out.append(C[0] @ x + D[0, 0] * math.sin(tk + phase))
    return np.array(out)


@pytest.mark.parametrize("alpha,definition,phase", [
    (-0.5, "rl", 0.0), (-0.2, "rl", 1.0), (0.5, "rl", 0.0), (0.78, "rl", math.pi / 2),
    (0.78, "caputo", math.pi / 2), (0.3, "caputo", 1.0),
])
def test_soe_realization_continuous_time(alpha, definition, phase):
    real = SOERealization(alpha, 1e-3, 10.0)
    t = np.linspace(0.5, 5.0, 10)
    assert np.max(np.abs(modal_response(real, phase, t, definition)
                         - harmonic_reference(alpha, t, definition, phase))) < 1e-9
    sys = real.as_state_space()
    assert isinstance(sys, control.StateSpace) and sys.nstates == len(real.poles)
    w = np.logspace(-0.5, 1.5, 9)
    g = np.squeeze(sys(1j * w))
    assert np.max(np.abs(g / (1j * w) ** alpha - 1)) < 1e-7


def test_soe_realization_inside_an_ode_solver():
    real = SOERealization(-0.5, 1e-3, 10.0)
    A, B, C, D = real.abcd()
    sol = integrate.solve_ivp(lambda t, x: A @ x + B[:, 0] * math.sin(t), (0, 3), np.zeros(len(A)),
                              method="Radau", jac=A, rtol=1e-8, atol=1e-10)
    y = C[0] @ sol.y[:, -1]
    assert y == pytest.approx(float(harmonic_reference(-0.5, 3.0)), abs=1e-6)


def test_fast_rule_realization_and_zero_order():
    op = FastProductRule(0.5, 1e-3, t_max=10.0)
    assert np.allclose(op.realization().poles[1:], op.kernel.poles)
    a, b, c, d = SOERealization(0.0, 1e-3, 1.0).abcd()
    assert a.shape == (0, 0) and d[0, 0] == 1.0


# ----------------------------------------------------------------------------- Oustaloup

@pytest.mark.parametrize("alpha", [-0.5, 0.3, 0.78])
def test_oustaloup_frequency_response(alpha):
    wb, wh, n = 1e-3, 1e3, 14
    z, p, k = oustaloup_zpk(alpha, wb, wh, n)
    assert np.all(z < 0) and np.all(p < 0) and k == pytest.approx(wh ** alpha)
    ss, tf = oustaloup_ss(alpha, wb, wh, n), oustaloup_tf(alpha, 1e-2, 1e2, 6)
    assert complex(np.squeeze(ss(0))).real == pytest.approx(wb ** alpha, rel=1e-9)
    w = np.logspace(-1, 1, 7)
    g = np.squeeze(ss(1j * w))
    assert np.max(np.abs(g / (1j * w) ** alpha - 1)) < 0.01
    small = oustaloup_ss(alpha, 1e-2, 1e2, 6)
    assert np.allclose(np.squeeze(small(1j * w)), np.squeeze(tf(1j * w)), rtol=1e-9)
    d = oustaloup_discrete(alpha, wb, wh, n, 1e-3)
    assert d.dt == 1e-3
    gd = np.squeeze(d(np.exp(1j * w * 1e-3)))
    assert np.max(np.abs(gd / (1j * w) ** alpha - 1)) < 0.01


def test_oustaloup_filter_in_its_band():
    h, n = 1e-2, 1000
    t = np.arange(n + 1) * h
    for alpha, definition in [(0.5, "caputo"), (-0.5, "rl")]:
        y = OustaloupFilter(alpha, h, definition, wb=1e-3, wh=1e2, n=12).run(np.sin(t))
        late = t >= 1.0
        assert np.max(np.abs(y[late] - harmonic_reference(alpha, t[late], definition))) < 0.02


# ----------------------------------------------------------------------------- properties

OPTIONS = {"oustaloup": {"wb": 1e-2, "wh": 1e2, "n": 4}}


@settings(max_examples=20, deadline=None)
@given(method=st.sampled_from(sorted(METHODS)),
       alpha=st.floats(-0.95, 0.95),
       definition=st.sampled_from(["rl", "caputo"]),
       h=st.floats(1e-3, 0.5),
       a=st.floats(-5, 5), b=st.floats(-5, 5),
       data=st.data())
def test_linearity(method, alpha, definition, h, a, b, data):
    n = data.draw(st.integers(1, 40))
    f = np.array(data.draw(st.lists(st.floats(-10, 10), min_size=n, max_size=n)))
    g = np.array(data.draw(st.lists(st.floats(-10, 10), min_size=n, max_size=n)))
    mk = lambda: fractional_operator(alpha, h, method, definition, **OPTIONS.get(method, {}))
    lhs = mk().run(a * f + b * g)
    yf, yg = mk().run(f), mk().run(g)
    scale = 1.0 + np.abs(a * yf) + np.abs(b * yg) + h ** -abs(alpha) * 10 * (abs(a) + abs(b))
    assert np.all(np.abs(lhs - (a * yf + b * yg)) <= 1e-10 * scale)


@pytest.mark.parametrize("method", sorted(METHODS))
def test_channels_reset_and_identity(method):
    h, n = 0.05, 60
    t = np.arange(n) * h
    f = np.stack([np.sin(t), 1 + t, np.cos(2 * t)], axis=1).reshape(n, 3, 1)
    op = fractional_operator(0.6, h, method, "caputo", **OPTIONS.get(method, {}))
    y = op.run(f)
    assert y.shape == (n, 3, 1)
    for j in range(3):
        single = fractional_operator(0.6, h, method, "caputo", **OPTIONS.get(method, {})).run(f[:, j, 0])
        assert np.allclose(y[:, j, 0], single, rtol=1e-12, atol=1e-12)
    op.reset()
    assert np.array_equal(op.run(f), y)
    assert op.k == n and op.t == pytest.approx((n - 1) * h)
    ident = fractional_operator(0.0, h, method, **OPTIONS.get(method, {})).run(f[:, 0, 0])
    assert np.array_equal(ident, f[:, 0, 0])


# ----------------------------------------------------------------------------- errors

ERRORS = [
    (lambda: GrunwaldLetnikov(1.0, 0.1), r"alpha must be in \(-1, 1\), got 1\.0"),
    (lambda: LubichBDF2(-1, 0.1), r"alpha must be in \(-1, 1\), got -1"),
    (lambda: ProductRule(float("nan"), 0.1), r"alpha must be in \(-1, 1\), got nan"),
    (lambda: FastProductRule("0.5", 0.1), r"alpha must be a real number, got '0\.5'"),
    (lambda: GrunwaldLetnikov(0.5, 0.0), r"h must be a finite number > 0, got 0\.0"),
    (lambda: LubichBDF2(0.5, -1e-3), r"h must be a finite number > 0, got -0\.001"),
    (lambda: ProductRule(0.5, float("inf")), r"h must be a finite number > 0, got inf"),
    (lambda: GrunwaldLetnikov(0.5, 0.1, "grunwald"), r"definition must be 'rl' or 'caputo', got 'grunwald'"),
    (lambda: fractional_operator(0.5, 0.1, "euler"),
     r"method must be one of 'gl', 'cq2', 'l1', 'soe', 'oustaloup', got 'euler'"),
    (lambda: LubichBDF2(0.5, 0.1, starting=3), r"starting must be an integer in 0\.\.2, got 3"),
    (lambda: FastProductRule(0.5, 0.1, tol=0.0), r"tol must be in \[1e-14, 1e-2\], got 0\.0"),
    (lambda: FastProductRule(0.5, 0.01, t_max=0.005), r"t_max must be > h = 0\.01, got 0\.005"),
    (lambda: soe_kernel(1.2, 1e-3, 1.0), r"beta must be in \(0, 1\), got 1\.2"),
    (lambda: soe_kernel(0.5, 1.0, 0.5), r"t_max must be > t_min = 1\.0, got 0\.5"),
    (lambda: SOERealization(0.5, -1.0, 1.0), r"t_min must be a finite number > 0, got -1\.0"),
    (lambda: oustaloup_zpk(0.5, 0.0, 1e2, 4), r"wb must be a finite number > 0, got 0\.0"),
    (lambda: oustaloup_ss(0.5, 1e2, 1e1, 4), r"wh must be > wb = 100\.0, got 10\.0"),
    (lambda: oustaloup_tf(0.5, 1e-2, 1e2, 0), r"n must be an integer >= 1, got 0"),
    (lambda: OustaloupFilter(0.5, 0.1, n=2.5), r"n must be an integer >= 1, got 2\.5"),
    (lambda: oustaloup_discrete(0.5, 1e-2, 1e2, 4, 0), r"h must be a finite number > 0, got 0"),
    (lambda: power_reference(0.5, -1, 1.0), r"p must be >= 0, got -1\.0"),
    (lambda: harmonic_reference(0.5, 1.0, "GL"), r"definition must be 'rl' or 'caputo', got 'GL'"),
]


@pytest.mark.parametrize("make,message", ERRORS)
def test_parameter_errors_name_the_parameter_and_value(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize("method", sorted(METHODS))
def test_sample_shape_errors(method):
    op = fractional_operator(0.5, 0.1, method, **OPTIONS.get(method, {}))
    op.step(np.zeros(2))
    with pytest.raises(ValueError, match=r"f must have shape \(2,\) like the first sample, got \(3,\)"):
        op.step(np.zeros(3))
    op = fractional_operator(0.5, 0.1, method, **OPTIONS.get(method, {}))
    op.step(1.0)
    with pytest.raises(ValueError, match=r"f must be a scalar like the first sample, got shape \(2,\)"):
        op.step([1.0, 2.0])
