"""Chapter 2's blocks written as equations: against their hand-written predecessors (tests/blocks/thesis/
ch2_handwritten.py) at random states and inputs, their exact Jacobians against central finite differences,
check_block, and one model per structure (a new gain does not rebuild)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from blocks import BlockError
from blocks.operators.fuzzy import FuzzyGainScheduler
from blocks.testing import check_block
from blocks.thesis.ch2.disturbances import ParametricUncertainty, SinusoidalTorque
from blocks.thesis.ch2.formation import FormationError
from blocks.thesis.ch2.sliding import IntegralSlidingTorque, _half_table, nominal_H, torque_law
from tests.blocks.thesis.ch2 import ch2_handwritten as old

finite = st.floats(-3.0, 3.0, allow_nan=False)


def vec(n):
    return st.lists(finite, min_size=n, max_size=n)


def assert_close(new, ref, rtol=1e-12, atol=1e-12):
    for a, b in zip(new, ref):
        np.testing.assert_allclose(np.asarray(a, float), np.asarray(b, float), rtol=rtol, atol=atol)


def central_differences(fn, point, h=1e-6):
    """d fn / d point by central differences, one column per entry of ``point``."""
    point = np.asarray(point, float)
    cols = []
    for j in range(len(point)):
        step = h * max(1.0, abs(point[j]))
        up, down = point.copy(), point.copy()
        up[j] += step
        down[j] -= step
        cols.append((np.asarray(fn(up), float) - np.asarray(fn(down), float)) / (2 * step))
    return np.array(cols).T


def check_jacobians(block, x, u, rtol=1e-5, atol=1e-6):
    """The model's exact dfdx, dfdu, dgdx, dgdu at (x, u) against central differences of f and g."""
    num, t = block.num, 0.3
    for name, fn, at, wrt_x in (("dfdx", num.derivatives, x, True), ("dfdu", num.derivatives, u, False),
                                ("dgdx", num.outputs, x, True), ("dgdu", num.outputs, u, False)):
        if not len(at) or (name[1] == "f" and not block.n_states):
            continue
        fd = central_differences((lambda p: fn(p, u, t)) if wrt_x else (lambda p: fn(x, p, t)), at)
        exact = np.asarray(getattr(num, name)(x, u, t), float).reshape(fd.shape)
        scale = max(1.0, np.abs(fd).max())
        np.testing.assert_allclose(exact, fd, rtol=rtol, atol=atol * scale, err_msg=name)


# ------------------------------------------------------------------------------------------- disturbances
@settings(max_examples=40, deadline=None)
@given(st.floats(-50, 50), st.floats(-2, 2), st.floats(-5, 5), vec(4), st.floats(0, 2))
def test_disturbances_are_the_printed_sinusoids(t, a, w, amps, scale):
    tau = SinusoidalTorque(a, w).compute_outputs(t, None, None)[0]
    assert list(tau) == [a * math.cos(w * t), a * math.sin(w * t)]                      # (2.40)
    dh = ParametricUncertainty(amps, w, scale).compute_outputs(t, None, None)[0]
    s, c = math.sin(w * t), math.cos(w * t)
    a11, a12, a21, a22 = (v * scale for v in amps)
    assert list(dh) == [a11 * s, a12 * c, a21 * s, a22 * c]                              # (2.41)


def test_disturbances_pass_check_block_and_keep_their_ports():
    b = SinusoidalTorque(0.1, 2.0, unit="m/s2")
    assert b.output_port("tau_d").unit == "m/s2" and b.output_port("tau_d").depends_on == ()
    p = ParametricUncertainty()
    assert p.output_port("Delta_H").description == "Delta_H [11, 12, 21, 22] (2.41)"
    for blk in (b, p, SinusoidalTorque()):
        check_block(blk)
    assert SinusoidalTorque(0.3).model is SinusoidalTorque(0.5, 1.0).model


# ---------------------------------------------------------------------------------------------- formation
FORMATION = dict(L_d=2.0, psi_d=4 * math.pi / 3, k1=10.0, k2=2.0, k3=5.0, d=0.1, d_leader=0.05)


@settings(max_examples=60, deadline=None)
@given(vec(1), vec(3), vec(2), vec(2), vec(3), vec(2), st.floats(0.5, 3), st.floats(-4, 4), st.floats(0, 0.3))
def test_formation_is_the_hand_written_law(x, ql, Ul, dUl, q, U, L, psi, dl):
    p = dict(FORMATION, L_d=L, psi_d=psi, d_leader=dl)
    block = FormationError(**p)
    u = (ql, Ul, dUl, q, U)
    ref_y, ref_dx = old.formation(p, x, u)
    assert_close(block.compute_outputs(0.0, x, u), ref_y, rtol=1e-12, atol=1e-11)
    assert_close([block.derivatives(0.0, x, u)], [ref_dx], rtol=1e-12, atol=1e-11)


def test_formation_jacobians_against_finite_differences():
    rng = np.random.default_rng(14)
    block = FormationError(**FORMATION)
    for _ in range(5):
        check_jacobians(block, list(rng.uniform(-2, 2, 1)), list(rng.uniform(-2, 2, 12)))


def test_formation_ports_feedthrough_and_one_model():
    block = FormationError(**FORMATION)
    assert [p.depends_on for p in block.outputs] == [("q_l", "q"), ("q_l",), ("q_l", "U_l", "q"),
                                                     ("q_l", "U_l", "dU_l", "q", "U"), ("q_l", "q")]
    assert block.output_port("U_c").description == "kinematic command [v_c, w_c] (2.15)"
    assert list(block.initial_state()) == [0.0] and list(FormationError(theta_d0=0.7).initial_state()) == [0.7]
    assert FormationError(k1=3.0).model is block.model
    check_block(block)


# ------------------------------------------------------------------------------------------------ sliding
LAWS = {
    "ISM": lambda: torque_law("ISM"),
    "ISMC": lambda: torque_law("ISMC", boundary_layer=[0.5, 2.0]),
    "FISM": lambda: torque_law("FISM", fuzzy_s_max=[0.1, 0.3], fuzzy_peak=[6.0, 3.0]),
    "FFOISM": lambda: torque_law("FFOISM", fuzzy_s_max=[0.1, 0.1]),
    "FOISM sign": lambda: torque_law("FFOISM", alpha=0.8, switching="sign", lam=0.3),
    "FFOISM all modes fast": lambda: torque_law("FFOISM", s_fast=1e-9),                 # no state: S = g e
}
# a fractional law with few modes, so that its Jacobians compile fast
FEW_MODES = dict(alpha=0.5, soe_t_min=0.1, soe_t_max=10.0, soe_tol=1e-2, s_fast=10.0)  # 6 slow modes


@pytest.fixture(scope="module")
def laws():
    return {k: make() for k, make in LAWS.items()}


@pytest.mark.parametrize("name", list(LAWS))
def test_sliding_law_is_the_hand_written_one(laws, name):
    law, rng = laws[name], np.random.default_rng(len(name))
    for _ in range(300):
        x = list(rng.uniform(-0.5, 0.5, law.n_states))
        u = (list(rng.uniform(-1, 1, 2)), list(rng.uniform(-1, 1, 2)), list(rng.uniform(-1, 1, 2)))
        ref_y, ref_dx = old.sliding(law, x, u)
        assert_close(law.compute_outputs(0.0, x, u), ref_y, rtol=1e-12, atol=1e-11)
        assert_close([law.derivatives(0.0, x, u)], [ref_dx], rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("kw", [dict(switching="sign"), dict(switching="tanh", boundary_layer=0.7),
                                dict(switching="fuzzy", fuzzy_s_max=[0.2, 0.5], fuzzy_peak=[4.0, 1.0]),
                                dict(FEW_MODES, switching="fuzzy", fuzzy_s_max=[0.3, 0.5])],
                         ids=["sign", "tanh", "fuzzy", "fractional fuzzy"])
def test_sliding_jacobians_against_finite_differences(kw):
    law, rng = IntegralSlidingTorque(**kw), np.random.default_rng(2)
    assert 0 < law.n_states <= 12
    for _ in range(5):
        x, u = list(rng.uniform(-0.3, 0.3, law.n_states)), list(rng.uniform(-1, 1, 6))
        check_jacobians(law, x, u)


@settings(max_examples=80, deadline=None)
@given(st.floats(-2, 2), st.floats(0.01, 3), st.floats(0, 20))
def test_fuzzy_piecewise_is_the_scheduler(S, s_max, peak):
    """K_f(|S|) of the equations = FuzzyGainScheduler.gain (Table 2.1) on both sides of S = 0."""
    law = IntegralSlidingTorque(switching="fuzzy", fuzzy_s_max=[s_max, 1.0], fuzzy_peak=[peak, 1.0])
    K = law.compute_outputs(0.0, [0.0, 0.0], ([S, 0.0], [0.0, 0.0], [0.0, 0.0]))[2][0]
    assert K == pytest.approx(float(law.schedulers[0].gain(S)), rel=1e-12, abs=1e-12)


def test_sliding_structure_is_built_once_and_keeps_its_numbers(laws):
    assert torque_law("ISM", K=[3.0, 1.0], lam=0.2, m=5.0).model is laws["ISM"].model
    assert torque_law("FFOISM", fuzzy_s_max=[0.4, 0.2], fuzzy_peak=[1.0, 1.0]).model is laws["FFOISM"].model
    fast = laws["FFOISM all modes fast"]
    assert fast.n_states == 0 and fast.gain_fast > 1.0 and fast.model is not laws["ISM"].model
    ffo = laws["FFOISM"]
    assert ffo.n_states == 2 * ffo.n_modes and ffo.n_modes > 10 and ffo.gain_fast > 1.0
    assert ffo.num.params["pole_1"] == ffo.poles[0] and ffo.num.params["gain_fast"] == ffo.gain_fast
    H = np.array(nominal_H(5.0, 3.0, 0.2, 0.04, 0.1))
    law = torque_law("ISM", m=5.0, I=3.0, R=0.2, r=0.04, d=0.1, K=[0.0, 0.0], lam=0.0)
    tau = law.compute_outputs(0.0, [0.0, 0.0], ([0.0, 0.0], [0.0, 0.0], [1.0, -2.0]))[0]
    np.testing.assert_allclose(H @ np.asarray(tau), [1.0, -2.0], rtol=1e-13)        # tau = H_bar^-1 dU_c
    check_block(ffo)


def test_an_asymmetric_fuzzy_table_is_refused_by_name():
    f = FuzzyGainScheduler(input_peaks=[-3, -2, -1, 0, 1, 2, 4])
    with pytest.raises(BlockError, match=r"IntegralSlidingTorque: the fuzzy scheduler of channel 2 is not "
                                         r"symmetric about S = 0 \(peaks \[-3.0, .*4.0\]"):
        _half_table(f, 2)
    assert _half_table(FuzzyGainScheduler(s_max=0.3), 1)["fuzzy_peak1_3"] == pytest.approx(0.3)
